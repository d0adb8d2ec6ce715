//! The coast of Sec. 5.3.2 (exact f and g by universal variables, and the truncated series
//! of Eq. 5.73) against the truth simulator's numerically integrated Kepler coast, for
//! coasts from 10 s to 3000 s from the insertion state of Mission 1 (the MECO state's
//! orbit reaches the ground before 3000 s).

mod common;
use ascent::numerics::kepler::{propagate_series, propagate_universal};
use ascent::truth::{start_state, Phase, TruthModel, TruthSettings, TruthState};
use nalgebra::Vector3;

#[test]
fn coast_matches_the_truth_simulator_from_10_to_3000_s() {
    let m = common::mission("ch6-m1", &[]);
    let mu = m.planet.mu_m3_s2;
    let out = ascent::app::plan::plan(&m).unwrap();
    // The plan's insertion row (152 x 218 km orbit).
    let meco = out.rows.last().unwrap();
    let r0 = Vector3::new(meco.x_m, meco.y_m, meco.z_m);
    let v0 = Vector3::new(meco.vx_mps, meco.vy_mps, meco.vz_mps);
    let model = TruthModel::from_mission(&m, TruthSettings::default()).unwrap();
    let base = start_state(&m);
    let start = TruthState {
        t_s: meco.t_s,
        position_m: r0,
        velocity_mps: v0,
        mass_kg: meco.mass_kg,
        segment: 2,
        ..base
    };
    let mut no_steering = |_t: f64, _s: &TruthState| unreachable!("a coast needs no steering");
    for &(dt, series_tol_m) in &[
        (10.0, 1e-6),
        (100.0, 1e-4),
        (300.0, 0.2),
        (1000.0, f64::INFINITY),
        (3000.0, f64::INFINITY),
    ] {
        let traj = model
            .fly(
                &start,
                &[Phase::Coast {
                    until_t_s: meco.t_s + dt,
                }],
                &mut no_steering,
            )
            .unwrap();
        let truth = &traj.final_state;
        let exact = propagate_universal(&r0, &v0, dt, mu).unwrap();
        // Universal variables vs the Dormand-Prince coast at rel_tol 1e-10: measured 9e-9 m
        // at 10 s growing to 1.2e-3 m at 3000 s (the integrator's error); asserted 1 cm and
        // 1e-5 m/s.
        let dr = (exact.r - truth.position_m).norm();
        let dv = (exact.v - truth.velocity_mps).norm();
        assert!(
            dr < 1e-2 && dv < 1e-5,
            "dt {dt}: universal vs truth {dr:.3e} m, {dv:.3e} m/s"
        );
        // Eq. 5.73 with 8 terms (the dissertation's choice): a short-coast approximation.
        // Measured against truth: 9e-9 m at 10 s, 1.4e-7 m at 100 s, 0.07 m at 300 s, then
        // 1.1 km at 1000 s and 6200 km at 3000 s: the truncated series diverges for the
        // long coasts (the optimal coasts here are 240-520 s), which is why the exact
        // Lagrange coefficients are the default.
        let series = propagate_series(&r0, &v0, dt, mu, 8);
        let ds = (series.r - truth.position_m).norm();
        if series_tol_m.is_finite() {
            assert!(ds < series_tol_m, "dt {dt}: series vs truth {ds:.3e} m");
        } else {
            assert!(
                ds > 100.0,
                "dt {dt}: series unexpectedly close ({ds:.3e} m)"
            );
        }
        eprintln!("dt {dt:6} s: universal {dr:.2e} m, series(8) {ds:.2e} m");
    }
}
