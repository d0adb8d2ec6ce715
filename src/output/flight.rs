//! summary.json of a closed-loop flight (`ascent fly`; contract: docs/output-format.md).

use super::outcome::{insertion_checks, largest, FlightOutcome};
use super::summary::{Events, FrameInfo, Insertion, InsertionErrors, Peaks};
use crate::fly::{CutoffReason, CycleStats, Flight, FlightEvent, FlightEventKind};
use crate::mission::{CutoffRule, GuidanceOptions, Mission, Start};
use crate::model::vehicle::Vehicle;
use crate::truth::TruthState;
use serde::Serialize;

/// Insertion minus target as Table 6.12 lists them.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct InsertionPrecision {
    /// |r| - r* (m).
    pub delta_r_m: f64,
    /// |V| - V* (m/s), V* from Eq. 4.15.
    pub delta_v_mps: f64,
    /// Flight-path angle minus 0 (deg).
    pub delta_gamma_deg: f64,
    pub delta_i_deg: f64,
    pub delta_e: f64,
    /// Only where the target fixes the node.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delta_omega_deg: Option<f64>,
}

impl From<&InsertionErrors> for InsertionPrecision {
    fn from(e: &InsertionErrors) -> Self {
        Self {
            // NaN (null in JSON) where the target leaves the insertion point free.
            delta_r_m: e.dr_m.unwrap_or(f64::NAN),
            delta_v_mps: e.dv_mps.unwrap_or(f64::NAN),
            delta_gamma_deg: e.dgamma_deg.unwrap_or(f64::NAN),
            delta_i_deg: e.di_deg,
            delta_e: e.de,
            delta_omega_deg: e.draan_deg,
        }
    }
}

/// How the last burn ended.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct CutoffSummary {
    pub t_s: f64,
    pub reason: CutoffReason,
    /// The rule in force (`time` when the target does not fix a*).
    pub rule: CutoffRule,
}

/// Contents of summary.json for `ascent fly`.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct FlightSummary {
    pub mission: String,
    pub guidance: GuidanceOptions,
    pub cutoff: CutoffSummary,
    /// Table 6.13 columns: tau_1, MECO, ignition after the coast, tau_f (s).
    pub events: Events,
    pub coast_s: f64,
    /// Burn of the last segment (s).
    pub stage3_burn_s: f64,
    pub final_mass_kg: f64,
    pub insertion: Insertion,
    pub errors: InsertionPrecision,
    pub cycles: CycleStats,
    pub peaks: Peaks,
    pub flight_events: Vec<FlightEvent>,
    /// The frame and epoch of the profile's states.
    pub frame: FrameInfo,
    /// Whether the orbit was reached, and why not.
    pub outcome: FlightOutcome,
}

/// Propellant left in the last segment of `vehicle` at `state` (kg): all of it when the
/// flight ended before that segment, none once every segment is spent.
pub fn reserve_kg(vehicle: &Vehicle, state: &TruthState) -> f64 {
    let Some(last) = vehicle.segments.len().checked_sub(1) else {
        return 0.0;
    };
    let load = vehicle.segments[last].propellant_kg;
    match state.segment.cmp(&last) {
        std::cmp::Ordering::Less => load,
        std::cmp::Ordering::Equal => (load - state.segment_propellant_used_kg).max(0.0),
        std::cmp::Ordering::Greater => 0.0,
    }
}

impl FlightSummary {
    pub fn new(mission: &Mission, flight: &Flight) -> Self {
        Self::flown(mission, &mission.vehicle, flight)
    }

    /// The summary of a flight whose truth vehicle (propellant loads) is `truth_vehicle`
    /// (the mission's own, or a dispersed one of `ascent montecarlo`).
    pub fn flown(mission: &Mission, truth_vehicle: &Vehicle, flight: &Flight) -> Self {
        let f = &flight.final_state;
        let insertion = Insertion::from_rv(&f.position_m, &f.velocity_mps, &mission.planet);
        let raw_errors = insertion.errors(&mission.target, &mission.planet);
        let tolerance = mission.guidance.insertion_tolerance;
        let checks = insertion_checks(
            &insertion,
            &raw_errors,
            &mission.target,
            &mission.planet,
            &tolerance,
        );
        let cycle_stats = CycleStats::from_records(&flight.cycles, flight.endgame_t_s);
        let outcome = FlightOutcome {
            orbit_reached: checks.iter().all(|c| c.within),
            tolerance,
            largest_error: largest(&checks).cloned(),
            checks,
            cutoff_reason: flight.cutoff,
            failed_cycles: cycle_stats.failures,
            reserve_kg: reserve_kg(truth_vehicle, f),
        };
        let errors = InsertionPrecision::from(&raw_errors);
        let veh = &mission.vehicle;
        let last = veh.last_burn_start();
        let first_vac = veh.first_vacuum_segment();
        let find = |want: &dyn Fn(&FlightEventKind) -> bool| {
            flight.events.iter().find(|e| want(&e.kind)).map(|e| e.t_s)
        };
        // A flight that starts in a vacuum segment starts at tau_1 (as `ascent plan`).
        let starts_in_vacuum = match &mission.start {
            Start::State(s) => s.segment >= first_vac,
            Start::Liftoff => first_vac == 0,
        };
        let tau1_s = if starts_in_vacuum {
            flight.samples.first().map(|s| s.t_s)
        } else {
            find(
                &|k| matches!(k, FlightEventKind::Burnout { segment } if *segment + 1 == first_vac),
            )
        };
        let meco_s = (last > first_vac)
            .then(|| {
                find(&|k| matches!(k, FlightEventKind::Burnout { segment } if *segment + 1 == last))
            })
            .flatten();
        let coast_start =
            find(&|k| matches!(k, FlightEventKind::CoastStart { segment } if *segment == last));
        let oms_s = coast_start.and(find(
            &|k| matches!(k, FlightEventKind::Ignition { segment } if *segment == last),
        ));
        let final_s = f.t_s;
        let burn_start = oms_s.or(meco_s).or(tau1_s).unwrap_or(final_s);
        Self {
            mission: mission.name.clone(),
            guidance: mission.guidance.clone(),
            cutoff: CutoffSummary {
                t_s: final_s,
                reason: flight.cutoff,
                rule: flight.cutoff_rule,
            },
            events: Events {
                tau1_s,
                meco_s,
                oms_s,
                final_s,
                staging_s: Vec::new(),
                condition_drops: Vec::new(),
            },
            coast_s: match (coast_start, oms_s) {
                (Some(a), Some(b)) => b - a,
                _ => 0.0,
            },
            stage3_burn_s: final_s - burn_start,
            final_mass_kg: f.mass_kg,
            insertion,
            errors,
            cycles: cycle_stats,
            peaks: Peaks {
                q_pa: flight.samples.iter().map(|s| s.q_pa).fold(0.0, f64::max),
                axial_accel_g: flight
                    .samples
                    .iter()
                    .map(|s| s.axial_accel_g)
                    .fold(0.0, f64::max),
            },
            flight_events: flight.events.clone(),
            frame: FrameInfo::new(&mission.planet, mission.epoch.as_ref()),
            outcome,
        }
    }
}
