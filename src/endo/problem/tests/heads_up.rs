//! The heads-up Hamiltonian in (theta, psi) and its refinement ([`super::super::heads_up`]).

use super::*;
use crate::endo::problem::aero_terms::AlphaSlice;
use crate::endo::problem::heads_up::HeadsUpH;
use nalgebra::Matrix2;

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
        let g = crate::model::frames::aero_geometry(&b, &(e * 3.0), &y);
        let c = m.vehicle.aero.coefficients(1.3, g.alpha_rad);
        let cy = crate::model::frames::side_force_coefficient(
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
/// Hessian is negative definite, the gradient vanishes (below 1e-12 (1 + |Hess|)) and no
/// direction within 1e-3 rad beats it (tolerance 1e-14 (1 + |H|)); most seeds converge.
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
        assert!(
            t.hess[(0, 0)] < 0.0 && t.hess.determinant() > 0.0,
            "converged where the Hessian is {}",
            t.hess
        );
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

/// [`HeadsUpH::eval`] against the chain rule over full jets (the form of the module docs,
/// with no entry known to be zero left out): the same H, gradient and Hessian to the bit
/// (the specialised sums only drop additions of +-0). Random states, body axes within
/// 0.6 rad, subsonic to hypersonic, the Appendix B and drag-only aerodynamics.
#[test]
fn heads_up_eval_is_the_full_jet_chain_rule_to_the_bit() {
    let m = mission();
    let mut rng = Rng::new(31);
    for aero in [m.vehicle.aero.clone(), AeroModel::DragOnly { cd: 0.3 }] {
        for mach in [0.3, 0.95, 1.05, 2.5, 8.0] {
            for _ in 0..20 {
                let y = Vector3::new(0.1, 0.9, -0.2).normalize();
                let e = (Vector3::new(0.6, 0.15, 0.8) + rng.vector(0.1)).normalize();
                let p = e * 1.3 + rng.vector(0.5);
                let slice = AlphaSlice::new(&aero, mach);
                let hu = HeadsUpH::new(2.1, 1.7, slice, &e, &p, &y);
                let x = Vector2::new(rng.range(-0.6, 0.6), rng.range(-0.6, 0.6));
                let [x0, z0, yb] = hu.basis();
                let comp = |v: &Vector3<f64>| [v.dot(&x0), v.dot(&z0), v.dot(&yb)];
                let (h, grad, hess) = full_jet_h(2.1, 1.7, &slice, &comp(&e), &comp(&p), &x);
                let t = hu.eval(&x);
                assert_eq!(t.h, h, "H at {x:?}");
                assert_eq!(t.grad, Vector2::from(grad), "gradient at {x:?}");
                let hess = Matrix2::new(hess[0][0], hess[0][1], hess[1][0], hess[1][1]);
                assert_eq!(t.hess, hess, "Hessian at {x:?}");
            }
        }
    }
}

/// A function of (theta, psi) with its gradient and Hessian.
type FullJet = (f64, [f64; 2], [[f64; 2]; 2]);

/// H, its gradient and Hessian in (theta, psi) from the (X0, Z0, y) components of e and p
/// by the chain rule over full jets (module docs of `heads_up`).
fn full_jet_h(
    thrust: f64,
    k: f64,
    slice: &AlphaSlice,
    e: &[f64; 3],
    p: &[f64; 3],
    x: &Vector2<f64>,
) -> FullJet {
    let (st, ct) = x[0].sin_cos();
    let (sp, cp) = x[1].sin_cos();
    let rot = |v: &[f64; 3]| (ct * v[0] + st * v[1], st * v[0] - ct * v[1], v[2]);
    let (e1, e2, e3) = rot(e);
    let (p1, p2, p3) = rot(p);
    let (a, c, sy) = (cp * e1 + sp * e3, -e2, cp * e3 - sp * e1);
    let a_: FullJet = (
        a,
        [cp * c, -sp * e1 + cp * e3],
        [[-cp * e1, -sp * c], [-sp * c, -a]],
    );
    let c_: FullJet = (c, [-e1, 0.0], [[-c, 0.0], [0.0, 0.0]]);
    let s_: FullJet = (
        sy,
        [-sp * c, -sp * e3 - cp * e1],
        [[sp * e1, -cp * c], [-cp * c, -sy]],
    );
    let pb = cp * p1 + sp * p3;
    let pb_: FullJet = (
        pb,
        [-cp * p2, -sp * p1 + cp * p3],
        [[-cp * p1, sp * p2], [sp * p2, -pb]],
    );
    let pn_: FullJet = (p2, [p1, 0.0], [[-p2, 0.0], [0.0, 0.0]]);
    let py = cp * p3 - sp * p1;
    let py_: FullJet = (
        py,
        [sp * p2, -sp * p3 - cp * p1],
        [[sp * p1, cp * p2], [cp * p2, -py]],
    );
    // atan2(c, a) and asin(s) as jets.
    let r2 = a * a + c * c;
    let mut alpha: FullJet = (c.atan2(a), [0.0; 2], [[0.0; 2]; 2]);
    for i in 0..2 {
        alpha.1[i] = (a * c_.1[i] - c * a_.1[i]) / r2;
        for j in 0..2 {
            let dnum = a_.1[j] * c_.1[i] + a * c_.2[i][j] - c_.1[j] * a_.1[i] - c * a_.2[i][j];
            alpha.2[i][j] = dnum / r2
                - (a * c_.1[i] - c * a_.1[i]) * 2.0 * (a * a_.1[j] + c * c_.1[j]) / (r2 * r2);
        }
    }
    let (q2, q) = (1.0 - sy * sy, (1.0 - sy * sy).sqrt());
    let mut beta: FullJet = (sy.asin(), [s_.1[0] / q, s_.1[1] / q], [[0.0; 2]; 2]);
    for i in 0..2 {
        for j in 0..2 {
            beta.2[i][j] = s_.2[i][j] / q + sy * s_.1[i] * s_.1[j] / (q2 * q);
        }
    }
    let (ca, cn) = slice.eval(alpha.0);
    let f = [thrust - k * ca[0], -k * ca[1], -k * ca[2]];
    let g = [k * cn[0], k * cn[1], k * cn[2]];
    let m = -k * slice.eval(0.0).1[1];
    let mut out: FullJet = (0.0, [0.0; 2], [[0.0; 2]; 2]);
    for (w, phi, ang) in [
        (&pb_, f, &alpha),
        (&pn_, g, &alpha),
        (&py_, [m * beta.0, m, 0.0], &beta),
    ] {
        out.0 += w.0 * phi[0];
        for i in 0..2 {
            out.1[i] += w.1[i] * phi[0] + w.0 * phi[1] * ang.1[i];
            for j in 0..2 {
                out.2[i][j] += w.2[i][j] * phi[0]
                    + (w.1[i] * ang.1[j] + w.1[j] * ang.1[i]) * phi[1]
                    + w.0 * (phi[2] * ang.1[i] * ang.1[j] + phi[1] * ang.2[i][j]);
            }
        }
    }
    out
}
