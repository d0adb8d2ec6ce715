//! Table 7.5: closed-loop flights of Ch. 7 Mission 1 (385.2 km circular, i = 51.6 deg) from
//! the initial guesses 3, 5 and 8 of Table 7.2, FD, first stage in closed loop.
//!
//! Measured (`ascent fly missions/ch7-m1.toml --set endo.solver=fd --set guess.r1_km=...`):
//! all three fly to one extremal, m(tau_f) 39347.95 kg (tau_1 164.24 s, coast 536.84 s,
//! stage-3 burn 192.88 s, tau_f 1096.70 s; the Mission 3 385.2 km row), agreeing to 0.01 kg.
//! (With per-arc linear gravity in the vacuum arcs: 39330.87 kg, coast 551.36 s.)
//! The dissertation's three FPI flights agree within 5 kg (38190.85-38195.69 kg).
//!
//! With the node free, the 51.6 deg orbit can be entered on its ascending (northeast
//! launch) or descending (southeast launch) pass, both optima. The lift-off guess starts on
//! the pass `target.descending` names (`vacuum::liftoff::guess_plane`; ascending here).
//! Before that rule the pass came from a rounding tie, guess 5 started southbound, and its
//! flight found the descending extremal, 27.4 kg heavier (39358.29 kg, coast 557.97 s).

mod common;

use ascent::app::fly::fly;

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
fn guesses_3_5_and_8_fly_to_one_extremal() {
    let g3 = flight(50.0, 2200.0, 25.0, 51.0);
    let g5 = flight(50.0, 2400.0, 30.0, 47.0);
    let g8 = flight(60.0, 2400.0, 25.0, 45.0);
    for (id, g) in [(5, g5), (8, g8)] {
        assert!(
            (g.0 - g3.0).abs() < 0.05,
            "guess 3 {g3:?}, guess {id} {g:?}"
        );
        assert!(
            (g.1 - g3.1).abs() < 0.01,
            "coast: guess 3 {g3:?}, guess {id} {g:?}"
        );
    }
    assert!((g3.0 - 39347.95).abs() < 0.5, "guess 3 {g3:?}");
}
