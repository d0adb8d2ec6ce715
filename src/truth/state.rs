//! States, flight phases and the output of the truth simulator (SI units, ECI).

use crate::numerics::integrate::Stats;
use nalgebra::Vector3;
use serde::Serialize;

/// The vehicle's state at one time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TruthState {
    pub t_s: f64,
    pub position_m: Vector3<f64>,
    pub velocity_mps: Vector3<f64>,
    pub mass_kg: f64,
    /// The segment burning, or next to burn (index into `vehicle.segments`; equal to the
    /// number of segments once all are spent).
    pub segment: usize,
    /// Propellant of that segment burned so far (kg).
    pub segment_propellant_used_kg: f64,
}

impl TruthState {
    /// A mission start state as a truth state.
    pub fn from_start(s: &crate::mission::StartState) -> Self {
        Self {
            t_s: s.time_s,
            position_m: s.position_m,
            velocity_mps: s.velocity_mps,
            mass_kg: s.mass_kg,
            segment: s.segment,
            segment_propellant_used_kg: s.segment_propellant_used_kg,
        }
    }

    /// The same state as a mission start state (what a vacuum plan starts from).
    pub fn to_start(&self) -> crate::mission::StartState {
        crate::mission::StartState {
            time_s: self.t_s,
            position_m: self.position_m,
            velocity_mps: self.velocity_mps,
            mass_kg: self.mass_kg,
            segment: self.segment,
            segment_propellant_used_kg: self.segment_propellant_used_kg,
        }
    }

    /// Inertial flight-path angle asin(r . V / (|r| |V|)) in degrees (0 at V = 0).
    pub fn flight_path_angle_deg(&self) -> f64 {
        let rv = self.position_m.norm() * self.velocity_mps.norm();
        if rv > 0.0 {
            (self.position_m.dot(&self.velocity_mps) / rv)
                .clamp(-1.0, 1.0)
                .asin()
                .to_degrees()
        } else {
            0.0
        }
    }
}

/// One phase of a flight schedule.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Burn `segment` until its propellant is gone, until `cutoff_t_s` or until the
    /// steering's cut-off condition ([`super::Steering::cutoff_value`]), whichever comes
    /// first. Segments burn in order: `segment` is the current one or, after a cut-off,
    /// the next one (the cut-off segment's jettison mass then drops at the start of this
    /// phase; its unburned propellant stays on board).
    Burn {
        segment: usize,
        cutoff_t_s: Option<f64>,
    },
    /// Unpowered flight until `until_t_s` (no thrust and no aerodynamic force).
    Coast { until_t_s: f64 },
}

/// Kinds of flight events.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum EventKind {
    /// The segment's propellant is gone (located exactly on the dense output).
    Burnout { segment: usize },
    /// The segment's jettison mass dropped.
    Jettison { segment: usize, mass_kg: f64 },
    /// The burn reached its cut-off time.
    Cutoff { segment: usize },
    /// The steering's cut-off condition ([`super::Steering::cutoff_value`]) was met.
    CutoffCondition { segment: usize },
    /// A coast reached its end time.
    CoastEnd,
}

/// A flight event.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TruthEvent {
    pub t_s: f64,
    /// Index of the schedule phase it ended (or, for a jettison at a phase start, began).
    pub phase: usize,
    #[serde(flatten)]
    pub kind: EventKind,
}

/// One output sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sample {
    pub t_s: f64,
    /// Index of the schedule phase.
    pub phase: usize,
    /// Burning segment; None in a coast.
    pub segment: Option<usize>,
    pub r_m: Vector3<f64>,
    pub v_mps: Vector3<f64>,
    pub mass_kg: f64,
    /// Throttle actually flown (after the q and axial laws); 0 in a coast.
    pub throttle: f64,
    pub thrust_n: f64,
    /// Body axis 1_b in ECI; in a coast, the direction of the inertial velocity.
    pub ub: Vector3<f64>,
    pub altitude_m: f64,
    /// |V| (m/s).
    pub speed_mps: f64,
    /// |V_r| (m/s), Eq. 3.6.
    pub vrel_mps: f64,
    /// Inertial flight-path angle (deg).
    pub fpa_deg: f64,
    /// Angle of attack (deg), in the model's `aero_frame` convention (docs/model.md sign).
    pub alpha_deg: f64,
    /// Dynamic pressure 0.5 rho V_r^2 (Pa), with the truth density.
    pub q_pa: f64,
    /// Thrust acceleration T/m in units of g_std.
    pub axial_accel_g: f64,
    pub mach: f64,
}

/// The result of a flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trajectory {
    /// Samples at every multiple of the sample interval and at every phase start, phase
    /// end and event, in time order (a phase boundary gives two samples at one time).
    pub samples: Vec<Sample>,
    pub events: Vec<TruthEvent>,
    pub final_state: TruthState,
    /// Integrator work over all phases.
    #[serde(skip)]
    pub stats: Stats,
}
