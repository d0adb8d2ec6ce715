//! The re-planner interface of the closed loop: one implementation per portion of the
//! ascent (the vacuum solver after tau_1, a first-stage planner before it).

use super::plan::GuidancePlan;
use crate::truth::TruthState;

/// What the vehicle is doing at a guidance cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightState {
    /// The simulated state; `state.segment` is the segment burning or next to burn.
    pub state: TruthState,
    /// True in the coast before `state.segment` ignites.
    pub coasting: bool,
}

/// Solver statistics of one re-plan (wall time is measured by the driver).
#[derive(Debug, Clone, PartialEq)]
pub struct SolveStats {
    /// The re-planner's own iterations: Eq. 5.1 junction iterations of a first-stage
    /// re-plan, AMS Newton iterations of a vacuum one.
    pub iterations: usize,
    /// Final residual norm of the solver (its own units).
    pub residual: f64,
    /// Atmospheric solver iterations (FD Newton, FPI outer), summed over the junction
    /// iterations; 0 for a vacuum re-plan.
    pub endo_iterations: usize,
    /// AMS Newton iterations (summed over the junction iterations and the gravity-model
    /// re-solves).
    pub ams_iterations: usize,
}

impl SolveStats {
    /// Statistics of a vacuum (AMS only) solve.
    pub fn vacuum(iterations: usize, residual: f64) -> Self {
        Self {
            iterations,
            residual,
            endo_iterations: 0,
            ams_iterations: iterations,
        }
    }
}

/// A successful re-plan.
#[derive(Debug, Clone)]
pub struct Replan {
    pub plan: GuidancePlan,
    pub stats: SolveStats,
}

/// A failed re-plan: the driver keeps flying the last good plan.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplanFailure {
    pub stats: SolveStats,
    pub message: String,
}

impl ReplanFailure {
    /// A failure before or outside any solver iteration (no iterations, no residual).
    pub fn unsolved(message: String) -> Self {
        Self {
            stats: SolveStats::vacuum(0, f64::NAN),
            message,
        }
    }
}

/// Re-plans the rest of the ascent from the current state. The driver asks, at every
/// guidance cycle before the end game, the first re-planner of its list that
/// [`Replanner::handles`] the state; none handling it means no re-plan that cycle (the
/// current plan is flown on, as the open-loop first stage is).
///
/// A first-stage re-planner handles states with `state.segment` below
/// `vehicle.first_vacuum_segment()`; its [`GuidancePlan`] covers the rest of the
/// atmospheric burn and the vacuum portion (see [`GuidancePlan::with_first_stage`]) and
/// carries the vacuum solution, which then warm-starts the vacuum re-planner at tau_1.
pub trait Replanner {
    /// Solver name for cycles.csv (e.g. "ams", "fd+ams").
    fn name(&self) -> &str;
    /// Whether this re-planner plans from `now`; `has_plan` tells whether a plan is
    /// being flown.
    fn handles(&self, now: &FlightState, has_plan: bool) -> bool;
    /// Solve the rest of the ascent from `now`, warm-started from `last` (the plan being
    /// flown: the newest that converged), if any.
    fn replan(
        &mut self,
        now: &FlightState,
        last: Option<&GuidancePlan>,
    ) -> Result<Replan, ReplanFailure>;
}
