//! The truth check of a plan: its body-axis history flown open loop by the truth
//! simulator (inverse-square gravity, exact burnout and cut-off), so the cost of the
//! linear-gravity approximation shows as insertion errors and a final mass.

use crate::error::Error;
use crate::mission::Mission;
use crate::output::summary::{Insertion, JunctionDifference, TruthCheck};
use crate::truth::{
    start_state, Command, Phase, SteeringTable, TruthModel, TruthSettings, TruthState,
};
use crate::vacuum::plan::VacuumPlan;
use crate::vacuum::profile::SteeringPoint;
use crate::vacuum::shooting::{Arc, Duration};

/// Fly the plan's steering: fixed burns to depletion, coasts to their planned end, the last
/// burn cut off at the planned tau_f. The commanded throttle is the nominal one; the truth
/// applies the axial-acceleration law itself (Eq. 3.37).
pub fn truth_check(
    mission: &Mission,
    plan: &VacuumPlan,
    steering: &[SteeringPoint],
) -> Result<TruthCheck, Error> {
    // From lift-off the atmospheric segments burn to depletion first, under the q-limit law
    // when the plan has it inside (`endo.q_limit`).
    let settings = TruthSettings {
        q_limit: mission.endo.q_limit,
        ..TruthSettings::default()
    };
    // The table's knots are the breakpoints of its linear interpolation.
    let model = TruthModel::from_mission(mission, settings)
        .map_err(Error::Truth)?
        .with_breakpoints(steering.iter().map(|p| p.t_s).collect());
    let rows: Vec<_> = steering.iter().map(|p| (p.t_s, p.body_axis, 1.0)).collect();
    let table = SteeringTable::new(&rows).map_err(Error::Truth)?;
    let nominal = mission.vehicle.limits.nominal;
    let mut law = |t: f64, _s: &TruthState| Command {
        throttle: nominal,
        ..table.at(t)
    };
    let mut schedule: Vec<Phase> = match mission.start {
        crate::mission::Start::Liftoff => (0..mission.vehicle.first_vacuum_segment())
            .map(|segment| Phase::Burn {
                segment,
                cutoff_t_s: None,
            })
            .collect(),
        crate::mission::Start::State(_) => Vec::new(),
    };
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
    let traj = model
        .fly(&start_state(mission), &schedule, &mut law)
        .map_err(Error::Truth)?;
    let f = &traj.final_state;
    let insertion = Insertion::from_rv(&f.position_m, &f.velocity_mps, &mission.planet);
    let errors = insertion.errors(&mission.target, &mission.planet);
    // From lift-off: where the atmospheric part leaves the truth at tau_1, and the vacuum
    // part flown alone from the planned x(tau_1), so each part's share shows.
    let (at_tau1, vacuum_only) = if n_atmospheric > 0 {
        let planned = &plan.setup.start;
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
        let mut vac_mission = mission.clone();
        vac_mission.start = crate::mission::Start::State(planned.clone());
        let vt = model
            .fly(
                &start_state(&vac_mission),
                &schedule[n_atmospheric..],
                &mut law,
            )
            .map_err(Error::Truth)?;
        let vf = &vt.final_state;
        let vi = Insertion::from_rv(&vf.position_m, &vf.velocity_mps, &mission.planet);
        (at, Some(vi.errors(&mission.target, &mission.planet)))
    } else {
        (None, None)
    };
    Ok(TruthCheck {
        final_mass_kg: f.mass_kg,
        final_s: f.t_s,
        insertion,
        errors,
        at_tau1,
        vacuum_only,
    })
}
