//! Whether an insertion reached the target orbit: each error of the target against its
//! tolerance (`[guidance.insertion_tolerance]` for flights, `[truth.check_tolerance]` for
//! the truth check of a plan), and the outcome block of a flight's summary.json.

use super::summary::{Insertion, InsertionErrors};
use crate::fly::CutoffReason;
use crate::mission::{InsertionTolerance, OrbitElement, Target, TargetKind};
use crate::model::planet::Planet;
use serde::Serialize;

pub use super::tolerance::ToleranceCheck;

/// The errors the target constrains, each against its tolerance. Kinds `four` and `five`:
/// the Table 6.12 errors (dr, dV, dgamma, di, de, and dOmega where the node is fixed);
/// kind `elements`: each constrained element.
pub fn insertion_checks(
    insertion: &Insertion,
    errors: &InsertionErrors,
    target: &Target,
    planet: &Planet,
    tol: &InsertionTolerance,
) -> Vec<ToleranceCheck> {
    // An error the target constrains is always set; NaN (never within) if not.
    let set = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let mut out = Vec::new();
    match target.kind {
        TargetKind::Four | TargetKind::Five => {
            out.push(ToleranceCheck::new(
                "delta_r_m",
                set(errors.dr_m),
                tol.radius_m,
            ));
            out.push(ToleranceCheck::new(
                "delta_v_mps",
                set(errors.dv_mps),
                tol.speed_mps,
            ));
            out.push(ToleranceCheck::new(
                "delta_gamma_deg",
                set(errors.dgamma_deg),
                tol.flight_path_deg,
            ));
            out.push(ToleranceCheck::new(
                "delta_i_deg",
                errors.di_deg,
                tol.inclination_deg,
            ));
            out.push(ToleranceCheck::new("delta_e", errors.de, tol.eccentricity));
            if let Some(d) = errors.draan_deg {
                out.push(ToleranceCheck::new("delta_omega_deg", d, tol.raan_deg));
            }
        }
        TargetKind::Elements => {
            let wrap = |d: f64| (d + 180.0).rem_euclid(360.0) - 180.0;
            for el in &target.elements {
                out.push(match el {
                    OrbitElement::SemiMajorAxis => {
                        let a_star = target.semi_major_axis_m(planet);
                        ToleranceCheck::new(
                            "delta_a_m",
                            insertion.semi_major_axis_km * 1e3 - a_star,
                            tol.semi_major_axis_m,
                        )
                    }
                    OrbitElement::Eccentricity => {
                        ToleranceCheck::new("delta_e", errors.de, tol.eccentricity)
                    }
                    OrbitElement::Inclination => {
                        ToleranceCheck::new("delta_i_deg", errors.di_deg, tol.inclination_deg)
                    }
                    OrbitElement::Raan => ToleranceCheck::new(
                        "delta_omega_deg",
                        errors.draan_deg.unwrap_or(f64::NAN),
                        tol.raan_deg,
                    ),
                    OrbitElement::ArgPerigee => ToleranceCheck::new(
                        "delta_argp_deg",
                        wrap(
                            insertion.arg_perigee_deg - target.arg_perigee_deg.unwrap_or(f64::NAN),
                        ),
                        tol.arg_perigee_deg,
                    ),
                    OrbitElement::FlightPath => ToleranceCheck::new(
                        "delta_gamma_deg",
                        set(errors.dgamma_deg),
                        tol.flight_path_deg,
                    ),
                });
            }
        }
    }
    out
}

/// The check furthest outside (or least inside) its tolerance.
pub fn largest(checks: &[ToleranceCheck]) -> Option<&ToleranceCheck> {
    checks.iter().max_by(|a, b| a.ratio().total_cmp(&b.ratio()))
}

/// The `outcome` block of a flight's summary.json.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct FlightOutcome {
    /// Every check within its tolerance.
    pub orbit_reached: bool,
    pub tolerance: InsertionTolerance,
    pub checks: Vec<ToleranceCheck>,
    /// The error with the largest |error| / tolerance.
    pub largest_error: Option<ToleranceCheck>,
    pub cutoff_reason: CutoffReason,
    pub failed_cycles: usize,
    /// Propellant left in the last segment at cut-off (kg): the flight performance
    /// reserve.
    pub reserve_kg: f64,
}
