//! Failed guidance cycles: the flight flies on the last good plan, counts and reports
//! the failure, and warm-starts the next re-plan from that plan; with no plan at all it
//! stops with an error naming the cycle.

mod common;

use ascent::app::fly::fly_with;
use ascent::fly::{
    FlightState, FlyError, GuidancePlan, Replan, ReplanFailure, Replanner, SolveStats,
    VacuumReplanner,
};

/// The vacuum re-planner, made to fail on the given calls (call k is cycle k in a flight
/// from a vacuum start).
struct Flaky {
    inner: VacuumReplanner,
    fail: Box<dyn Fn(usize) -> bool>,
    calls: usize,
}

impl Replanner for Flaky {
    fn name(&self) -> &str {
        "flaky-ams"
    }
    fn handles(&self, now: &FlightState, has_plan: bool) -> bool {
        self.inner.handles(now, has_plan)
    }
    fn replan(
        &mut self,
        now: &FlightState,
        last: Option<&GuidancePlan>,
    ) -> Result<Replan, ReplanFailure> {
        let k = self.calls;
        self.calls += 1;
        if (self.fail)(k) {
            return Err(ReplanFailure {
                stats: SolveStats::vacuum(7, 1.0),
                message: format!("injected failure at call {k}"),
            });
        }
        self.inner.replan(now, last)
    }
}

fn flaky(
    m: &ascent::mission::Mission,
    fail: impl Fn(usize) -> bool + 'static,
) -> Vec<Box<dyn Replanner>> {
    vec![Box::new(Flaky {
        inner: VacuumReplanner::new(m),
        fail: Box::new(fail),
        calls: 0,
    })]
}

#[test]
fn failed_cycles_are_counted_and_the_flight_goes_on() {
    let m = common::mission("ch6-m1", &[]);
    // Three in the stage-2 burn, one in the coast, two in the stage-3 burn (from 607.8 s).
    let bad = [3, 4, 5, 300, 500, 501];
    let out = fly_with(&m, &mut flaky(&m, move |k| bad.contains(&k))).expect("flies");
    let s = &out.summary;
    assert_eq!(s.cycles.failures, 6);
    assert_eq!(s.cycles.failed_cycles, bad);
    for &k in &bad {
        let row = &out.flight.cycles[k];
        assert!(
            !row.converged && row.iterations == 7 && row.residual == 1.0,
            "{row:?}"
        );
        assert_eq!(row.solver, "flaky-ams");
    }
    assert!(out.flight.cycles[6].converged);
    // A missed second or two changes nothing that matters: Table 6.12 precision.
    let e = &s.errors;
    common::assert_table_6_12_precision(e, "");
}

#[test]
fn a_long_outage_is_flown_on_the_old_plan_and_recovered_from() {
    let m = common::mission("ch6-m1", &[]);
    // No plan from 10 s into stage 2 until well into the coast (cycle 200 = 356.39 s is
    // in stage 2, 250 in the coast): the next re-plan warm-starts from the 190-s-old plan,
    // across the staging.
    let out = fly_with(&m, &mut flaky(&m, |k| (10..250).contains(&k))).expect("flies");
    let s = &out.summary;
    assert_eq!(s.cycles.failures, 240);
    assert!(out.flight.cycles[250].converged);
    // Measured dr -2e-6 m: the re-plans after the outage remove its error entirely.
    let e = &s.errors;
    assert!(
        e.delta_r_m.abs() < 10.0 && e.delta_v_mps.abs() < 0.5,
        "{e:?}"
    );
    assert!(
        e.delta_gamma_deg.abs() < 0.01 && e.delta_i_deg.abs() < 1e-3,
        "{e:?}"
    );
}

#[test]
fn without_any_re_plan_after_the_first_the_flight_is_open_loop_but_completes() {
    let m = common::mission("ch6-m1", &[]);
    let out = fly_with(&m, &mut flaky(&m, |k| k > 0)).expect("flies");
    let s = &out.summary;
    assert_eq!(s.cycles.failures, s.cycles.count - 1);
    assert!(s.cycles.count > 500, "every cycle until the end game tried");
    // The first plan flown open loop: it lands as the truth check of `ascent plan` does
    // (measured dr 0.010 m, dV -1.2e-5 m/s; with per-arc linear gravity the plan's error
    // remained, dr -688.9 m, dV +0.82 m/s), and the energy cut-off fixes a.
    assert!(
        s.errors.delta_r_m.abs() < 50.0 && s.errors.delta_v_mps.abs() < 0.05,
        "{:?}",
        s.errors
    );
    let c = ascent::fly::EnergyCutoff::for_mission(&m).unwrap();
    assert!(c.value(&out.flight.final_state).abs() < 1e-12);
}

#[test]
fn no_plan_at_the_first_cycle_is_an_error_naming_it() {
    let m = common::mission("ch6-m1", &[]);
    let err = ascent::fly::fly(&m, &mut flaky(&m, |_| true)).unwrap_err();
    match &err {
        FlyError::NoPlan {
            cycle, t_s, solver, ..
        } => {
            assert_eq!((*cycle, *t_s, solver.as_str()), (0, 156.39, "flaky-ams"));
        }
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("guidance cycle 0"), "{err}");
}
