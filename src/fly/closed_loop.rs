//! The closed-loop first stage (mission `guidance.first_stage = "closed_loop"`, the
//! default): the dissertation's closed-loop guidance (Sec. 6.3). On the pad the whole
//! ascent is planned from lift-off as the open-loop mode does; at every later cycle of
//! the atmospheric stage the rest of the ascent is re-planned from the simulated state
//! (atmospheric solver on [t, tau_1] + AMS joined by Sec. 5.1, the throttle history
//! re-based on the flight and, with the q-limit, the laws' throttle from the current
//! state: [`crate::junction::throttle::replan_in_flight`]), warm-started from the newest
//! plan. Re-planning in the first stage stops at the last cycle at least [`HANDOVER_S`]
//! before the planned tau_1 (the grid there would be a few seconds long); the vacuum
//! re-planner takes over at the first cycle after tau_1.

use super::open_loop::guidance_plan;
use super::plan::GuidancePlan;
use super::replanner::{FlightState, Replan, ReplanFailure, Replanner, SolveStats};
use crate::junction::throttle::{plan_with_path_constraints, replan_in_flight};
use crate::junction::{AscentPlan, JunctionInput, JunctionOptions};
use crate::mission::Mission;

/// No first-stage re-plan within this time (s) of the planned tau_1.
pub const HANDOVER_S: f64 = 3.0;

/// Re-plans the first stage every cycle; keeps the newest converged ascent plan.
#[derive(Debug, Clone)]
pub struct ClosedLoopFirstStage {
    /// The junction's input, built once for the flight.
    input: JunctionInput,
    /// Junction tolerance of the in-flight re-plans (`guidance.junction_tolerance`).
    in_flight_tolerance: f64,
    name: String,
    current: Option<AscentPlan>,
}

impl ClosedLoopFirstStage {
    pub fn new(mission: &Mission) -> Self {
        let solver = mission.endo.solver.name();
        Self {
            input: JunctionInput::from_mission(mission),
            in_flight_tolerance: mission.guidance.junction_tolerance,
            name: format!("{solver}+ams"),
            current: None,
        }
    }

    /// The planned tau_1 (s) of the newest plan.
    fn planned_tau1_s(&self) -> Option<f64> {
        self.current
            .as_ref()
            .map(|p| p.model.scales().time_s(p.boundary.tau1))
    }
}

impl Replanner for ClosedLoopFirstStage {
    fn name(&self) -> &str {
        &self.name
    }

    /// In the atmospheric stage: the pad's first cycle, then every cycle until
    /// [`HANDOVER_S`] before the planned tau_1.
    fn handles(&self, now: &FlightState, has_plan: bool) -> bool {
        if now.state.segment >= self.input.endo.vehicle.first_vacuum_segment() {
            return false;
        }
        match self.planned_tau1_s() {
            None => !has_plan,
            Some(t1) => now.state.t_s < t1 - HANDOVER_S,
        }
    }

    fn replan(
        &mut self,
        now: &FlightState,
        _last: Option<&GuidancePlan>,
    ) -> Result<Replan, ReplanFailure> {
        let input = &self.input;
        let fail = ReplanFailure::unsolved;
        let opts = input.options;
        let (ap, _updates) = match &self.current {
            None if now.state.t_s == 0.0 => plan_with_path_constraints(input, &opts),
            None => {
                return Err(fail(format!(
                    "no plan to re-plan from at t = {} s (the first plan is made on the pad)",
                    now.state.t_s
                )))
            }
            Some(flown) => {
                let in_flight = JunctionOptions {
                    tolerance: self.in_flight_tolerance,
                    ..opts
                };
                replan_in_flight(input, &in_flight, flown, &now.state)
            }
        }
        .map_err(|e| fail(e.to_string()))?;
        let plan = guidance_plan(&ap, input, now.state.t_s, now.state.segment).map_err(fail)?;
        let stats = SolveStats {
            iterations: ap.junction_work.iterations,
            residual: ap.junction_work.residual,
            endo_iterations: ap.endo_work.iterations,
            ams_iterations: ap.vacuum_work.iterations,
        };
        self.current = Some(ap);
        Ok(Replan { plan, stats })
    }
}
