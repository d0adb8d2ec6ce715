//! Cross-checks of the three propagators: closed-form ellipse through the elements,
//! conservation laws, series vs universal, and the STM against central differences.

use super::*;
use crate::model::elements::{to_rv, Elements};
use nalgebra::{Matrix3, Matrix6};
use std::f64::consts::TAU;

const MU: f64 = 3.986004418e14;
const R0: f64 = 6_378_137.0;

/// A low orbit like the missions' coasts: 300 km x e = 0.02, 51.6 deg, Omega = -104 deg.
fn leo() -> Elements {
    Elements {
        semi_major_axis_m: R0 + 300e3,
        eccentricity: 0.02,
        inclination_rad: 51.6f64.to_radians(),
        raan_rad: (-104f64).to_radians(),
        arg_perigee_rad: 30f64.to_radians(),
        true_anomaly_rad: 20f64.to_radians(),
    }
}

fn heo() -> Elements {
    Elements {
        semi_major_axis_m: 2.4e7,
        eccentricity: 0.7,
        inclination_rad: 28.5f64.to_radians(),
        raan_rad: 1.0,
        arg_perigee_rad: 4.0,
        true_anomaly_rad: 3.0,
    }
}

fn period_s(el: &Elements) -> f64 {
    TAU * (el.semi_major_axis_m.powi(3) / MU).sqrt()
}

/// Closed-form ellipse: advance the mean anomaly and solve E - e sin E = M by Newton.
fn closed_form(el: &Elements, dt: f64) -> (Vector3<f64>, Vector3<f64>) {
    let e = el.eccentricity;
    let nu0 = el.true_anomaly_rad;
    let b = (1.0 - e * e).sqrt();
    let e0 = (b * nu0.sin()).atan2(e + nu0.cos());
    let m = e0 - e * e0.sin() + (MU / el.semi_major_axis_m.powi(3)).sqrt() * dt;
    let mut ea = m + e * m.sin();
    for _ in 0..50 {
        let step = (ea - e * ea.sin() - m) / (1.0 - e * ea.cos());
        ea -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    let nu = (b * ea.sin()).atan2(ea.cos() - e);
    to_rv(
        &Elements {
            true_anomaly_rad: nu,
            ..*el
        },
        MU,
    )
}

fn rel(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn universal_matches_closed_form_ellipse() {
    for el in [leo(), heo()] {
        let (r0, v0) = to_rv(&el, MU);
        let t = period_s(&el);
        for dt in [
            1.0,
            10.0,
            100.0,
            300.0,
            1000.0,
            3000.0,
            t,
            2.5 * t,
            10.3 * t,
            100.3 * t,
            -700.0,
            -3.7 * t,
        ] {
            let s = propagate_universal(&r0, &v0, dt, MU).unwrap();
            let (r, v) = closed_form(&el, dt);
            assert!(
                rel(&s.r, &r) < 1e-10 && rel(&s.v, &v) < 1e-10,
                "e {} dt {dt}: r {:e} v {:e}",
                el.eccentricity,
                rel(&s.r, &r),
                rel(&s.v, &v)
            );
        }
    }
}

#[test]
fn conservation_and_wronskian() {
    let cases = [
        (leo(), 1.0),
        (leo(), 2500.0),
        (heo(), 20000.0),
        (heo(), -50000.0),
    ];
    for (el, dt) in cases {
        let (r0, v0) = to_rv(&el, MU);
        let s = propagate_universal(&r0, &v0, dt, MU).unwrap();
        let energy = |r: &Vector3<f64>, v: &Vector3<f64>| 0.5 * v.norm_squared() - MU / r.norm();
        let e0 = energy(&r0, &v0);
        assert!(
            (energy(&s.r, &s.v) - e0).abs() < 1e-12 * e0.abs(),
            "energy dt {dt}"
        );
        let h0 = r0.cross(&v0);
        assert!(
            rel(&s.r.cross(&s.v), &h0) < 1e-12,
            "angular momentum dt {dt}"
        );
        assert!(
            (s.f * s.gdot - s.fdot * s.g - 1.0).abs() < 1e-12,
            "Wronskian dt {dt}"
        );
        // Back again with -dt.
        let back = propagate_universal(&s.r, &s.v, -dt, MU).unwrap();
        assert!(
            rel(&back.r, &r0) < 1e-12 && rel(&back.v, &v0) < 1e-12,
            "round trip {dt}"
        );
    }
}

#[test]
fn zero_dt_is_identity_and_bad_input_is_an_error() {
    let (r0, v0) = to_rv(&leo(), MU);
    let s = propagate_universal(&r0, &v0, 0.0, MU).unwrap();
    assert_eq!(
        (s.r, s.v, s.f, s.g, s.fdot, s.gdot, s.iterations),
        (r0, v0, 1.0, 0.0, 0.0, 1.0, 0)
    );
    for (r, dt, mu) in [
        (r0, 1.0, 0.0),
        (Vector3::zeros(), 1.0, MU),
        (r0, f64::NAN, MU),
    ] {
        let e = propagate_universal(&r, &v0, dt, mu).unwrap_err();
        assert!(matches!(e, KeplerError::InvalidInput { .. }), "{e}");
        assert!(propagate_with_partials(&r, &v0, dt, mu).is_err());
    }
}

/// Pinned Newton/bisection step counts: a change in the solver's convergence shows here.
#[test]
fn iteration_counts() {
    let (r0, v0) = to_rv(&leo(), MU);
    let t = period_s(&leo());
    let counts: Vec<usize> = [10.0, 300.0, 3000.0, 3.7 * t, -1000.0]
        .iter()
        .map(|&dt| propagate_universal(&r0, &v0, dt, MU).unwrap().iterations)
        .collect();
    assert_eq!(counts, vec![3, 3, 3, 3, 4]);
}

/// Series (Eq. 5.73) against the universal solution on the low orbit.
#[test]
fn series_converges_to_universal() {
    let (r0, v0) = to_rv(&leo(), MU);
    for dt in [10.0, 100.0, 300.0, -100.0] {
        let exact = propagate_universal(&r0, &v0, dt, MU).unwrap();
        let mut prev = f64::INFINITY;
        for terms in [4, 6, 8, 10, 12] {
            let s = propagate_series(&r0, &v0, dt, MU, terms);
            let er = (s.r - exact.r).norm();
            let ev = (s.v - exact.v).norm();
            println!("dt {dt} terms {terms}: |dr| {er:.3e} m, |dv| {ev:.3e} m/s");
            let err = er.max(ev * dt.abs());
            assert!(
                err < prev || err < 1e-6,
                "dt {dt} terms {terms}: {err:e} vs {prev:e}"
            );
            prev = err;
            if terms == 8 {
                // Measured with 8 terms (the dissertation's choice): 10 s: 5e-10 m (rounding)
                // and 0 m/s; 100 s: 2.4e-5 m, 1.9e-6 m/s; 300 s: 0.158 m, 4.2e-3 m/s.
                let (max_dr, max_dv) = match dt.abs() as u32 {
                    10 => (1e-8, 1e-8),
                    100 => (3e-5, 2.5e-6),
                    _ => (0.2, 5e-3),
                };
                assert!(
                    er < max_dr && ev < max_dv,
                    "8 terms dt {dt}: {er:e} m {ev:e} m/s"
                );
                // chi from the series' end state differs by the error of r.v/sqrt(mu).
                let dchi = (exact.r.norm() * ev + exact.v.norm() * er) / MU.sqrt();
                assert!(
                    (s.chi - exact.chi).abs() <= 1.01 * dchi + 1e-9,
                    "chi dt {dt}"
                );
            }
        }
    }
}

// ------------------------------------------------------------------ STM

/// Sec. 3.2-style units (R0 = 1, mu = 1) so that all state components are O(1).
fn nd(el: &Elements) -> (Vector3<f64>, Vector3<f64>) {
    let (r, v) = to_rv(el, MU);
    (r / R0, v / (MU / R0).sqrt())
}

/// Central differences of the end state, step h in every component of (r0, v0).
fn fd_stm(r0: &Vector3<f64>, v0: &Vector3<f64>, dt: f64, h: f64) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    for j in 0..6 {
        let (mut rp, mut vp, mut rm, mut vm) = (*r0, *v0, *r0, *v0);
        if j < 3 {
            rp[j] += h;
            rm[j] -= h;
        } else {
            vp[j - 3] += h;
            vm[j - 3] -= h;
        }
        let p = propagate_universal(&rp, &vp, dt, 1.0).unwrap();
        let q = propagate_universal(&rm, &vm, dt, 1.0).unwrap();
        for i in 0..3 {
            m[(i, j)] = (p.r[i] - q.r[i]) / (2.0 * h);
            m[(i + 3, j)] = (p.v[i] - q.v[i]) / (2.0 * h);
        }
    }
    m
}

/// Step h = 1e-6 (state O(1)): truncation ~h^2 |x'''| ~ 1e-12 |Phi|, rounding
/// ~1e-16/h ~ 1e-10 |Phi|; tolerance 1e-7 max(1, max|Phi|) on every entry.
fn check_stm(r0: &Vector3<f64>, v0: &Vector3<f64>, dt: f64, what: &str) {
    let (sol, phi) = propagate_with_partials(r0, v0, dt, 1.0).unwrap();
    let plain = propagate_universal(r0, v0, dt, 1.0).unwrap();
    assert_eq!(sol, plain);
    let fd = fd_stm(r0, v0, dt, 1e-6);
    let scale = phi.abs().max().max(1.0);
    for i in 0..6 {
        for j in 0..6 {
            let d = (phi[(i, j)] - fd[(i, j)]).abs();
            assert!(
                d < 1e-7 * scale,
                "{what} dt {dt}: Phi[{i}][{j}] = {} vs fd {} (scale {scale})",
                phi[(i, j)],
                fd[(i, j)]
            );
        }
    }
    // Phi is symplectic: Phi^T J Phi = J.
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&Matrix3::identity());
    j.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(-Matrix3::<f64>::identity()));
    let sym = (phi.transpose() * j * phi - j).abs().max();
    assert!(
        sym < 1e-11 * scale * scale,
        "{what} dt {dt}: symplectic defect {sym:e}"
    );
    // d(r, v)/d dt against central differences (step 1e-6 time units).
    let h = 1e-6;
    let p = propagate_universal(r0, v0, dt + h, 1.0).unwrap();
    let m = propagate_universal(r0, v0, dt - h, 1.0).unwrap();
    let rate = sol.state_rate(1.0);
    let fd_rate = (p.r - m.r) / (2.0 * h);
    let fd_vrate = (p.v - m.v) / (2.0 * h);
    for i in 0..3 {
        assert!(
            (rate[i] - fd_rate[i]).abs() < 1e-8 && (rate[i + 3] - fd_vrate[i]).abs() < 1e-8,
            "{what} dt {dt}: state rate"
        );
    }
}

#[test]
fn stm_elliptic_matches_central_differences() {
    let (r0, v0) = nd(&leo());
    let t = period_s(&leo()) / (R0 / (MU / R0).sqrt());
    for dt in [1e-3, 0.0124, 0.37, 3.7, t, 2.5 * t, -0.6] {
        check_stm(&r0, &v0, dt, "LEO");
    }
    let (r0, v0) = nd(&heo());
    let t = period_s(&heo()) / (R0 / (MU / R0).sqrt());
    for dt in [0.6 * t, 1.3 * t] {
        check_stm(&r0, &v0, dt, "HEO");
    }
}

#[test]
fn stm_hyperbolic_and_near_parabolic() {
    let r0 = Vector3::new(1.1_f64, 0.2, -0.1);
    let dir = Vector3::new(-0.1, 1.0, 0.3).normalize();
    let escape = (2.0 / r0.norm()).sqrt();
    for (factor, what) in [
        (1.3, "hyperbolic"),
        (1.0 + 1e-9, "near-parabolic"),
        (1.0 - 1e-9, "near-parabolic ellipse"),
    ] {
        let v0 = factor * escape * dir;
        for dt in [-2.0, 0.5, 4.0] {
            check_stm(&r0, &v0, dt, what);
        }
    }
}

/// Fewer than 2 terms are raised to 2: the straight line r0 + dt v0.
#[test]
fn series_term_floor_is_the_straight_line() {
    let (r0, v0) = to_rv(&leo(), MU);
    for terms in [0, 1, 2] {
        let s = propagate_series(&r0, &v0, 5.0, MU, terms);
        assert_eq!((s.f, s.g, s.fdot, s.gdot), (1.0, 5.0, 0.0, 1.0));
        assert_eq!(s.r, r0 + 5.0 * v0);
    }
}
