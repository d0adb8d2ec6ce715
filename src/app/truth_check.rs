//! The truth check of a plan: its body-axis history flown open loop by the truth
//! simulator (inverse-square gravity, exact burnout and cut-off), so the cost of the
//! linear-gravity approximation shows as insertion errors and a final mass.

use super::steering_flight::{atmospheric_schedule, SteeringFlight};
use crate::error::Error;
use crate::mission::Mission;
use crate::output::outcome::{insertion_checks, largest};
use crate::output::summary::{Insertion, JunctionDifference, TruthCheck};
use crate::truth::{start_state, Phase, TruthState};
use crate::vacuum::plan::{VacuumPlan, VacuumStart};
use crate::vacuum::profile::SteeringPoint;
use crate::vacuum::shooting::{Arc, Duration};

/// Fly the plan's steering: fixed burns to depletion, coasts to their planned end, the last
/// burn cut off at the planned tau_f. The commanded throttle is the nominal one; the truth
/// applies the axial-acceleration law itself (Eq. 3.37). From lift-off `grid_tau1` is the
/// atmospheric grid's x(tau_1), which `at_tau1` compares with the truth (the vacuum arcs
/// start there, or, with `endo.junction_state = "flown"`, from the flown state).
pub fn truth_check(
    mission: &Mission,
    plan: &VacuumPlan,
    atmospheric: &[SteeringPoint],
    vacuum: &[SteeringPoint],
    grid_tau1: Option<&VacuumStart>,
) -> Result<TruthCheck, Error> {
    // From lift-off the atmospheric segments burn to depletion first, under the q-limit law
    // when the plan has it inside (`endo.q_limit`).
    let flight = SteeringFlight::new(mission, atmospheric, vacuum)?;
    let mut schedule = atmospheric_schedule(mission);
    let mut t = plan.setup.start.time_s;
    for ((arc, seg), d) in plan
        .setup
        .problem
        .arcs
        .iter()
        .zip(&plan.setup.arc_segments)
        .zip(plan.durations_s())
    {
        t += d;
        schedule.push(match (arc, seg) {
            (Arc::Coast { .. }, _) => Phase::Coast { until_t_s: t },
            (
                Arc::Burn {
                    duration: Duration::Free { .. },
                    ..
                },
                Some(s),
            ) => Phase::Burn {
                segment: *s,
                cutoff_t_s: Some(t),
            },
            (Arc::Burn { .. }, Some(s)) => Phase::Burn {
                segment: *s,
                cutoff_t_s: None,
            },
            (Arc::Burn { .. }, None) => {
                return Err(Error::Other(
                    "truth check: burn arc without a segment".into(),
                ))
            }
        });
    }
    let n_atmospheric = schedule.len() - plan.setup.problem.arcs.len();
    let traj = flight.fly(&start_state(mission), &schedule)?;
    let f = &traj.final_state;
    let insertion = Insertion::from_rv(&f.position_m, &f.velocity_mps, &mission.planet);
    let errors = insertion.errors(&mission.target, &mission.planet);
    // From lift-off: where the atmospheric part leaves the truth at tau_1, and the vacuum
    // part flown alone from the planned x(tau_1), so each part's share shows.
    let (at_tau1, vacuum_only) = if n_atmospheric > 0 {
        let planned = grid_tau1.unwrap_or(&plan.setup.start);
        let at = traj
            .samples
            .iter()
            .find(|s| s.phase == n_atmospheric)
            .map(|s| JunctionDifference {
                dposition_m: (s.r_m - planned.position_m).norm(),
                dvelocity_mps: (s.v_mps - planned.velocity_mps).norm(),
                dradius_m: s.r_m.norm() - planned.position_m.norm(),
                dspeed_mps: s.v_mps.norm() - planned.velocity_mps.norm(),
                dmass_kg: s.mass_kg - planned.mass_kg,
            });
        let vt = flight.fly(
            &TruthState::from_start(&plan.setup.start),
            &schedule[n_atmospheric..],
        )?;
        let vf = &vt.final_state;
        let vi = Insertion::from_rv(&vf.position_m, &vf.velocity_mps, &mission.planet);
        (at, Some(vi.errors(&mission.target, &mission.planet)))
    } else {
        (None, None)
    };
    let tolerance = mission.truth.check_tolerance;
    let checks = insertion_checks(
        &insertion,
        &errors,
        &mission.target,
        &mission.planet,
        &tolerance,
    );
    Ok(TruthCheck {
        final_mass_kg: f.mass_kg,
        final_s: f.t_s,
        insertion,
        errors,
        at_tau1,
        vacuum_only,
        within_tolerance: checks.iter().all(|c| c.within),
        tolerance,
        largest_error: largest(&checks).cloned(),
    })
}
