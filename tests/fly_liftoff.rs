//! Closed-loop flights from lift-off with the open-loop first stage
//! (`guidance.first_stage = "open_loop"`): the whole ascent planned on the pad (FD, AMS
//! and the junction; q-limit off as in tests/liftoff_plan.rs), the atmospheric stage
//! flown on that plan's steering, AMS re-planning every second from the first cycle
//! after tau_1.
//! Missions 4 and 7 are planar (i = 28.5 deg = the launch latitude: due-east launch).

mod common;

use ascent::app::fly::fly;
use ascent::fly::CutoffReason;

fn check(name: &str) -> ascent::app::fly::FlyOutput {
    let m = common::mission(
        name,
        &[
            "endo.q_limit=false",
            "endo.solver=fd",
            "guidance.first_stage=open_loop",
        ],
    );
    let out = fly(&m).unwrap_or_else(|e| panic!("{name}: {e}"));
    let s = &out.summary;
    // Table 6.12 precision (issue 5 item 3).
    let e = &s.errors;
    common::assert_table_6_12_precision(e, name);
    assert_eq!(s.cutoff.reason, CutoffReason::Energy);
    assert_eq!(s.cycles.failures, 0, "{name}");
    // Cycle 0 is the lift-off plan; none in the atmospheric stage; AMS from the first
    // cycle after tau_1 (full throttle: 43008 / 275 = 156.393 s), warm from the lift-off
    // plan's vacuum solution.
    let c = &out.flight.cycles;
    assert_eq!((c[0].cycle, c[0].time_s), (0, 0.0));
    assert_eq!(c[0].solver, "fd+ams (lift-off plan)");
    let tau1 = s.events.tau1_s.unwrap();
    assert!((tau1 - 156.393).abs() < 1e-3, "{name}: tau_1 {tau1}");
    assert_eq!((c[1].cycle, c[1].time_s), (157, 157.0));
    assert!(c[1..].iter().all(|r| r.solver == "ams"));
    // The profile covers lift-off to cut-off, a row at least every second.
    assert_eq!(out.rows[0].t_s, 0.0);
    assert!(out
        .rows
        .windows(2)
        .all(|w| w[1].t_s > w[0].t_s && w[1].t_s - w[0].t_s <= 1.0 + 1e-9));
    out
}

#[test]
fn mission_4_from_lift_off() {
    // Measured: dr -1.4e-8 m, m(tau_f) 40841.81 kg (the open-loop plan: 40841.90 kg; 10 s
    // vertical rise; with per-arc linear gravity 40833.62 kg against a plan of
    // 40835.54 kg).
    let out = check("ch6-m4");
    assert!((out.summary.final_mass_kg - 40841.81).abs() < 1.0);
}

#[test]
fn mission_7_from_lift_off() {
    check("ch6-m7");
}

/// Off-nominal truths (issue 5 item 5) with the open-loop first stage: the atmospheric
/// stage flies the pad plan into a different state at tau_1, and the vacuum re-plans from
/// there still reach the orbit to Table 6.12 precision. Measured on Mission 4: density
/// +10 % dr -8e-7 m; thrust -3 % dr 0.026 m, dV -3e-5 m/s; a 50 m/s jet stream peaking
/// at 12 km, blowing to the north-west (head- and crosswind of the due-east launch),
/// dr -4e-7 m.
#[test]
fn mission_4_off_nominal_from_lift_off() {
    let jet = "truth.wind={altitude_m=[8000.0,12000.0,16000.0],\
               east_mps=[0.0,-35.355,0.0],north_mps=[0.0,35.355,0.0]}";
    for set in ["truth.density_scale=1.1", "truth.thrust_scale=0.97", jet] {
        let m = common::mission(
            "ch6-m4",
            &[
                "endo.q_limit=false",
                "endo.solver=fd",
                "guidance.first_stage=open_loop",
                set,
            ],
        );
        let out = fly(&m).unwrap_or_else(|e| panic!("{set}: {e}"));
        let e = &out.summary.errors;
        common::assert_table_6_12_precision(e, set);
        assert_eq!(out.summary.cycles.failures, 0, "{set}");
    }
}
