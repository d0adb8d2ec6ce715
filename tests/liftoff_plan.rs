//! Whole ascents from lift-off: atmospheric solver + AMS joined by the fixed-point
//! iteration of Sec. 5.1.

mod common;
use ascent::app::plan::plan;

#[test]
fn fd_plans_mission_4_open_loop_from_the_default_guess_and_the_truth_reaches_the_orbit() {
    // Mission 4 (Table 6.10, 185.2 km, i = 28.5 deg), q-limit off as in the open-loop
    // tables: tau_1 is the full-throttle 156.39 s.
    let m = common::mission("ch6-m4", &["endo.q_limit=false", "endo.solver=fd"]);
    let out = plan(&m).expect("converges");
    let s = &out.summary;
    assert!(s.converged);
    assert!(
        (s.events.tau1_s.unwrap() - 156.393).abs() < 1e-3,
        "tau1 {:?}",
        s.events.tau1_s
    );
    assert!((s.events.meco_s.unwrap() - s.events.tau1_s.unwrap() - 202.74).abs() < 0.01);
    // The junction converged: the solvers list fd, ams, junction.
    let names: Vec<&str> = s.solvers.iter().map(|x| x.name.as_str()).collect();
    assert_eq!(names, ["fd", "ams", "junction"]);
    assert!(s.solvers[2].residual_norm <= 1e-9);
    // Flown open loop by the truth simulator (aerodynamics, inverse-square gravity) the
    // plan reaches its orbit: measured dr -519 m, dV +0.39 m/s, dgamma -0.0001 deg (10 s
    // vertical rise). The radius error is the AMS linear-gravity model's, not the
    // atmospheric grid's (200 nodes: -481 m); the vacuum missions' truth checks show the
    // same 0.7-2.2 km (README). Bound 1 km.
    let t = s.truth_check.as_ref().unwrap();
    assert!(
        t.errors.dr_m.expect("four/five target").abs() < 1000.0
            && t.errors.dv_mps.expect("four/five target").abs() < 1.0,
        "{:?}",
        t.errors
    );
    assert!(
        t.errors.dgamma_deg.expect("four/five target").abs() < 0.02
            && t.errors.di_deg.abs() < 0.005,
        "{:?}",
        t.errors
    );
    assert!((t.final_mass_kg - s.final_mass_kg).abs() < 1.0);
    // The profile covers lift-off to insertion, a row at least every second.
    assert_eq!(out.rows.first().unwrap().t_s, 0.0);
    assert!(out
        .rows
        .windows(2)
        .all(|w| w[1].t_s > w[0].t_s && w[1].t_s - w[0].t_s <= 1.0 + 1e-9));
}

#[test]
fn split_stage_drag_only_vehicle_in_an_exponential_atmosphere_plans_and_flies() {
    let path =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/generality.toml");
    let m = ascent::mission::load_mission(&path, &[]).expect("loads");
    assert_eq!(
        m.vehicle.first_vacuum_segment(),
        2,
        "two atmospheric segments"
    );
    let out = plan(&m).expect("converges");
    let s = &out.summary;
    // Both atmospheric segments appear in the profile, the jettison happens at their seam.
    assert!(
        out.rows.iter().any(|r| r.phase == "stage1a")
            && out.rows.iter().any(|r| r.phase == "stage1b")
    );
    let seam = out
        .rows
        .windows(2)
        .find(|w| w[0].phase == "stage1a" && w[1].phase == "stage1b")
        .unwrap();
    assert!(
        seam[0].mass_kg - seam[1].mass_kg > 500.0,
        "jettison of 500 kg plus propellant"
    );
    // Measured truth-check errors: dr -0.02 m, dV 4e-5 m/s (from the grid's x(tau_1),
    // `endo.junction_state = "grid"`: dr -95 m, dV 0.069 m/s, the grid's 8.6 m and 0.089
    // m/s at tau_1 carried through the vacuum flight).
    let t = s.truth_check.as_ref().unwrap();
    assert!(
        t.errors.dr_m.expect("four/five target").abs() < 1.0
            && t.errors.dv_mps.expect("four/five target").abs() < 1e-3,
        "{:?}",
        t.errors
    );
}
