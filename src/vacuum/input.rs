//! What the vacuum solver (AMS) knows of a mission: its own copy of the mission's data
//! that the vacuum problems of [`super::plan`] and [`super::liftoff`], the default guess of
//! [`super::pitch_program`] and the sampling of [`super::profile`] read, built once from
//! the mission (SI units; the solver units of Sec. 3.2 come in when a problem is set up).

use crate::mission::{Mission, Target, VacuumOptions};
use crate::model::atmosphere::Atmosphere;
use crate::model::planet::{LaunchSite, Planet};
use crate::model::vehicle::Vehicle;
use crate::truth::observables::RowContext;

/// The vacuum solver's input: planet, launch site, vehicle, target and `[vacuum]` options.
#[derive(Debug, Clone)]
pub struct VacuumInput {
    pub planet: Planet,
    pub site: LaunchSite,
    pub vehicle: Vehicle,
    pub target: Target,
    pub options: VacuumOptions,
    /// The atmosphere of the pitch-program flight behind the default guess: the
    /// mission's, smoothed ([`Atmosphere::smoothed`]).
    pub guess_atmosphere: Atmosphere,
    /// Turns a sampled state into a profile row.
    pub rows: RowContext,
}

impl VacuumInput {
    /// The vacuum solver's view of `mission`.
    pub fn from_mission(mission: &Mission) -> Self {
        Self {
            planet: mission.planet,
            site: mission.site,
            vehicle: mission.vehicle.clone(),
            target: mission.target.clone(),
            options: mission.vacuum.clone(),
            guess_atmosphere: mission.atmosphere.smoothed(),
            rows: RowContext::new(mission),
        }
    }
}
