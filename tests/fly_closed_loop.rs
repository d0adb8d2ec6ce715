//! Closed-loop flights with the first stage re-planned every cycle (the default
//! `guidance.first_stage = "closed_loop"`, Sec. 6.3): FD + AMS + junction on [t, tau_1]
//! from the simulated state each second, with the q-limit inside the plan.

mod common;

use ascent::app::fly::fly;

/// Mission 7 (Table 6.12 row 2) flown with FD: every cycle converges, the first stage is
/// re-planned each second up to HANDOVER_S before tau_1, and the insertion is within
/// issue 5's precision (Table 6.12: |dr| < 10 m, |dV| < 0.5 m/s, |dgamma| < 0.01 deg,
/// |di| < 1e-3 deg, |de| < 1e-4). Measured: dr -5e-7 m, dV 6e-10 m/s, no failures.
#[test]
fn mission_7_closed_loop_fd_reaches_its_orbit() {
    let m = common::mission("ch6-m7", &["endo.solver=fd"]);
    let out = fly(&m).unwrap_or_else(|e| panic!("{e}"));
    let s = &out.summary;
    let e = &s.errors;
    common::assert_table_6_12_precision(e, "");
    assert_eq!(s.cycles.failures, 0);
    let c = &out.flight.cycles;
    let tau1 = s.events.tau1_s.unwrap();
    let first: Vec<_> = c.iter().filter(|r| r.solver == "fd+ams").collect();
    // Cycles 0, 1, ..., up to HANDOVER_S before tau_1 (the q-limit makes tau_1 ~ 164 s).
    assert!(tau1 > 160.0, "q-limited tau_1 {tau1}");
    assert_eq!(first[0].time_s, 0.0);
    let last = first.last().unwrap().time_s;
    assert!(
        last > tau1 - ascent::fly::HANDOVER_S - 1.5 && last < tau1 - ascent::fly::HANDOVER_S,
        "last first-stage re-plan at {last} s, tau_1 {tau1} s"
    );
    assert_eq!(first.len(), last as usize + 1, "one re-plan per second");
    assert!(c
        .iter()
        .filter(|r| r.time_s > tau1)
        .all(|r| r.solver == "ams"));
}

/// Off-nominal truths (issue 5 item 5) with the first stage in closed loop, Mission 6
/// (i = 51.6 deg, non-planar), FD: the planner keeps its nominal model and re-plans from
/// the flown state each second; the insertion stays within Table 6.12's precision.
/// Measured: density +10 % dr -2e-6 m (one cycle of 1127 failed and was flown through on
/// the last plan); thrust -3 % dr 0.054 m, dV -6e-5 m/s; the jet stream dr -2e-6 m.
fn off_nominal(set: &str) {
    let m = common::mission("ch6-m6", &["endo.solver=fd", set]);
    let out = fly(&m).unwrap_or_else(|e| panic!("{set}: {e}"));
    let e = &out.summary.errors;
    common::assert_table_6_12_precision(e, set);
    // Failed cycles are counted and flown through; a handful at most.
    assert!(
        out.summary.cycles.failures <= 5,
        "{set}: {:?}",
        out.summary.cycles
    );
}

#[test]
fn mission_6_density_plus_10_percent() {
    off_nominal("truth.density_scale=1.1");
}

#[test]
fn mission_6_thrust_minus_3_percent() {
    off_nominal("truth.thrust_scale=0.97");
}

/// A 50 m/s jet stream peaking at 12 km, blowing to the north-west.
#[test]
fn mission_6_jet_stream() {
    off_nominal(
        "truth.wind={altitude_m=[8000.0,12000.0,16000.0],\
         east_mps=[0.0,-35.355,0.0],north_mps=[0.0,35.355,0.0]}",
    );
}
