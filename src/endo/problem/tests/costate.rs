//! The costate equations (Eqs. 3.25-3.27) against central differences of the Hamiltonian
//! (Eq. 3.24) at a fixed body axis.

use super::*;
use crate::endo::bvp::Rhs;

/// A test state: time (s), altitude (m), relative speed (m/s), flight-path angle (deg),
/// lateral speed (m/s), angle of attack and roll of the fixed 1_b (rad).
struct Case {
    name: &'static str,
    t_s: f64,
    altitude_m: f64,
    speed_mps: f64,
    gamma_deg: f64,
    lateral_mps: f64,
    alpha: f64,
    roll: f64,
}

const fn case(
    name: &'static str,
    t_s: f64,
    altitude_m: f64,
    speed_mps: f64,
    gamma_deg: f64,
    alpha: f64,
    roll: f64,
) -> Case {
    Case {
        name,
        t_s,
        altitude_m,
        speed_mps,
        gamma_deg,
        lateral_mps: 0.0,
        alpha,
        roll,
    }
}

/// Pad to 60 km; US76 layer boundaries (11.02, 20.06, 32.16, 47.35, 51.41 km geometric)
/// are kept clear of the 13 mm position step. Mach numbers at 8 km (a = 308.1 m/s):
/// 0.90, 0.95, 1.00, 1.05, 1.10.
const CASES: [Case; 18] = [
    case("near pad, 2 m/s", 0.5, 2.0, 2.0, 89.0, 0.05, 0.0),
    case("near pad, 2 m/s, alpha < 0", 0.5, 2.0, 2.0, 89.0, -0.2, 0.0),
    case("low speed", 10.0, 300.0, 60.0, 88.0, 0.1, 0.0),
    case("subsonic", 40.0, 5_000.0, 200.0, 75.0, 0.04, 0.0),
    case("Mach 0.90", 55.0, 8_000.0, 277.3, 60.0, 0.03, 0.0),
    case("Mach 0.95", 55.0, 8_000.0, 292.7, 60.0, -0.03, 0.0),
    case("Mach 1.00", 55.0, 8_000.0, 308.1, 60.0, 0.02, 0.0),
    case("Mach 1.05", 55.0, 8_000.0, 323.5, 60.0, -0.05, 0.0),
    case("Mach 1.10", 55.0, 8_000.0, 338.9, 60.0, 0.08, 0.0),
    case("supersonic", 80.0, 15_000.0, 700.0, 45.0, 0.06, 0.0),
    case("high alpha +", 70.0, 12_000.0, 500.0, 50.0, 0.6, 0.0),
    case("high alpha -", 70.0, 12_000.0, 500.0, 50.0, -0.6, 0.0),
    case("out of plane", 60.0, 9_000.0, 350.0, 55.0, 0.1, 0.7),
    case(
        "out of plane, alpha < 0",
        60.0,
        9_000.0,
        350.0,
        55.0,
        -0.15,
        -1.0,
    ),
    case("Mach 5", 120.0, 30_000.0, 1_500.0, 30.0, 0.02, 0.0),
    Case {
        name: "cross-range V_r",
        t_s: 60.0,
        altitude_m: 9_000.0,
        speed_mps: 350.0,
        gamma_deg: 55.0,
        lateral_mps: 40.0,
        alpha: 0.08,
        roll: 0.3,
    },
    Case {
        name: "cross-range V_r, alpha < 0",
        t_s: 90.0,
        altitude_m: 20_000.0,
        speed_mps: 900.0,
        gamma_deg: 40.0,
        lateral_mps: -150.0,
        alpha: -0.05,
        roll: -0.4,
    },
    case(
        "Mach 7, thin air",
        150.0,
        56_000.0,
        2_100.0,
        20.0,
        -0.01,
        0.0,
    ),
];

/// -dH/dx from [`EndoModel::costate_rates`] against central differences of H at fixed 1_b.
///
/// Steps: 1e-8 R0 (64 mm) in r, 1e-9 (8 mm/s) in V, or 1e-10 below 10 m/s, where alpha
/// changes by 1e-9/|V_r| per unit step. Truncation: the steepest scale in r is the density
/// scale height (~7 km = 1.1e-3 R0), (h/L)^2 ~ 1e-10 relative; near Mach 1 the fits vary on
/// dMa ~ 0.01 while a V step moves Ma by 2.6e-6 ((2.6e-4)^2 ~ 7e-8 relative). Rounding:
/// the altitude |r| - 1 carries the ulp of |r| (1.4e-9 m against a 0.13 m difference,
/// 1e-8 relative), and |H| <= ~30 gives eps 30 / (2h) ~ 3e-7 absolute in V, 3e-6 at the
/// 1e-10 steps. Observed: <= 5e-8 relative. Tolerance: 1e-6 (1 + |dH/dx|) per component,
/// with |dH/dx| the norm of the half (r or V) being compared. Both conventions; the fixed
/// 1_b has the docs/model.md alpha (zero sideslip; heads-up in the launch plane, otherwise the
/// pitch-plane angle of 1_Vr, computed here from its definition).
#[test]
fn costate_rates_match_central_differences_of_h() {
    for frame in FRAMES {
        costate_rates_match_in(frame);
    }
}

fn costate_rates_match_in(frame: AeroFrame) {
    let model = model_in(frame);
    let mut rng = Rng::new(7);
    for c in &CASES {
        let tau = model.scales().time_nd(c.t_s);
        let (pr, pv) = (rng.vector(1.0), rng.vector(1.0));
        let y = state(
            &model,
            c.altitude_m,
            c.speed_mps,
            c.gamma_deg,
            c.lateral_mps,
            pr,
            pv,
        );
        let ub = axis_at(&model, &y, c.alpha, c.roll);
        let a = model.aero_state_at(tau, &y, &ub);
        let expected = if frame == AeroFrame::HeadsUp && (c.roll != 0.0 || c.lateral_mps != 0.0) {
            let e = vrel(&model, &y).normalize();
            let n = model.y_g().cross(&ub).normalize();
            (-e.dot(&n)).atan2(e.dot(&ub))
        } else {
            c.alpha
        };
        assert!(
            (a.alpha_rad - expected).abs() < 1e-9,
            "{:?} {}: alpha {} != {expected}",
            frame,
            c.name,
            a.alpha_rad,
        );
        let analytic = model.costate_rates(tau, &y, &ub);
        let steps = [1e-8, 1e-8, 1e-8, 1e-9, 1e-9, 1e-9].map(|h| {
            if c.speed_mps < 10.0 && h < 1e-8 {
                1e-10
            } else {
                h
            }
        });
        let mut fd = Half::zeros();
        for k in 0..6 {
            let (mut up, mut dn) = (y, y);
            up[k] += steps[k];
            dn[k] -= steps[k];
            // The step actually taken (r ~ 1 has ulp 1e-16, 5e-8 of the step).
            fd[k] = -(model.hamiltonian_xp(tau, &up, &ub) - model.hamiltonian_xp(tau, &dn, &ub))
                / (up[k] - dn[k]);
        }
        for half in 0..2 {
            let (a3, f3) = (
                analytic.fixed_rows::<3>(3 * half),
                fd.fixed_rows::<3>(3 * half),
            );
            let err = (a3 - f3).amax();
            let tol = 1e-6 * (1.0 + a3.norm());
            assert!(
                err < tol,
                "{frame:?} {} (Mach {:.3}, q {:.0} Pa, alpha {:.3}): {} part analytic {:?} \
                 fd {:?} err {err:e} >= {tol:e}",
                c.name,
                a.mach,
                a.q_pa,
                a.alpha_rad,
                ["r", "V"][half],
                a3.as_slice(),
                f3.as_slice()
            );
        }
    }
}

/// The rhs is (f1, f2) at the optimal axis: f1 = state_rates, f2 = costate_rates there.
#[test]
fn rhs_is_state_and_costate_rates_at_the_optimal_axis() {
    let model = model();
    let ax = axes(&model);
    let y = state(
        &model,
        9_000.0,
        350.0,
        55.0,
        3.0,
        ax.down * 0.3,
        ax.up * 0.6 + ax.down * 0.8,
    );
    let tau = model.scales().time_nd(60.0);
    let (ub, _) = model.body_axis(tau, &y);
    let f = model.rhs(tau, &y);
    let x = model.state_rates(tau, &y, &ub);
    let p = model.costate_rates(tau, &y, &ub);
    for k in 0..6 {
        assert_eq!(f[k], x[k], "f1[{k}]");
        assert_eq!(f[6 + k], p[k], "f2[{k}]");
    }
    // Eq. 3.24's -m' term: 275 kg/s at full throttle, in kg per unit tau.
    let m_dot = 275.0 * model.scales().time_s;
    let extra = model.hamiltonian(tau, &y, &ub) - model.hamiltonian_xp(tau, &y, &ub);
    assert!((extra - m_dot).abs() < 1e-9 * m_dot, "{extra} {m_dot}");
}

/// The envelope theorem behind Eq. 3.27: with 1_b*(x) the maximiser, d/dx H(x, 1_b*(x)) =
/// dH/dx at fixed 1_b*, so the costate rates of the rhs equal -d/dx of the maximised H.
/// Same steps as above; the optimum is re-solved at every perturbed state (root tolerance
/// ~1e-15 rad, and H is stationary there, so the re-solve adds O(1e-30)). Tolerance
/// 1e-6 (1 + |dH/dx|) as above. Both conventions (heads-up: the maximum over the sphere).
#[test]
fn costate_rates_are_the_gradient_of_the_maximised_hamiltonian() {
    for frame in FRAMES {
        envelope_in(frame);
    }
}

fn envelope_in(frame: AeroFrame) {
    let model = model_in(frame);
    let ax = axes(&model);
    let mut rng = Rng::new(11);
    for &(t_s, alt, speed, gamma) in &[
        (30.0, 3_000.0, 150.0, 80.0),
        (55.0, 8_000.0, 300.0, 60.0),
        (90.0, 20_500.0, 900.0, 40.0),
    ] {
        let tau = model.scales().time_nd(t_s);
        let g = f64::to_radians(gamma - 4.0);
        let pv = (ax.up * g.sin() + ax.down * g.cos()) * 1.3 + rng.vector(0.05);
        let y = state(&model, alt, speed, gamma, 1.0, rng.vector(1.0), pv);
        let c = model.control(tau, &y);
        assert_eq!(c.case, crate::endo::problem::ControlCase::Stationary);
        let f = model.rhs(tau, &y);
        for k in 0..6 {
            let h = if k < 3 { 1e-8 } else { 1e-9 };
            let (mut up, mut dn) = (y, y);
            up[k] += h;
            dn[k] -= h;
            let hmax = |z: &Y| model.hamiltonian_xp(tau, z, &model.body_axis(tau, z).0);
            let fd = -(hmax(&up) - hmax(&dn)) / (up[k] - dn[k]);
            let scale = 1.0 + f.fixed_rows::<3>(6 + 3 * (k / 3)).norm();
            assert!(
                (f[6 + k] - fd).abs() < 1e-6 * scale,
                "{frame:?} t {t_s} s, component {k}: rhs {} fd {fd}",
                f[6 + k]
            );
        }
    }
}
