//! The vehicle as the solvers and the truth simulator see it (SI units).
//! Read from a vehicle file by [`crate::mission`]; Table 6.1 and Appendix B give the
//! generic vehicle (`missions/vehicles/generic.toml`).

use crate::model::aero::AeroModel;
use serde::Serialize;

/// Two event times closer than this (s) are one event: the parts timeline's and a
/// drop's placement.
pub const SAME_TIME_S: f64 = 1e-6;

/// How long a thrust segment burns.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BurnLength {
    /// Burns until its propellant is gone (duration follows from the throttle flown).
    Depletion,
    /// Duration chosen by the optimiser; at most all of the propellant (Sec. 5, stage 3).
    Free,
}

/// Thrust change with altitude, DeltaT(h) of Eq. 3.5, as a table fitted by a natural
/// cubic spline (Sec. 3.2).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BackPressure {
    pub altitude_m: Vec<f64>,
    pub delta_thrust_n: Vec<f64>,
}

/// One thrust segment: an engine burning one propellant load.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThrustSegment {
    pub name: String,
    /// Full-throttle vacuum thrust (N).
    pub vacuum_thrust_n: f64,
    /// Full-throttle mass flow (kg/s).
    pub mass_flow_kg_s: f64,
    /// Propellant loaded (kg); for a `Free` segment, the most it may burn.
    pub propellant_kg: f64,
    /// Mass dropped at the end of the segment (kg).
    pub jettison_kg: f64,
    pub burn: BurnLength,
    /// True for the segments flown in the atmospheric portion [0, tau_1].
    pub atmospheric: bool,
    pub back_pressure: Option<BackPressure>,
    /// The same burn as the previous segment, split from it by a drop (a fairing's
    /// condition drop, [`super::vehicle_drops`]): no optimal coast goes between the two.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub continues_previous: bool,
}

impl ThrustSegment {
    /// Full-throttle burn time (s).
    pub fn full_throttle_burn_s(&self) -> f64 {
        self.propellant_kg / self.mass_flow_kg_s
    }
}

/// Throttle settings and path-constraint limits (Sec. 3.5, 4.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThrottleLimits {
    /// Prescribed throttle eta_0.
    pub nominal: f64,
    /// Minimum throttle eta_min.
    pub min: f64,
    /// Dynamic-pressure limit (Pa), enforced by Eqs. 3.39-3.42; None = off.
    pub max_dynamic_pressure_pa: Option<f64>,
    /// Axial thrust-acceleration limit (m/s^2), Eqs. 3.37, 4.36; None = off.
    pub max_axial_accel_mps2: Option<f64>,
}

/// A launch vehicle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Vehicle {
    pub name: String,
    pub liftoff_mass_kg: f64,
    pub reference_area_m2: f64,
    /// Thrust segments in flight order.
    pub segments: Vec<ThrustSegment>,
    pub aero: AeroModel,
    pub limits: ThrottleLimits,
    /// Parts dropped when a flight condition is met (a fairing at an altitude or a dynamic
    /// pressure), not yet in `segments`: the planner finds their times and places them with
    /// [`Vehicle::with_drops_at`]. Empty for most vehicles.
    pub condition_drops: Vec<ConditionDrop>,
}

impl Vehicle {
    /// Index of the first vacuum (non-atmospheric) segment.
    pub fn first_vacuum_segment(&self) -> usize {
        self.segments
            .iter()
            .position(|s| !s.atmospheric)
            .unwrap_or(self.segments.len())
    }
    /// The first segment of the last burn: the last segment, or the segment it continues
    /// when a drop split the burn (`continues_previous`). The optimal coast goes before it.
    pub fn last_burn_start(&self) -> usize {
        let mut k = self.segments.len().saturating_sub(1);
        while k > 0 && self.segments[k].continues_previous {
            k -= 1;
        }
        k
    }
    /// Mass (kg) at the start of segment `k` when every earlier segment burned all its
    /// propellant and dropped its jettison mass.
    pub fn mass_at_segment_start_kg(&self, k: usize) -> f64 {
        self.liftoff_mass_kg
            - self.segments[..k]
                .iter()
                .map(|s| s.propellant_kg + s.jettison_kg)
                .sum::<f64>()
    }
}

/// The flight condition that drops a part.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DropCondition {
    /// The first time the altitude above the planet's radius rises through `altitude_m`.
    Altitude { altitude_m: f64 },
    /// The first time the dynamic pressure falls through `dynamic_pressure_pa` after it
    /// has risen above it (after max-q).
    DynamicPressure { dynamic_pressure_pa: f64 },
}

impl std::fmt::Display for DropCondition {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Altitude { altitude_m } => write!(f, "altitude {} km", altitude_m / 1e3),
            Self::DynamicPressure {
                dynamic_pressure_pa,
            } => write!(f, "dynamic pressure falling below {dynamic_pressure_pa} Pa"),
        }
    }
}

/// A part (without propellant) dropped when `condition` is met.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConditionDrop {
    /// The part's name in the vehicle file.
    pub part: String,
    /// What it leaves behind (kg): its whole mass.
    pub mass_kg: f64,
    pub condition: DropCondition,
    /// The segment whose end drops it, once placed (`Vehicle::with_drops_at` (`super::vehicle_drops`)); None
    /// while its time is unknown (the part is then not in `segments`' jettison masses).
    pub placed_segment: Option<usize>,
}

/// Why a drop could not be placed at a time.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DropPlacementError {
    #[error(
        "the drop of \"{part}\" at {t_s:.3} s is not inside the powered flight (0, {end_s:.3}] s"
    )]
    OutsidePoweredFlight { part: String, t_s: f64, end_s: f64 },
    #[error("{given} drop times for {expected} condition drops")]
    Count { given: usize, expected: usize },
}
