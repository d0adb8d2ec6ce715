//! A plan's steering flown open loop by the truth simulator: the body-axis history as
//! tables linear between their knots (one for the atmospheric segments, one for the vacuum
//! arcs, so each part flies its own steering up to tau_1, where the costate of the two
//! parts may differ), the nominal throttle commanded (the truth applies the
//! q law of Eqs. 3.39-3.42 in the atmospheric segments when the plan has it inside, and
//! the axial-acceleration law of Eq. 3.37 itself). The truth check flies the whole plan
//! this way; the flown junction state ([`super::anchor`]) flies its atmospheric part.

use crate::error::Error;
use crate::mission::{Mission, Start};
use crate::truth::{
    Command, Phase, SteeringTable, Trajectory, TruthModel, TruthSettings, TruthState,
};
use crate::vacuum::profile::SteeringPoint;

/// The truth model and steering tables of one open-loop flight.
pub struct SteeringFlight {
    model: TruthModel,
    /// Flown in the atmospheric segments.
    atmospheric: SteeringTable,
    /// Flown in the vacuum segments and coasts.
    vacuum: SteeringTable,
    first_vacuum_segment: usize,
    nominal_throttle: f64,
}

impl SteeringFlight {
    /// The flight of the `atmospheric` and `vacuum` steering (each time-ordered; either
    /// may be empty, not both: the other then steers throughout) under the mission's truth.
    pub fn new(
        mission: &Mission,
        atmospheric: &[SteeringPoint],
        vacuum: &[SteeringPoint],
    ) -> Result<Self, Error> {
        let settings = TruthSettings {
            q_limit: mission.endo.q_limit,
            ..TruthSettings::default()
        };
        // The tables' knots are the breakpoints of their linear interpolation.
        let mut knots: Vec<f64> = atmospheric.iter().chain(vacuum).map(|p| p.t_s).collect();
        knots.sort_by(f64::total_cmp);
        knots.dedup();
        let model = TruthModel::from_mission(mission, settings)
            .map_err(Error::Truth)?
            .with_breakpoints(knots);
        let table = |points: &[SteeringPoint]| {
            let rows: Vec<_> = points.iter().map(|p| (p.t_s, p.body_axis, 1.0)).collect();
            SteeringTable::new(&rows).map_err(Error::Truth)
        };
        let (atmospheric, vacuum) = match (atmospheric.is_empty(), vacuum.is_empty()) {
            (false, false) => (table(atmospheric)?, table(vacuum)?),
            (false, true) => {
                let t = table(atmospheric)?;
                (t.clone(), t)
            }
            // Both empty: SteeringTable::new says so.
            (true, _) => {
                let t = table(vacuum)?;
                (t.clone(), t)
            }
        };
        Ok(Self {
            model,
            atmospheric,
            vacuum,
            first_vacuum_segment: mission.vehicle.first_vacuum_segment(),
            nominal_throttle: mission.vehicle.limits.nominal,
        })
    }

    /// Fly `schedule` from `start`.
    pub fn fly(&self, start: &TruthState, schedule: &[Phase]) -> Result<Trajectory, Error> {
        let nominal = self.nominal_throttle;
        let mut law = |t: f64, s: &TruthState| {
            let table = if s.segment < self.first_vacuum_segment {
                &self.atmospheric
            } else {
                &self.vacuum
            };
            Command {
                throttle: nominal,
                ..table.at(t)
            }
        };
        self.model
            .fly(start, schedule, &mut law)
            .map_err(Error::Truth)
    }

    /// The truth model flown (its vehicle names the segments of the samples).
    pub fn model(&self) -> &TruthModel {
        &self.model
    }
}

/// The atmospheric part of a mission's schedule: from lift-off every atmospheric segment
/// burns to depletion; from a given state there is none.
pub fn atmospheric_schedule(mission: &Mission) -> Vec<Phase> {
    match mission.start {
        Start::Liftoff => (0..mission.vehicle.first_vacuum_segment())
            .map(|segment| Phase::Burn {
                segment,
                cutoff_t_s: None,
            })
            .collect(),
        Start::State(_) => Vec::new(),
    }
}
