//! The truth check of a plan: its body-axis history flown open loop by the truth
//! simulator (inverse-square gravity, exact burnout and cut-off), so the cost of the
//! linear-gravity approximation shows as insertion errors and a final mass.

use crate::error::Error;
use crate::mission::Mission;
use crate::output::summary::{Insertion, TruthCheck};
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
    let traj = model
        .fly(&start_state(mission), &schedule, &mut law)
        .map_err(Error::Truth)?;
    let f = &traj.final_state;
    let insertion = Insertion::from_rv(&f.position_m, &f.velocity_mps, &mission.planet);
    let errors = insertion.errors(&mission.target, &mission.planet);
    Ok(TruthCheck {
        final_mass_kg: f.mass_kg,
        final_s: f.t_s,
        insertion,
        errors,
    })
}
