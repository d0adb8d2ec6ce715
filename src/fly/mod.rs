//! Closed-loop guidance (`ascent fly`, Sec. 6.3.3-6.3.4, 7.2): the truth simulator
//! ([`crate::truth`]) flies while the planner re-solves the rest of the ascent from the
//! current simulated state every guidance cycle.
//!
//! # The cycle
//! Cycles start at t_k = t_start + k `guidance.cycle_s` (1 s by default: the
//! dissertation's 1 Hz). At each t_k before the end game, the first [`Replanner`] of the
//! driver's list that handles the state re-solves from it, warm-started from the plan
//! being flown; its solve is timed and recorded (one row of cycles.csv). Between cycles
//! the truth simulator flies the newest plan's commands (body axis and throttle,
//! [`PlanSteering`]); the truth's own dynamic-pressure and axial-acceleration laws may
//! lower the throttle further. Phase changes follow the truth and the plan: burns end at
//! depletion (located exactly by the truth), a coast begins at the burnout before it when
//! the plan has one and ends at the newest plan's ignition time (a stop time, exact).
//!
//! A re-plan that fails keeps the last good plan in force and is counted (summary.json
//! `cycles.failures`, the `converged` column of cycles.csv); the next cycle warm-starts
//! from that plan again. Without any plan (the first solve failed) the flight stops with
//! [`FlyError::NoPlan`] naming the cycle.
//!
//! Re-planners: [`VacuumReplanner`] (AMS) for states in a vacuum segment; before tau_1
//! the mission's `guidance.first_stage` mode: `open_loop` ([`OpenLoopFirstStage`]) plans
//! once on the pad and the atmospheric stage is flown on that plan. A first-stage
//! re-planner implements [`Replanner`] for atmospheric states (see its docs).
//!
//! # End game and cut-off
//! Re-planning stops at the first cycle t_k whose plan has a planned time to go
//! tau_f - t_k of at most `guidance.endgame_s` (default 2 s; with the 1-s cycle the last
//! re-plan is then made 2-3 s before tau_f and flown for the last 1-2 s). As t_go -> 0
//! the free last burn shrinks to nothing, and with it the thrust integrals through which
//! the costate unknowns reach the terminal conditions, so the Newton problem becomes
//! ill-conditioned (Mission 1 still converges at t_go = 0.05 s with a 0.1-s cycle).
//! Stopping 2 s out costs nothing measurable: Mission 1's insertion errors stay below
//! 1e-6 m with the default and grow to 4e-3 m at 20 s and 0.4 m at 60 s (the linear-
//! gravity error of the plan over the stretch flown on it). The last plan is flown to
//! cut-off.
//!
//! Cut-off of the last burn (`guidance.cutoff`):
//! - `energy` (default): when the orbital energy V^2/2 - mu/r reaches the target's
//!   -mu/(2 a*) ([`EnergyCutoff`]), an event of the truth integrator located to
//!   [`crate::truth::EVENT_TOL_S`]. This makes a exact whatever the off-nominal thrust,
//!   which a cut-off by the clock would not (Mission 1 with thrust -3 %: dV -3e-5 m/s
//!   against -0.25 m/s by the clock). Targets that do not fix a* use `time`.
//! - `time`: at the newest plan's tau_f (a stop time of the integrator, exact).
//!
//! The last segment running dry first also ends the flight (reported as `depletion`).

mod closed_loop;
mod cutoff;
mod driver;
mod error;
mod open_loop;
mod plan;
mod record;
mod replanner;
mod vacuum;

pub use closed_loop::{ClosedLoopFirstStage, HANDOVER_S};
pub use cutoff::{CycleSteering, EnergyCutoff};
pub use driver::{fly, fly_truth, Flight, MAX_CYCLES};
pub use error::FlyError;
pub use open_loop::{guidance_plan, OpenLoopFirstStage, TABLE_STEP_S};
pub use plan::{GuidancePlan, PlanSteering, PlannedPhase, StagedSteering, VacuumSteering};
pub use record::{cycles_csv, CutoffReason, CycleRecord, CycleStats, FlightEvent, FlightEventKind};
pub use replanner::{FlightState, Replan, ReplanFailure, Replanner, SolveStats};
pub use vacuum::{setup_from, warm_start, VacuumReplanner};

use crate::mission::{FirstStageGuidance, Mission};

/// The re-planners of a mission: its first-stage mode, then the vacuum re-planner.
pub fn replanners(mission: &Mission) -> Vec<Box<dyn Replanner>> {
    let first: Box<dyn Replanner> = match mission.guidance.first_stage {
        FirstStageGuidance::OpenLoop => Box::new(OpenLoopFirstStage::new(mission)),
        FirstStageGuidance::ClosedLoop => Box::new(ClosedLoopFirstStage::new(mission)),
    };
    vec![first, Box::new(VacuumReplanner::new(mission))]
}

/// Fly a mission in closed loop with its own re-planners.
pub fn fly_mission(mission: &Mission) -> Result<Flight, FlyError> {
    fly(mission, &mut replanners(mission))
}
