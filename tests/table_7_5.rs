//! Table 7.5: closed-loop flights of Ch. 7 Mission 1 (385.2 km circular, i = 51.6 deg) from
//! the initial guesses 3, 5 and 8 of Table 7.2, FD, first stage in closed loop.
//!
//! Measured (`ascent fly missions/ch7-m1.toml --set endo.solver=fd --set guess.r1_km=...`):
//!
//! | guess | tau_1 | meco - tau_1 | coast | stage-3 burn | tau_f | m(tau_f) kg |
//! |---|---|---|---|---|---|---|
//! | 3 (50 km, 2200 m/s, 25 deg, 51 deg) | 164.24 | 202.74 | 551.36 | 194.12 | 1112.46 | 39330.87 |
//! | 5 (50 km, 2400 m/s, 30 deg, 47 deg) | 164.20 | 202.74 | 557.97 | 192.12 | 1117.04 | 39358.29 |
//! | 8 (60 km, 2400 m/s, 25 deg, 45 deg) | 164.24 | 202.74 | 551.36 | 194.12 | 1112.46 | 39330.87 |
//!
//! Guesses 3 and 8 lead to one extremal (they agree to 0.01 kg); guess 5 to a second one,
//! 27.4 kg (0.07 %) heavier: with the node free, the 51.6 deg orbit can be entered on its
//! ascending (northeast launch) or descending (southeast launch) pass, and guess 5 finds the
//! descending one (`ascent robustness` classifies every guess so). The two differ in mass
//! because the heads-up roll is tied to the mission's Y_G (the ascending plane) and the fits
//! are not symmetric in alpha (its angle of attack at tau_1: -0.1 deg against 6.6 deg). The
//! open-loop plans from the same guesses show the same two extremals (39334.56 and
//! 39361.81 kg), so the closed loop keeps the extremal its first plan found. The
//! dissertation's three FPI flights agree within 5 kg (38190.85-38195.69 kg); it reports no
//! second extremal. This test keeps both facts.

mod common;

use ascent::run::fly::fly;

fn flight(r1_km: f64, v1_mps: f64, gamma1_deg: f64, i_deg: f64) -> (f64, f64) {
    let set = [
        "endo.solver=fd".to_string(),
        format!("guess.r1_km={r1_km}"),
        format!("guess.v1_mps={v1_mps}"),
        format!("guess.gamma1_deg={gamma1_deg}"),
        format!("guess.inclination_deg={i_deg}"),
    ];
    let set: Vec<&str> = set.iter().map(String::as_str).collect();
    let m = common::mission("ch7-m1", &set);
    let out = fly(&m).unwrap_or_else(|e| panic!("guess ({r1_km}, {v1_mps}): {e}"));
    let s = &out.summary;
    assert_eq!(s.cycles.failures, 0);
    assert!(s.errors.delta_r_m.abs() < 10.0 && s.errors.delta_v_mps.abs() < 0.5);
    (s.final_mass_kg, s.coast_s)
}

#[test]
fn guesses_3_and_8_fly_to_one_extremal_and_guess_5_to_a_heavier_one() {
    let g3 = flight(50.0, 2200.0, 25.0, 51.0);
    let g5 = flight(50.0, 2400.0, 30.0, 47.0);
    let g8 = flight(60.0, 2400.0, 25.0, 45.0);
    assert!((g3.0 - g8.0).abs() < 0.05, "guess 3 {g3:?}, guess 8 {g8:?}");
    assert!((g3.0 - 39330.87).abs() < 0.5, "guess 3 {g3:?}");
    assert!((g5.0 - 39358.29).abs() < 0.5, "guess 5 {g5:?}");
}
