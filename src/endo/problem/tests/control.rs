//! The optimal body axis (Eqs. 3.28-3.33).

use super::*;
use crate::endo::problem::aero_terms::AlphaSlice;
use crate::endo::problem::control::{Plane, BRACKET_MARGIN_RAD};
use crate::endo::problem::ControlCase;
use crate::model::aero::AeroModel;
use crate::model::frames::AeroFrame;

/// h'(beta) and h''(beta) of the in-plane search against central differences of h and h'
/// (step 1e-5 rad: truncation (1e-5)^2 h'''/6 ~ 1e-10 for |h'''| ~ 10; rounding
/// 1e-16 * 10 / 1e-5 = 1e-10; tolerance 1e-7), at subsonic, transonic and supersonic Mach
/// numbers, both signs s and large beta.
#[test]
fn plane_derivatives_match_central_differences() {
    let m = mission();
    for aero in [m.vehicle.aero.clone(), AeroModel::DragOnly { cd: 0.3 }] {
        for mach in [0.3, 0.95, 1.05, 2.5, 8.0] {
            for s in [1.0, -1.0] {
                let pl = Plane {
                    thrust: 2.1,
                    kv2: 1.7,
                    slice: AlphaSlice::new(&aero, mach),
                    phi: 0.4,
                    s,
                };
                for beta in [-0.2, 0.0, 0.1, 0.35, 0.6, 1.2] {
                    let h = 1e-5;
                    let (g, dg) = pl.dh(beta);
                    let fd_g = (pl.h(beta + h) - pl.h(beta - h)) / (2.0 * h);
                    let fd_dg = (pl.dh(beta + h).0 - pl.dh(beta - h).0) / (2.0 * h);
                    assert!(
                        (g - fd_g).abs() < 1e-7 && (dg - fd_dg).abs() < 1e-7,
                        "Ma {mach} s {s} beta {beta}: g {g} fd {fd_g}, g' {dg} fd {fd_dg}"
                    );
                }
            }
        }
    }
}

/// A random state with p_V near V_r (within 0.8 rad, either side, somewhat out of the
/// launch plane): altitude 0.2-60 km, relative speed 5-2500 m/s, flight-path angle
/// 10-89 deg, time 0-150 s.
fn random_state(model: &EndoModel, rng: &mut Rng) -> (f64, Y) {
    let tau = model.scales().time_nd(rng.range(0.0, 150.0));
    let ax = axes(model);
    let gamma = rng.range(10.0, 89.0);
    let g = gamma.to_radians() + rng.range(-0.8, 0.8);
    let pv =
        (ax.up * g.sin() + ax.down * g.cos() + ax.y_g * rng.range(-0.2, 0.2)) * rng.range(0.5, 2.0);
    let y = state(
        model,
        rng.range(200.0, 60_000.0),
        rng.range(5.0, 2_500.0),
        gamma,
        rng.range(-20.0, 20.0),
        rng.vector(1.0),
        pv,
    );
    (tau, y)
}

/// The returned 1_b maximises H (Eq. 3.24) over a scan of 4001 directions of the bracket
/// in the plane of p_V and V_r and is not beaten by tilts of +-1e-5 ... +-1e-2 rad out of
/// that plane, on 300 random states, in both conventions. Tolerance 1e-12 (1 + |H|): the
/// optimum is found to ~1e-15 rad and H is flat there.
///
/// Zero sideslip: tilts that would carry 1_b across 1_b.u = 0 (|tilt| >= |1_b.u| / 2) are
/// skipped: there the zero-sideslip alpha changes sign and, C_N not being odd, H jumps (see
/// `control` docs). Heads-up: every tilt is tried, and also tilts within the plane.
#[test]
fn optimal_axis_maximises_the_hamiltonian() {
    for frame in FRAMES {
        optimal_axis_maximises_in(frame);
    }
}

fn optimal_axis_maximises_in(frame: AeroFrame) {
    let model = model_in(frame);
    let mut rng = Rng::new(2024);
    let (mut interior, mut tilts) = (0, 0);
    for i in 0..300 {
        let (tau, y) = random_state(&model, &mut rng);
        let c = model.control(tau, &y);
        let h_opt = model.hamiltonian_xp(tau, &y, &c.body_axis);
        assert!(h_opt.is_finite() && (c.body_axis.norm() - 1.0).abs() < 1e-14);
        let tol = 1e-12 * (1.0 + h_opt.abs());
        let e = vrel(&model, &y).normalize();
        let pv = Vector3::new(y[9], y[10], y[11]);
        let w = (pv - e * pv.dot(&e)).normalize();
        let (lo, hi) = (-BRACKET_MARGIN_RAD, c.phi_rad + BRACKET_MARGIN_RAD);
        for j in 0..=4000 {
            let b = lo + (hi - lo) * j as f64 / 4000.0;
            let h = model.hamiltonian_xp(tau, &y, &(e * b.cos() + w * b.sin()));
            assert!(
                h <= h_opt + tol,
                "{frame:?} state {i}: beta {b} gives H {h} > {h_opt} at beta {} ({:?})",
                c.beta_rad,
                c.case
            );
        }
        let out = e.cross(&w);
        let inplane = out.cross(&c.body_axis);
        let bu = c.body_axis.dot(&model.y_g().cross(&e).normalize()).abs();
        for eps in [1e-5f64, 1e-4, 1e-3, 1e-2, -1e-5, -1e-4, -1e-3, -1e-2] {
            if frame == AeroFrame::ZeroSideslip && eps.abs() >= 0.5 * bu {
                continue;
            }
            tilts += 1;
            let h = model.hamiltonian_xp(tau, &y, &(c.body_axis + out * eps));
            assert!(
                h <= h_opt + tol,
                "{frame:?} state {i}: out-of-plane tilt {eps} gives H {h} > {h_opt} (beta {})",
                c.beta_rad
            );
            let h = model.hamiltonian_xp(tau, &y, &(c.body_axis + inplane * eps));
            assert!(h <= h_opt + tol, "{frame:?} state {i}: in-plane tilt {eps}");
        }
        if c.case == ControlCase::Stationary {
            interior += 1;
        }
    }
    // The maximum is interior (Eq. 3.31 holds) on all these states.
    assert_eq!(interior, 300);
    assert!(tilts > 1500, "only {tilts} tilts tried");
}

/// The root satisfies Eq. 3.31 as printed (s = +1: p_V on the side of u):
/// tan(Phi - alpha) (T - A + N_alpha) - (A_alpha + N) = 0, with the model's coefficients,
/// in both conventions (the states are in the launch plane, where they coincide).
#[test]
fn optimum_satisfies_eq_3_31() {
    for frame in FRAMES {
        optimum_satisfies_eq_3_31_in(frame);
    }
}

fn optimum_satisfies_eq_3_31_in(frame: AeroFrame) {
    let model = model_in(frame);
    let ax = axes(&model);
    for &(t_s, alt, speed, gamma, tilt) in &[
        (20.0, 1_500.0, 100.0, 85.0, 0.3),
        (55.0, 8_000.0, 300.0, 60.0, 0.05),
        (60.0, 9_500.0, 330.0, 58.0, 0.1),
        (100.0, 25_000.0, 1_100.0, 35.0, 0.02),
    ] {
        let tau = model.scales().time_nd(t_s);
        let g = f64::to_radians(gamma) + tilt;
        let pv = ax.up * g.sin() + ax.down * g.cos();
        let y = state(&model, alt, speed, gamma, 0.0, Vector3::zeros(), pv);
        let c = model.control(tau, &y);
        let a = model.aero_state(tau, &y);
        assert!(a.alpha_rad > 0.0, "{t_s} s: alpha {}", a.alpha_rad);
        // K v^2 = q S / (m g0): A = K v^2 C_A (Eq. 3.3).
        let m = mission();
        let kv2 = a.q_pa * m.vehicle.reference_area_m2 / (a.mass_kg * model.scales().accel_mps2);
        let co = m.vehicle.aero.coefficients(a.mach, a.alpha_rad);
        assert!((a.axial_g0 - kv2 * co.ca).abs() < 1e-12);
        let (a_alpha, n_alpha) = (kv2 * co.ca_alpha, kv2 * co.cn_alpha);
        let lhs = (c.phi_rad - a.alpha_rad).tan() * (a.thrust_g0 - a.axial_g0 + n_alpha)
            - (a_alpha + a.normal_g0);
        assert!(lhs.abs() < 1e-12, "{t_s} s: Eq. 3.31 residual {lhs:e}");
    }
}

/// Above the sensible atmosphere the aerodynamic terms vanish and 1_b -> 1_pV (end of
/// Sec. 3.4.3): at 150 km q ~ 1e-5 Pa.
#[test]
fn vacuum_limit_aligns_the_axis_with_the_primer() {
    let model = model();
    let ax = axes(&model);
    let pv = ax.up * 0.3 + ax.down;
    let y = state(&model, 150_000.0, 2_500.0, 15.0, 0.0, Vector3::zeros(), pv);
    let (ub, _) = model.body_axis(0.1, &y);
    let angle = ub.angle(&pv);
    assert!(angle < 1e-8, "angle to p_V {angle:e}");
}

/// Degenerate cases: no NaN, and the documented limits.
#[test]
fn limits_of_the_optimality_condition() {
    let model = model();
    let drag = drag_model(0.3);
    let ax = axes(&model);
    let tau = 0.01;
    let finite = |m: &EndoModel, y: &Y| {
        use crate::endo::bvp::Rhs;
        let f = m.rhs(tau, y);
        assert!(f.iter().all(|v| v.is_finite()), "rhs {f:?}");
    };
    // The pad: V_r = 0 exactly, 1_b = 1_pV.
    let x0 = crate::endo::problem::EndoInput::from_mission(&mission()).x0;
    assert!((x0.fixed_rows::<3>(0).norm() - 1.0).abs() < 1e-15);
    let pv = ax.up + ax.down * 0.1;
    let y = join(
        &x0,
        &Half::from_column_slice(&[0.0, 0.0, 0.0, pv.x, pv.y, pv.z]),
    );
    assert!(vrel(&model, &y).norm() < 1e-15);
    let c = model.control(tau, &y);
    assert_eq!(c.case, ControlCase::Pad);
    assert!((c.body_axis - pv.normalize()).norm() < 1e-15);
    assert!(model.aero_state(tau, &y).q_pa < 1e-20);
    finite(&model, &y);
    // p_V = 0: 1_b = 1_Vr.
    let y = state(&model, 5_000.0, 200.0, 70.0, 0.0, ax.up, Vector3::zeros());
    let c = model.control(tau, &y);
    assert_eq!(c.case, ControlCase::NoPrimer);
    assert!((c.body_axis - vrel(&model, &y).normalize()).norm() < 1e-15);
    finite(&model, &y);
    // Phi = pi: 1_b = 1_pV.
    let e = vrel(&model, &y).normalize();
    for pv in [-e, -e + ax.y_g * 1e-9] {
        let y = state(&model, 5_000.0, 200.0, 70.0, 0.0, ax.up, pv);
        let c = model.control(tau, &y);
        assert_eq!(c.case, ControlCase::Antiparallel);
        assert!((c.body_axis - pv.normalize()).norm() < 1e-15);
        finite(&model, &y);
    }
    // Phi = 0 (and 1e-12): symmetric aerodynamics give exactly 1_pV; Appendix B (C_N(0) != 0)
    // gives the maximiser in the plane of V_r and u, within a degree of 1_pV at q ~ 20 kPa.
    for m in [&drag, &model] {
        for tilt in [0.0, 1e-12] {
            let u = m.y_g().cross(&e).normalize();
            let pv = (e + u * tilt) * 2.0;
            let y = state(m, 9_000.0, 400.0, 70.0, 0.0, ax.up, pv);
            let c = m.control(tau, &y);
            finite(m, &y);
            let angle = c.body_axis.angle(&pv);
            if std::ptr::eq(m, &drag) {
                assert!(angle < 1e-9, "drag-only: angle to p_V {angle:e}");
                continue;
            }
            assert!(angle < 1f64.to_radians() && angle > 0.0, "angle {angle}");
            let h_opt = m.hamiltonian_xp(tau, &y, &c.body_axis);
            for j in 0..=1000 {
                let b = -0.3 + 0.6 * j as f64 / 1000.0;
                let h = m.hamiltonian_xp(tau, &y, &(e * b.cos() + u * b.sin()));
                assert!(h <= h_opt + 1e-12, "beta {b}: {h} > {h_opt}");
            }
        }
    }
    // Speeds just above the pad threshold.
    for speed in [1e-4, 1e-2] {
        let y = state(&model, 0.0, speed, 89.0, 0.0, ax.up, ax.up + ax.down * 0.2);
        finite(&model, &y);
        let (ub, _) = model.body_axis(tau, &y);
        assert!(ub.angle(&(ax.up + ax.down * 0.2)) < 1e-6);
    }
}

/// In the launch plane (V_r and p_V normal to Y_G) both conventions give the same body
/// axis, to 1e-12 (|difference| of the unit vectors; the two searches converge to ~1e-15
/// rad on equal functions), on 200 random planar states.
#[test]
fn conventions_agree_in_the_launch_plane() {
    let (hu, zs) = (
        model_in(AeroFrame::HeadsUp),
        model_in(AeroFrame::ZeroSideslip),
    );
    let ax = axes(&hu);
    let mut rng = Rng::new(77);
    for i in 0..200 {
        let tau = hu.scales().time_nd(rng.range(0.0, 150.0));
        let gamma = rng.range(10.0, 89.0);
        let g = gamma.to_radians() + rng.range(-0.8, 0.8);
        let pv = (ax.up * g.sin() + ax.down * g.cos()) * rng.range(0.5, 2.0);
        let pr = ax.up * rng.range(-1.0, 1.0) + ax.down * rng.range(-1.0, 1.0);
        let (alt, speed) = (rng.range(200.0, 60_000.0), rng.range(5.0, 2_500.0));
        // No Earth rotation in the test state: V_r = V - omega x r is put in the plane.
        let y = state(&hu, alt, speed, gamma, 0.0, pr, pv);
        assert!(vrel(&hu, &y).dot(&ax.y_g).abs() < 1e-12);
        let (a, b) = (hu.control(tau, &y), zs.control(tau, &y));
        let diff = (a.body_axis - b.body_axis).norm();
        assert!(
            diff < 1e-12,
            "state {i}: {diff:e} ({:?} / {:?})",
            a.case,
            b.case
        );
    }
}

/// Heads-up off the launch plane: the optimum leaves the plane of p_V and V_r by at most
/// 0.1 sin(tilt of that plane against the launch plane) (measured: 0.079; the shift comes
/// from the asymmetric terms C_N(0), C_A,alpha(0), C_N,alpha2 of the fits) and beats the
/// best in-plane axis of a 4001-point scan (tolerance 1e-12 (1 + |H|)), on 100 states with
/// up to 80 m/s of cross-range V_r and p_V up to 0.2 out of the launch plane.
#[test]
fn heads_up_optimum_leaves_the_plane_by_little() {
    let model = model_in(AeroFrame::HeadsUp);
    let ax = axes(&model);
    let mut rng = Rng::new(91);
    let mut largest = 0.0f64;
    for _ in 0..100 {
        let tau = model.scales().time_nd(rng.range(20.0, 120.0));
        let gamma = rng.range(20.0, 80.0);
        let g = gamma.to_radians() + rng.range(-0.3, 0.3);
        let pv = ax.up * g.sin() + ax.down * g.cos() + ax.y_g * rng.range(-0.2, 0.2);
        let y = state(
            &model,
            rng.range(2_000.0, 40_000.0),
            rng.range(150.0, 1_500.0),
            gamma,
            rng.range(-80.0, 80.0),
            rng.vector(1.0),
            pv,
        );
        let c = model.control(tau, &y);
        assert_eq!(c.case, ControlCase::Stationary);
        let e = vrel(&model, &y).normalize();
        let w = (pv - e * pv.dot(&e)).normalize();
        let normal = e.cross(&w);
        let off = c.body_axis.dot(&normal).asin().abs();
        // sin of the angle between the plane and the launch plane (normals Y_G and `normal`).
        let tilt = normal.cross(&ax.y_g).norm();
        assert!(
            off <= 0.1 * tilt,
            "off the plane by {off} at a tilt of {tilt}"
        );
        largest = largest.max(off);
        let h_opt = model.hamiltonian_xp(tau, &y, &c.body_axis);
        let best_in_plane = (0..=4000)
            .map(|j| -0.25 + (c.phi_rad + 0.5) * j as f64 / 4000.0)
            .map(|b| model.hamiltonian_xp(tau, &y, &(e * b.cos() + w * b.sin())))
            .fold(f64::MIN, f64::max);
        assert!(best_in_plane <= h_opt + 1e-12 * (1.0 + h_opt.abs()));
    }
    assert!(
        largest > 0.01,
        "the optimum should leave the plane: at most {largest}"
    );
}

/// The vertical rise (`endo.vertical_rise_s`): before its end the body axis is the pad's
/// vertical whatever the costate, after it the optimum; the shipped default is 10 s.
#[test]
fn vertical_rise_holds_the_pad_vertical() {
    let mut m = mission();
    assert_eq!(super::mission().endo.vertical_rise_s, 0.0);
    m.endo.vertical_rise_s = 10.0;
    let model = model_of(&m);
    let x0 = crate::endo::problem::EndoInput::from_mission(&m).x0;
    let up = Vector3::new(x0[0], x0[1], x0[2]).normalize();
    let mut y = Y::zeros();
    for k in 0..6 {
        y[k] = x0[k];
    }
    // A primer pointing 60 deg away from the vertical, and some speed.
    let side = up.cross(&Vector3::z()).normalize();
    let pv = up * 0.5 + side * 0.866;
    for k in 0..3 {
        y[9 + k] = pv[k];
        y[3 + k] += up[k] * 0.01;
    }
    let t_rise = model.scales().time_nd(10.0);
    let before = model.control(0.9 * t_rise, &y);
    assert_eq!(before.case, ControlCase::VerticalRise);
    assert!((before.body_axis - up).norm() < 1e-15);
    let after = model.control(1.1 * t_rise, &y);
    assert_ne!(after.case, ControlCase::VerticalRise);
    assert!(after.body_axis.dot(&up) < 0.9, "{:?}", after);
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/ch6-m3.toml");
    let shipped = crate::mission::load_mission(&path, &[]).unwrap();
    assert_eq!(shipped.endo.vertical_rise_s, 10.0);
}
