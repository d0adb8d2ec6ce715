//! The open-loop first stage (mission `guidance.first_stage = "open_loop"`): the whole
//! ascent planned once on the pad (atmospheric solver + AMS joined by Sec. 5.1, with the
//! path constraints inside the plan, [`crate::junction::throttle`]), the atmospheric
//! stage flown on that plan's steering, and the vacuum re-planner taking over at the
//! first cycle after tau_1, warm-started from the plan's vacuum solution. This is the
//! guidance scheme of the dissertation's Sec. 1 (open loop in the dense atmosphere,
//! closed loop in vacuum).

use super::plan::{GuidancePlan, PlannedPhase};
use super::replanner::{FlightState, Replan, ReplanFailure, Replanner, SolveStats};
use crate::junction::throttle::plan_with_path_constraints;
use crate::junction::{AscentPlan, JunctionInput};
use crate::mission::Mission;
use crate::truth::SteeringTable;

/// Spacing of the atmospheric steering table (s): the body axis from the optimality
/// condition at the plan's interpolated states, interpolated linearly in between.
pub const TABLE_STEP_S: f64 = 0.25;

/// Plans once, from the pad; hands over to the next re-planner of the list after.
#[derive(Debug, Clone)]
pub struct OpenLoopFirstStage {
    /// The junction's input, built once for the flight.
    input: JunctionInput,
    name: String,
}

impl OpenLoopFirstStage {
    pub fn new(mission: &Mission) -> Self {
        let solver = mission.endo.solver.name();
        Self {
            input: JunctionInput::from_mission(mission),
            name: format!("{solver}+ams (lift-off plan)"),
        }
    }
}

impl Replanner for OpenLoopFirstStage {
    fn name(&self) -> &str {
        &self.name
    }

    /// Only the first cycle on the pad.
    fn handles(&self, now: &FlightState, has_plan: bool) -> bool {
        !has_plan && now.state.segment < self.input.endo.vehicle.first_vacuum_segment()
    }

    fn replan(
        &mut self,
        now: &FlightState,
        _last: Option<&GuidancePlan>,
    ) -> Result<Replan, ReplanFailure> {
        let input = &self.input;
        let fail = ReplanFailure::unsolved;
        if now.state.t_s != 0.0 || now.state.segment_propellant_used_kg != 0.0 {
            return Err(fail(format!(
                "the open-loop first stage plans from lift-off only (t = {} s)",
                now.state.t_s
            )));
        }
        let (ap, _updates) =
            plan_with_path_constraints(input, &input.options).map_err(|e| fail(e.to_string()))?;
        let plan = guidance_plan(&ap, input, 0.0, 0).map_err(fail)?;
        let stats = SolveStats {
            iterations: ap.junction_work.iterations,
            residual: ap.junction_work.residual,
            endo_iterations: ap.endo_work.iterations,
            ams_iterations: ap.vacuum_work.iterations,
        };
        Ok(Replan { plan, stats })
    }
}

/// The guidance plan of an ascent plan from `start_t_s` on: the atmospheric steering table
/// (every [`TABLE_STEP_S`]), the burns of the atmospheric segments from `from_segment`
/// (each planned to burn out at its last profile row), then the vacuum solution.
pub fn guidance_plan(
    ap: &AscentPlan,
    input: &JunctionInput,
    start_t_s: f64,
    from_segment: usize,
) -> Result<GuidancePlan, String> {
    let (rows, points) = crate::junction::sampling::sample(ap, input, TABLE_STEP_S);
    let vehicle = &input.endo.vehicle;
    let table = SteeringTable::new(
        &points
            .iter()
            .map(|p| (p.t_s, p.body_axis, p.throttle))
            .collect::<Vec<_>>(),
    )
    .map_err(|e| format!("atmospheric steering table: {e}"))?;
    let segs = &vehicle.segments;
    let first_stage = (from_segment..vehicle.first_vacuum_segment())
        .map(|k| PlannedPhase::Burn {
            segment: k,
            end_t_s: rows
                .iter()
                .rev()
                .find(|r| r.phase == segs[k].name)
                .map_or(start_t_s, |r| r.t_s),
            free: false,
        })
        .collect();
    Ok(GuidancePlan::with_first_stage(
        start_t_s,
        first_stage,
        table,
        ap.vacuum.clone(),
        vehicle,
    ))
}
