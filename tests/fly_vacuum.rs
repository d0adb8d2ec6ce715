//! Closed-loop vacuum flights (`ascent fly` from a `[start]` state): the truth simulator
//! flies, AMS re-plans every second from the simulated state, the last burn is cut off on
//! the target energy. Precision as issue 5 item 3 (Table 6.12): |dr| < 10 m,
//! |dV| < 0.5 m/s, |dgamma| < 0.01 deg, |di| < 1e-3 deg, |de| < 1e-4, |dOmega| < 1e-3 deg.

mod common;

use ascent::app::fly::{fly, FlyOutput};
use ascent::fly::{CutoffReason, EnergyCutoff, FlightEventKind};
use ascent::mission::CutoffRule;
use ascent::output::flight::InsertionPrecision;

/// Table 6.12 precision (issue 5 item 3); Omega only where the target fixes it.
fn assert_precise(e: &InsertionPrecision, what: &str) {
    let ok = e.delta_r_m.abs() < 10.0
        && e.delta_v_mps.abs() < 0.5
        && e.delta_gamma_deg.abs() < 0.01
        && e.delta_i_deg.abs() < 1e-3
        && e.delta_e.abs() < 1e-4
        && e.delta_omega_deg.is_none_or(|o| o.abs() < 1e-3);
    assert!(ok, "{what}: insertion errors {e:?}");
}

fn flown(name: &str, set: &[&str]) -> (ascent::mission::Mission, FlyOutput) {
    let m = common::mission(name, set);
    let out = fly(&m).unwrap_or_else(|e| panic!("{name} {set:?}: {e}"));
    (m, out)
}

#[test]
fn mission_1_reaches_its_orbit_and_cuts_off_on_the_target_energy() {
    let (m, out) = flown("ch6-m1", &[]);
    let s = &out.summary;
    assert_precise(&s.errors, "ch6-m1");
    // Measured: every error below 1e-6 m, 1e-9 m/s, 1e-10 deg: the truth (inverse-square
    // gravity) and the plan (the same field along the path) differ little over the last
    // 1-2 s.
    assert!(s.errors.delta_r_m.abs() < 1e-3, "{:?}", s.errors);
    assert_eq!(s.cutoff.reason, CutoffReason::Energy);
    assert_eq!(s.cutoff.rule, CutoffRule::Energy);
    // The cut-off is located on the energy condition to the event tolerance.
    let c = EnergyCutoff::for_mission(&m).unwrap();
    assert!(c.value(&out.flight.final_state).abs() < 1e-12);
    // One cycle a second from 156.39 s until the end game 2 s before tau_f: 595 re-plans,
    // the first cold (18 Newton iterations, as `ascent plan`), none failing. (With per-arc
    // linear gravity: 602 re-plans, 15 iterations, the coast 6.4 s longer.)
    let cy = &s.cycles;
    assert_eq!((cy.count, cy.failures), (595, 0), "{cy:?}");
    assert_eq!(out.flight.cycles[0].iterations, 18);
    let eg = cy.endgame_t_s.unwrap();
    assert!(s.events.final_s - eg > 1.0 && s.events.final_s - eg <= 2.0 + 1e-9);
    // Burn-coast-burn as planned: stage 2 to depletion (208.19 s), the optimal coast, the
    // free stage-3 burn. The open-loop plan (38913.691 kg, the independent optimum's
    // 38913.7 kg) lands on the orbit in its truth check, and the closed loop flies it:
    // measured 38913.691 kg, coast 236.81 s. (With per-arc linear gravity the plan,
    // 38915.89 kg, missed by 689 m and the closed loop paid 3.1 kg: 38912.761 kg.)
    let ev = &s.events;
    assert!(
        (ev.meco_s.unwrap() - ev.tau1_s.unwrap() - 208.195).abs() < 0.01,
        "{ev:?}"
    );
    assert!((s.coast_s - 236.81).abs() < 0.1, "coast {}", s.coast_s);
    assert!(
        (s.final_mass_kg - 38913.69).abs() < 0.05,
        "{}",
        s.final_mass_kg
    );
    let kinds: Vec<_> = s.flight_events.iter().map(|e| e.kind).collect();
    assert!(matches!(
        kinds[..],
        [
            FlightEventKind::Burnout { segment: 1 },
            FlightEventKind::Jettison { segment: 1, .. },
            FlightEventKind::CoastStart { segment: 2 },
            FlightEventKind::Ignition { segment: 2 },
            FlightEventKind::EndGame,
            FlightEventKind::Cutoff {
                segment: 2,
                reason: CutoffReason::Energy
            },
        ]
    ));
}

#[test]
fn mission_2_reaches_its_orbit_and_node() {
    let (_, out) = flown("ch6-m2", &[]);
    let s = &out.summary;
    assert_precise(&s.errors, "ch6-m2");
    assert!(s.errors.delta_omega_deg.is_some());
    assert_eq!(s.cycles.failures, 0);
}

#[test]
fn cutoff_by_the_clock_is_also_precise_in_nominal_flight() {
    let (_, out) = flown("ch6-m1", &["guidance.cutoff=time"]);
    assert_eq!(out.summary.cutoff.reason, CutoffReason::Time);
    assert_precise(&out.summary.errors, "ch6-m1, cut-off at tau_f");
}

#[test]
fn thrust_three_percent_low_still_reaches_the_orbit() {
    // The planner models the nominal thrust; every re-plan starts from where the weaker
    // truth engine got to, and the energy cut-off absorbs the deficit of the last 1-2 s.
    // Measured (ch6-m1): dr 0.025 m, dV -3e-5 m/s, dgamma 5e-5 deg, di -1.6e-7 deg.
    for name in ["ch6-m1", "ch6-m2"] {
        let (_, out) = flown(name, &["truth.thrust_scale=0.97"]);
        let s = &out.summary;
        assert_precise(&s.errors, &format!("{name}, thrust x0.97"));
        assert_eq!(s.cycles.failures, 0, "{name}");
        assert_eq!(s.cutoff.reason, CutoffReason::Energy);
    }
}

#[test]
fn mass_flow_three_percent_high_still_reaches_the_orbit() {
    let (_, out) = flown("ch6-m1", &["truth.mass_flow_scale=1.03"]);
    assert_precise(&out.summary.errors, "ch6-m1, mass flow x1.03");
    // Stage 2 burns out 3 % early: 208.19 / 1.03 s.
    let ev = &out.summary.events;
    let burn = ev.meco_s.unwrap() - ev.tau1_s.unwrap();
    assert!((burn - 208.195 / 1.03).abs() < 0.01, "stage 2 burn {burn}");
}

#[test]
fn one_row_per_cycle_on_the_cycle_grid() {
    let (m, out) = flown("ch6-m1", &["guidance.cycle_s=2.5", "guidance.endgame_s=5"]);
    let cycles = &out.flight.cycles;
    assert_eq!(cycles.len(), out.summary.cycles.count);
    let t0 = 156.39;
    for (k, c) in cycles.iter().enumerate() {
        assert_eq!(c.cycle, k);
        assert!((c.time_s - (t0 + 2.5 * k as f64)).abs() < 1e-9, "{c:?}");
        assert!(c.converged && c.solver == "ams");
    }
    assert_precise(&out.summary.errors, "2.5 s cycle");
    // The phase column follows the flight: stage 2, then the coast, then stage 3.
    let phases: Vec<&str> = cycles.iter().map(|c| c.phase.as_str()).collect();
    let mut seen: Vec<&str> = phases.clone();
    seen.dedup();
    assert_eq!(seen, ["stage2", "coast", "stage3"]);
    assert_eq!(m.guidance.cycle_s, 2.5);
}
