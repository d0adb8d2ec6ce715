//! What the junction iteration (Sec. 5.1) knows of a mission: the inputs of the two
//! solvers it joins, the atmospheric solver's settings and the throttle-law flight of
//! [`super::throttle`], built once from the mission. A plan (and a flight's re-planner)
//! holds one and hands its parts to the layers below.

use super::throttle::ThrottleLaw;
use super::{fpi_options, JunctionOptions};
use crate::endo::fpi::FpiOptions;
use crate::endo::problem::EndoInput;
use crate::mission::{EndoSolver, JunctionGuess, Mission};
use crate::vacuum::VacuumInput;

/// The junction's input: the vacuum and atmospheric inputs, the `[endo]` solver settings,
/// the mission's junction settings and `[guess]`.
#[derive(Debug, Clone)]
pub struct JunctionInput {
    pub vacuum: VacuumInput,
    pub endo: EndoInput,
    /// The atmospheric solver (`endo.solver`).
    pub solver: EndoSolver,
    /// The FPI settings of the mission ([`fpi_options`]).
    pub fpi: FpiOptions,
    /// `endo.fpi_acceleration`: inexact FPI solves inside the junction.
    pub fpi_acceleration: bool,
    /// `endo.aero_continuation`: retry a failed atmospheric solve by continuation.
    pub aero_continuation: bool,
    /// `endo.q_limit`: the path constraints inside the plan ([`super::throttle`]).
    pub q_limit: bool,
    /// The lift-off guess (Sec. 7.3) of `[guess]`; None: the default guess.
    pub guess: Option<JunctionGuess>,
    /// The mission's junction settings ([`JunctionOptions::from_mission`]).
    pub options: JunctionOptions,
    /// The nominal truth flight that evaluates the throttle laws.
    pub law: ThrottleLaw,
}

impl JunctionInput {
    /// The junction's view of `mission`.
    pub fn from_mission(mission: &Mission) -> Self {
        Self {
            vacuum: VacuumInput::from_mission(mission),
            endo: EndoInput::from_mission(mission),
            solver: mission.endo.solver,
            fpi: fpi_options(&mission.endo),
            fpi_acceleration: mission.endo.fpi_acceleration,
            aero_continuation: mission.endo.aero_continuation,
            q_limit: mission.endo.q_limit,
            guess: mission.guess.clone(),
            options: JunctionOptions::from_mission(mission),
            law: ThrottleLaw::from_mission(mission),
        }
    }
}
