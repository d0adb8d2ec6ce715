//! `summary.json`: the plan (or flight) in numbers (SI units; angles in degrees).

use crate::mission::{OrbitElement, Target, TargetKind};
use crate::model::elements;
use crate::model::planet::Planet;
use crate::solver::SolveReport;
use nalgebra::Vector3;
use serde::Serialize;

/// One solver's statistics.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct SolverStats {
    pub name: String,
    pub converged: bool,
    pub iterations: usize,
    pub residual_norm: f64,
    pub wall_ms: f64,
}

impl From<&SolveReport> for SolverStats {
    fn from(r: &SolveReport) -> Self {
        Self {
            name: r.solver.to_string(),
            converged: r.converged(),
            iterations: r.iterations,
            residual_norm: r.residual,
            wall_ms: r.wall_ms,
        }
    }
}

/// Event times (s from lift-off); None where the flight has no such event.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Events {
    pub tau1_s: Option<f64>,
    pub meco_s: Option<f64>,
    pub oms_s: Option<f64>,
    pub final_s: f64,
    /// Stagings inside the atmospheric portion (boosters, a first stage burning out before
    /// tau_1), s from lift-off; empty when there are none.
    pub staging_s: Vec<f64>,
    /// Parts dropped at a flight condition (a fairing at an altitude or dynamic pressure),
    /// where the flight drops them; empty when the vehicle has none.
    pub condition_drops: Vec<DropEvent>,
}

/// A part dropped at a flight condition, where the flight dropped it.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct DropEvent {
    pub part: String,
    /// The condition, in words ("altitude 110 km").
    pub condition: String,
    pub mass_kg: f64,
    /// When it is dropped (s from lift-off).
    pub t_s: f64,
    /// Altitude at the drop (m).
    pub altitude_m: f64,
    /// Dynamic pressure at the drop (Pa).
    pub q_pa: f64,
}

/// An insertion state as orbital elements.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Insertion {
    pub radius_m: f64,
    pub altitude_km: f64,
    pub speed_mps: f64,
    pub fpa_deg: f64,
    pub semi_major_axis_km: f64,
    pub eccentricity: f64,
    pub inclination_deg: f64,
    pub raan_deg: f64,
    pub arg_perigee_deg: f64,
    pub perigee_altitude_km: f64,
    pub apogee_altitude_km: f64,
}

/// Insertion minus target, as Table 6.12 gives them, for the conditions the target
/// constrains.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct InsertionErrors {
    /// |r| - r*, |V| - V* and the flight-path angle against the perigee insertion
    /// (Eqs. 4.15-4.16); None for a kind `elements` target without `"fpa"`, which leaves
    /// the insertion point free along the orbit.
    pub dr_m: Option<f64>,
    pub dv_mps: Option<f64>,
    pub dgamma_deg: Option<f64>,
    pub di_deg: f64,
    pub de: f64,
    /// Only for targets that fix the node.
    pub draan_deg: Option<f64>,
    /// a - a* (m): kind `elements` targets listing `"a"`.
    pub da_m: Option<f64>,
    /// omega - omega* (deg): kind `elements` targets listing `"argp"`.
    pub dargp_deg: Option<f64>,
}

impl Insertion {
    pub fn from_rv(r_m: &Vector3<f64>, v_mps: &Vector3<f64>, planet: &Planet) -> Self {
        let el = elements::from_rv(r_m, v_mps, planet.mu_m3_s2);
        let a = el.semi_major_axis_m;
        Self {
            radius_m: r_m.norm(),
            altitude_km: (r_m.norm() - planet.radius_m) / 1e3,
            speed_mps: v_mps.norm(),
            fpa_deg: elements::flight_path_angle_rad(r_m, v_mps).to_degrees(),
            semi_major_axis_km: a / 1e3,
            eccentricity: el.eccentricity,
            inclination_deg: el.inclination_rad.to_degrees(),
            raan_deg: el.raan_rad.to_degrees(),
            arg_perigee_deg: el.arg_perigee_rad.to_degrees(),
            perigee_altitude_km: (a * (1.0 - el.eccentricity) - planet.radius_m) / 1e3,
            apogee_altitude_km: (a * (1.0 + el.eccentricity) - planet.radius_m) / 1e3,
        }
    }

    /// Errors against the target (Eqs. 4.15-4.16: insertion at perigee).
    pub fn errors(&self, target: &Target, planet: &Planet) -> InsertionErrors {
        let r_star = target.insertion_radius_m(planet);
        let e = target.eccentricity;
        let v_star = (planet.mu_m3_s2 * (1.0 + e) / r_star).sqrt();
        let wrap = |d: f64| (d + 180.0).rem_euclid(360.0) - 180.0;
        let elements = target.kind == TargetKind::Elements;
        let has = |el: OrbitElement| elements && target.elements.contains(&el);
        let at_perigee = !elements || has(OrbitElement::FlightPath);
        InsertionErrors {
            dr_m: at_perigee.then_some(self.radius_m - r_star),
            dv_mps: at_perigee.then_some(self.speed_mps - v_star),
            dgamma_deg: at_perigee.then_some(self.fpa_deg),
            da_m: has(OrbitElement::SemiMajorAxis)
                .then(|| 1e3 * self.semi_major_axis_km - r_star / (1.0 - e)),
            dargp_deg: has(OrbitElement::ArgPerigee)
                .then(|| wrap(self.arg_perigee_deg - target.arg_perigee_deg.unwrap_or(0.0))),
            di_deg: self.inclination_deg - target.inclination_deg,
            de: self.eccentricity - e,
            draan_deg: match target.kind {
                TargetKind::Five | TargetKind::Elements => {
                    target.raan_deg.map(|o| wrap(self.raan_deg - o))
                }
                TargetKind::Four => None,
            },
        }
    }
}

/// The truth simulator flying the planned steering open loop (true inverse-square gravity).
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct TruthCheck {
    pub final_mass_kg: f64,
    pub final_s: f64,
    pub insertion: Insertion,
    pub errors: InsertionErrors,
    /// From lift-off: the truth at tau_1 minus the planned x(tau_1) (the atmospheric
    /// part's share of the errors).
    pub at_tau1: Option<JunctionDifference>,
    /// From lift-off: the insertion errors of the vacuum part flown alone from the planned
    /// x(tau_1) (the vacuum part's share).
    pub vacuum_only: Option<InsertionErrors>,
    /// Every error the target constrains within `[truth.check_tolerance]`.
    pub within_tolerance: bool,
    pub tolerance: crate::mission::InsertionTolerance,
    /// The error with the largest |error| / tolerance.
    pub largest_error: Option<super::tolerance::ToleranceCheck>,
}

/// Truth minus plan at tau_1.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct JunctionDifference {
    /// |r_truth - r_plan| (m).
    pub dposition_m: f64,
    /// |V_truth - V_plan| (m/s).
    pub dvelocity_mps: f64,
    /// |r_truth| - |r_plan| (m).
    pub dradius_m: f64,
    /// |V_truth| - |V_plan| (m/s).
    pub dspeed_mps: f64,
    pub dmass_kg: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Peaks {
    pub q_pa: f64,
    pub axial_accel_g: f64,
}

/// How the states of profile.csv relate to frames and clocks other tools know
/// (`ascent export` reads it).
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct FrameInfo {
    /// The frame of the states: always `ECI: X through Greenwich at lift-off, Z to the north pole`.
    pub eci: String,
    /// The model Earth's rotation rate omega_E (rad/s): ECEF = R3(omega_E t) ECI.
    pub earth_rotation_rad_s: f64,
    /// The UTC instant of t = 0 (mission key `epoch_utc`), ISO 8601; null when the mission
    /// gives none.
    pub epoch_utc: Option<String>,
    /// UT1 - UTC (s) with the epoch; null without one.
    pub ut1_minus_utc_s: Option<f64>,
}

/// The fixed description of the crate's ECI frame in [`FrameInfo::eci`].
pub const ECI_DESCRIPTION: &str = "ECI: X through Greenwich at lift-off, Z to the north pole";

impl FrameInfo {
    pub fn new(planet: &Planet, epoch: Option<&crate::model::frames::epoch::LiftoffEpoch>) -> Self {
        Self {
            eci: ECI_DESCRIPTION.to_string(),
            earth_rotation_rad_s: planet.rotation_rad_s,
            epoch_utc: epoch.map(|e| e.iso_utc()),
            ut1_minus_utc_s: epoch.map(|e| e.ut1_minus_utc_s),
        }
    }
}

/// Contents of summary.json.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Summary {
    pub mission: String,
    pub converged: bool,
    pub solvers: Vec<SolverStats>,
    pub events: Events,
    pub coast_s: f64,
    pub stage3_burn_s: f64,
    pub final_mass_kg: f64,
    pub insertion: Insertion,
    pub errors: InsertionErrors,
    pub peaks: Peaks,
    /// Reference radius behind the linear-gravity Schuler frequency of each sub-arc of
    /// each vacuum arc (m).
    pub gravity_reference_radius_m: Vec<Vec<f64>>,
    pub truth_check: Option<TruthCheck>,
    /// Wall time of the whole plan (ms): every solve (the throttle and junction fixed
    /// points, AMS, FD or FPI, the continuations) and the truth check; the `solvers[]`
    /// entries count each solver's own share.
    pub total_wall_ms: f64,
    /// The frame and epoch of the profile's states.
    pub frame: FrameInfo,
}
