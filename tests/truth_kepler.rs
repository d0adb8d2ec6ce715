//! Truth simulator, coast: against the exact two-body solution.

mod truth_support;

use ascent::numerics::kepler::propagate_universal;
use ascent::truth::{EventKind, Phase, TruthState};
use nalgebra::Vector3;
use truth_support::*;

/// An elliptic orbit (a = 7500 km, e = 0.1, i ~ 30 deg) coasted for exactly one period
/// returns to its start; half way it matches the universal-variable solution. The
/// integration tolerances are the mission defaults (1e-10 relative, 1e-12 absolute on the
/// scaled state); the 1 m bound is the brief's.
#[test]
fn coast_one_orbit_matches_kepler() {
    let mu: f64 = 3.986004418e14;
    let (a, e): (f64, f64) = (7_500_000.0, 0.1);
    let rp = a * (1.0 - e);
    let vp = (mu * (1.0 + e) / rp).sqrt();
    let (si, ci) = 30f64.to_radians().sin_cos();
    let r0 = Vector3::new(rp, 0.0, 0.0);
    let v0 = Vector3::new(0.0, vp * ci, vp * si);
    let period = 2.0 * std::f64::consts::PI * (a * a * a / mu).sqrt();
    let start = TruthState {
        t_s: 100.0,
        position_m: r0,
        velocity_mps: v0,
        mass_kg: 40_000.0,
        segment: 2,
        segment_propellant_used_kg: 0.0,
    };
    let m = model(generic_vehicle(0.3), nominal_truth(), Default::default());
    let mut no_steering = |_t: f64, _s: &TruthState| unreachable!("no steering in a coast");
    let half = Phase::Coast {
        until_t_s: 100.0 + 0.5 * period,
    };
    let full = Phase::Coast {
        until_t_s: 100.0 + period,
    };
    let traj = m.fly(&start, &[half, full], &mut no_steering).unwrap();

    let kepler = propagate_universal(&r0, &v0, 0.5 * period, mu).unwrap();
    let mid = traj
        .samples
        .iter()
        .find(|s| s.t_s == 100.0 + 0.5 * period)
        .unwrap();
    let err_mid = (mid.r_m - kepler.r).norm();
    assert!(err_mid < 1.0, "half orbit: position error {err_mid:.3e} m");

    let end = &traj.final_state;
    assert_eq!(
        end.t_s,
        100.0 + period,
        "coast ends exactly at its end time"
    );
    let err = (end.position_m - r0).norm();
    let err_v = (end.velocity_mps - v0).norm();
    assert!(err < 1.0, "one orbit: position error {err:.3e} m");
    assert!(err_v < 1e-3, "one orbit: velocity error {err_v:.3e} m/s");
    assert_eq!(end.mass_kg, 40_000.0);

    // Samples every second on the integer grid, plus the phase ends.
    let grid: Vec<_> = traj
        .samples
        .iter()
        .filter(|s| s.t_s.fract() == 0.0)
        .collect();
    assert!(
        grid.len() as f64 >= period.floor() - 1.0,
        "{} grid samples",
        grid.len()
    );
    assert!(traj
        .samples
        .windows(2)
        .all(|w| w[1].t_s - w[0].t_s <= 1.0 + 1e-9 && w[1].t_s >= w[0].t_s));
    let kinds: Vec<_> = traj.events.iter().map(|e| e.kind).collect();
    assert_eq!(kinds, vec![EventKind::CoastEnd, EventKind::CoastEnd]);
    assert!(traj
        .samples
        .iter()
        .all(|s| s.thrust_n == 0.0 && s.segment.is_none()));
}
