//! The heads-up Hamiltonian in (theta, psi) and its refinement ([`super::super::heads_up`]).

use super::*;
use crate::endo::model::aero_terms::AlphaSlice;
use crate::endo::model::heads_up::HeadsUpH;

/// A fixture: T, K v^2, e, p and Y_G with 0.15 rad of tilt between the plane of e and the
/// launch plane.
fn fixture<'a>(aero: &'a AeroModel, mach: f64, rng: &mut Rng) -> HeadsUpH<'a> {
    let y = Vector3::new(0.1, 0.9, -0.2).normalize();
    let e = (Vector3::new(0.6, 0.15, 0.8) + rng.vector(0.1)).normalize();
    let p = e * 1.3 + rng.vector(0.5);
    HeadsUpH::new(2.1, 1.7, AlphaSlice::new(aero, mach), &e, &p, &y)
}

/// The value at a body axis is p.[(T - A) 1_b + N 1_n + Y 1_y] with the frames' heads-up
/// alpha, sideslip, 1_n and 1_y, to 1e-14.
#[test]
fn heads_up_value_is_the_hamiltonian_of_the_frames_geometry() {
    let m = mission();
    let mut rng = Rng::new(5);
    let y = Vector3::new(0.1, 0.9, -0.2).normalize();
    for _ in 0..50 {
        let e = (Vector3::new(0.6, 0.15, 0.8) + rng.vector(0.3)).normalize();
        let p = rng.vector(1.5);
        let hu = HeadsUpH::new(2.1, 1.7, AlphaSlice::new(&m.vehicle.aero, 1.3), &e, &p, &y);
        let b = (e + rng.vector(0.4)).normalize();
        let g = crate::frames::aero_geometry(&b, &(e * 3.0), &y);
        let c = m.vehicle.aero.coefficients(1.3, g.alpha_rad);
        let cy = crate::frames::side_force_coefficient(
            m.vehicle.aero.coefficients(1.3, 0.0).cn_alpha,
            g.sideslip_rad,
        );
        let h = p.dot(&(b * (2.1 - 1.7 * c.ca) + g.un * (1.7 * c.cn) + g.uy * (1.7 * cy)));
        assert!(
            (hu.value(&b) - h).abs() < 1e-14 * (1.0 + h.abs()),
            "{} {h}",
            hu.value(&b)
        );
        let x = hu.coords(&b);
        assert!((hu.axis(&x) - b).norm() < 1e-15);
    }
}

/// The value-only path equals eval's (1e-13 relative); gradient and Hessian in
/// (theta, psi) against central differences of H and of the gradient: step 1e-5 rad, truncation (1e-5)^2 |H'''| / 6 ~ 1e-10, rounding
/// 1e-16 * 10 / 1e-5 = 1e-10; tolerance 1e-7. Subsonic, transonic and supersonic Mach
/// numbers, the Appendix B and drag-only aerodynamics, random points within 0.6 rad.
#[test]
fn heads_up_derivatives_match_central_differences() {
    let m = mission();
    let mut rng = Rng::new(17);
    for aero in [m.vehicle.aero.clone(), AeroModel::DragOnly { cd: 0.3 }] {
        for mach in [0.3, 0.95, 1.05, 2.5, 8.0] {
            for _ in 0..20 {
                let hu = fixture(&aero, mach, &mut rng);
                let x = Vector2::new(rng.range(-0.6, 0.6), rng.range(-0.6, 0.6));
                let t = hu.eval(&x);
                let v = hu.value(&hu.axis(&x));
                assert!(
                    (v - t.h).abs() < 1e-13 * (1.0 + v.abs()),
                    "value {v} vs {}",
                    t.h
                );
                let h = 1e-5;
                for i in 0..2 {
                    let mut d = Vector2::zeros();
                    d[i] = h;
                    let (up, dn) = (hu.eval(&(x + d)), hu.eval(&(x - d)));
                    let fd = (up.h - dn.h) / (2.0 * h);
                    assert!(
                        (t.grad[i] - fd).abs() < 1e-7,
                        "grad {i}: {} {fd}",
                        t.grad[i]
                    );
                    for j in 0..2 {
                        let fd = (up.grad[j] - dn.grad[j]) / (2.0 * h);
                        let an = t.hess[(j, i)];
                        assert!((an - fd).abs() < 1e-7, "hess {j}{i}: {an} {fd} (Ma {mach})");
                    }
                }
            }
        }
    }
}

/// From seeds anywhere within 0.6 rad of V_r, a converged refinement ends where the
/// gradient vanishes (below 1e-12 (1 + |Hess|)) and no direction within 1e-3 rad beats it
/// (tolerance 1e-14 (1 + |H|)); most seeds converge.
#[test]
fn heads_up_refinement_reaches_a_local_maximum() {
    let m = mission();
    let mut rng = Rng::new(23);
    let mut converged = 0;
    for _ in 0..200 {
        let hu = fixture(&m.vehicle.aero, rng.range(0.3, 6.0), &mut rng);
        let seed = (Vector3::new(0.6, 0.15, 0.8) + rng.vector(0.4)).normalize();
        let (b, ok) = hu.refine(&seed);
        if !ok {
            continue;
        }
        converged += 1;
        let x = hu.coords(&b);
        let t = hu.eval(&x);
        let curv = t.hess.norm();
        assert!(
            t.grad.norm() < 1e-12 * (1.0 + curv),
            "grad {:e}",
            t.grad.norm()
        );
        for k in 0..16 {
            let a = k as f64 * std::f64::consts::PI / 8.0;
            let h = hu.eval(&(x + Vector2::new(a.cos(), a.sin()) * 1e-3)).h;
            assert!(
                h <= t.h + 1e-14 * (1.0 + t.h.abs()),
                "direction {k}: {h} > {}",
                t.h
            );
        }
    }
    assert!(converged > 190, "only {converged} of 200 converged");
}
