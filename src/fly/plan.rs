//! What a re-planner hands the closed loop: the planned phases from the plan's start and
//! the steering (body axis, throttle) the truth simulator flies until the next plan.

use crate::model::units::Scales;
use crate::model::vehicle::Vehicle;
use crate::truth::{Command, SteeringTable, TruthState};
use crate::vacuum::costate::{self, Costate};
use crate::vacuum::gravity::ArcGravity;
use crate::vacuum::plan::VacuumPlan;
use crate::vacuum::shooting::{Arc, Duration};
use crate::vacuum::thrust::BurnThrust;
use std::fmt::Debug;
use std::sync::Arc as Shared;

/// One planned phase, with its planned end (s from lift-off).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlannedPhase {
    /// A burn of vehicle segment `segment`. `free` marks the last burn, which ends by a
    /// commanded cut-off (at `end_t_s` or by the target condition, see [`super`]); the
    /// other burns end at depletion, which `end_t_s` predicts.
    Burn {
        segment: usize,
        end_t_s: f64,
        free: bool,
    },
    /// An unpowered coast ending at `end_t_s` with the ignition of the next burn.
    Coast { end_t_s: f64 },
}

impl PlannedPhase {
    pub fn end_t_s(&self) -> f64 {
        match *self {
            PlannedPhase::Burn { end_t_s, .. } | PlannedPhase::Coast { end_t_s } => end_t_s,
        }
    }
}

/// Steering of a plan: the command at a time and state (a pure function, evaluated at
/// every integrator stage; see [`crate::truth::Steering`]).
pub trait PlanSteering: Debug + Send + Sync {
    fn command(&self, t_s: f64, state: &TruthState) -> Command;
}

/// A plan of the rest of the ascent from `start_t_s`.
#[derive(Debug, Clone)]
pub struct GuidancePlan {
    /// Time the plan starts from (s).
    pub start_t_s: f64,
    /// The planned phases in flight order; the last is the free burn.
    pub phases: Vec<PlannedPhase>,
    pub steering: Shared<dyn PlanSteering>,
    /// The plan's vacuum solution (from tau_1 or from its start), which warm-starts the
    /// next vacuum re-plan.
    pub vacuum: Option<VacuumPlan>,
}

impl GuidancePlan {
    /// Planned final time tau_f (s): the end of the last phase.
    pub fn final_t_s(&self) -> f64 {
        self.phases.last().map_or(self.start_t_s, |p| p.end_t_s())
    }

    /// Planned end of the coast that precedes the burn of `segment`, if the plan has one.
    pub fn coast_before(&self, segment: usize) -> Option<f64> {
        self.phases.windows(2).find_map(|w| match (w[0], w[1]) {
            (PlannedPhase::Coast { end_t_s }, PlannedPhase::Burn { segment: s, .. })
                if s == segment =>
            {
                Some(end_t_s)
            }
            _ => None,
        })
    }

    /// A plan made of a vacuum solution alone (the vacuum re-planner's plans).
    pub fn from_vacuum(vacuum: VacuumPlan, vehicle: &Vehicle) -> Self {
        let steering = VacuumSteering::new(&vacuum, vehicle);
        Self {
            start_t_s: vacuum.setup.start.time_s,
            phases: vacuum_phases(&vacuum),
            steering: Shared::new(steering),
            vacuum: Some(vacuum),
        }
    }

    /// A plan from the atmospheric stage on: `first_stage` (the atmospheric segments'
    /// burns, planned to depletion at tau_1 for the last of them) flown on `table`, then
    /// the vacuum solution from tau_1 on its primer vector.
    pub fn with_first_stage(
        start_t_s: f64,
        first_stage: Vec<PlannedPhase>,
        table: SteeringTable,
        vacuum: VacuumPlan,
        vehicle: &Vehicle,
    ) -> Self {
        let steering = StagedSteering {
            atmospheric: table,
            first_vacuum_segment: vehicle.first_vacuum_segment(),
            vacuum: VacuumSteering::new(&vacuum, vehicle),
        };
        let mut phases = first_stage;
        phases.extend(vacuum_phases(&vacuum));
        Self {
            start_t_s,
            phases,
            steering: Shared::new(steering),
            vacuum: Some(vacuum),
        }
    }
}

/// The phases of a vacuum solution, timed from its start.
fn vacuum_phases(v: &VacuumPlan) -> Vec<PlannedPhase> {
    let mut t = v.setup.start.time_s;
    let arcs = &v.setup.problem.arcs;
    v.durations_s()
        .iter()
        .zip(arcs.iter().zip(&v.setup.arc_segments))
        .map(|(d, (arc, seg))| {
            t += d;
            match (arc, seg) {
                (Arc::Burn { duration, .. }, Some(segment)) => PlannedPhase::Burn {
                    segment: *segment,
                    end_t_s: t,
                    free: matches!(duration, Duration::Free { .. }),
                },
                _ => PlannedPhase::Coast { end_t_s: t },
            }
        })
        .collect()
}

/// One burn arc of a vacuum solution, as steering.
#[derive(Debug, Clone, PartialEq)]
struct BurnArc {
    segment: usize,
    start_t_s: f64,
    gravity: ArcGravity,
    /// Costate at the arc's start.
    p0: Costate,
    thrust: BurnThrust,
}

/// The steering of a vacuum solution: on the burn arc of the segment burning, the body
/// axis along the primer vector p_V(t) of Eq. 5.66 (the optimal thrust direction of
/// vacuum flight) and the throttle of the planned thrust law (full throttle, then the
/// constant-acceleration arc of Sec. 4.3.2), both in the arc's local time, extrapolated
/// analytically when the flight runs earlier or later than the plan.
#[derive(Debug, Clone, PartialEq)]
pub struct VacuumSteering {
    scales: Scales,
    arcs: Vec<BurnArc>,
    min_throttle: f64,
}

impl VacuumSteering {
    pub fn new(plan: &VacuumPlan, vehicle: &Vehicle) -> Self {
        let setup = &plan.setup;
        let pb = &setup.problem;
        let durs = pb.durations(&plan.z);
        let mut t_s = setup.start.time_s;
        let mut arcs = Vec::new();
        for (k, (arc, seg)) in pb.arcs.iter().zip(&setup.arc_segments).enumerate() {
            if let (
                Arc::Burn {
                    thrust, gravity, ..
                },
                Some(segment),
            ) = (arc, seg)
            {
                arcs.push(BurnArc {
                    segment: *segment,
                    start_t_s: t_s,
                    gravity: gravity.clone(),
                    p0: pb.arc_start(&plan.z, k).1,
                    thrust: *thrust,
                });
            }
            t_s += setup.scales.time_s(durs[k]);
        }
        Self {
            scales: setup.scales,
            arcs,
            min_throttle: vehicle.limits.min,
        }
    }

    /// Planned start of the burn of `segment` (s).
    pub fn burn_start_t_s(&self, segment: usize) -> Option<f64> {
        self.arcs
            .iter()
            .find(|a| a.segment == segment)
            .map(|a| a.start_t_s)
    }
}

impl PlanSteering for VacuumSteering {
    fn command(&self, t_s: f64, state: &TruthState) -> Command {
        let arc = self
            .arcs
            .iter()
            .find(|a| a.segment == state.segment)
            .or(self.arcs.last());
        let Some(a) = arc else {
            // A plan without burns: hold the velocity direction at full throttle.
            return Command {
                body_axis_eci: state.velocity_mps,
                throttle: 1.0,
            };
        };
        let tl = self.scales.time_nd(t_s - a.start_t_s);
        let pv = costate::p_v(&a.gravity.costate(&a.p0, tl));
        Command {
            body_axis_eci: pv,
            throttle: a.thrust.throttle(tl).clamp(self.min_throttle, 1.0),
        }
    }
}

/// Steering of a plan from the atmospheric stage on: the tabulated atmospheric steering
/// while an atmospheric segment burns, the vacuum steering after.
#[derive(Debug, Clone, PartialEq)]
pub struct StagedSteering {
    pub atmospheric: SteeringTable,
    pub first_vacuum_segment: usize,
    pub vacuum: VacuumSteering,
}

impl PlanSteering for StagedSteering {
    fn command(&self, t_s: f64, state: &TruthState) -> Command {
        if state.segment < self.first_vacuum_segment {
            self.atmospheric.at(t_s)
        } else {
            self.vacuum.command(t_s, state)
        }
    }
}
