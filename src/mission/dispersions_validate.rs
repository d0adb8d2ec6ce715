//! `[dispersions]` as read from the file and its validation into
//! [`super::dispersions::Dispersions`] (schema: docs/mission-format.md).

use super::checks::{finite, issue, join, non_negative, positive, Checked};
use super::dispersions::*;
use super::Start;
use crate::model::vehicle::Vehicle;
use nalgebra::Matrix6;
use serde::Deserialize;
use std::collections::BTreeMap;

/// `{ dist = "normal", mean = 0, sigma = 0.01 }` and the other two.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(tag = "dist", rename_all = "snake_case", deny_unknown_fields)]
pub enum RawDistribution {
    Normal {
        #[serde(default)]
        mean: f64,
        sigma: f64,
    },
    TruncatedNormal {
        #[serde(default)]
        mean: f64,
        sigma: f64,
        low: f64,
        high: f64,
    },
    Uniform {
        low: f64,
        high: f64,
    },
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSegmentDispersion {
    pub thrust: Option<RawDistribution>,
    pub mass_flow: Option<RawDistribution>,
    pub propellant: Option<RawDistribution>,
    pub jettison: Option<RawDistribution>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDensityDispersion {
    pub bias: Option<RawDistribution>,
    #[serde(default)]
    pub sigma: f64,
    pub correlation_length_m: Option<f64>,
    pub step_m: Option<f64>,
    pub top_m: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWindDispersion {
    pub speed_mps: RawDistribution,
    pub direction_deg: Option<RawDistribution>,
    pub peak_altitude_m: f64,
    pub width_m: f64,
    #[serde(default)]
    pub turbulence_sigma_mps: f64,
    pub correlation_length_m: Option<f64>,
    pub step_m: Option<f64>,
    pub top_m: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStartDispersion {
    pub covariance: Vec<Vec<f64>>,
}

/// `[dispersions]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDispersions {
    /// By segment name; `all` applies to every segment not named.
    #[serde(default)]
    pub segments: BTreeMap<String, RawSegmentDispersion>,
    pub start_mass_kg: Option<RawDistribution>,
    pub axial_coefficient: Option<RawDistribution>,
    pub normal_coefficient: Option<RawDistribution>,
    pub density: Option<RawDensityDispersion>,
    pub wind: Option<RawWindDispersion>,
    pub start: Option<RawStartDispersion>,
}

/// Default tabulation step of the density and wind profiles (m).
pub const DEFAULT_PROFILE_STEP_M: f64 = 250.0;
/// Default top of the density profile (m): above it the first stage is out of the air.
pub const DEFAULT_DENSITY_TOP_M: f64 = 120_000.0;
/// Default top of the wind profile (m).
pub const DEFAULT_WIND_TOP_M: f64 = 60_000.0;
/// Default correlation length of the Gauss-Markov processes (m).
pub const DEFAULT_CORRELATION_LENGTH_M: f64 = 2_000.0;
/// Most table points of one profile.
const MAX_PROFILE_POINTS: f64 = 100_000.0;

fn distribution(field: &str, raw: &RawDistribution) -> Checked<Distribution> {
    let f = |k: &str, v: f64| finite(&join(field, k), v);
    Ok(match *raw {
        RawDistribution::Normal { mean, sigma } => Distribution::Normal {
            mean: f("mean", mean)?,
            sigma: non_negative(&join(field, "sigma"), sigma, "")?,
        },
        RawDistribution::TruncatedNormal {
            mean,
            sigma,
            low,
            high,
        } => {
            let (mean, low, high) = (f("mean", mean)?, f("low", low)?, f("high", high)?);
            let sigma = non_negative(&join(field, "sigma"), sigma, "")?;
            if !(low <= mean - 0.5 * sigma && high >= mean + 0.5 * sigma) {
                return Err(issue(
                    field,
                    format!(
                        "expected low <= mean - sigma/2 and high >= mean + sigma/2, got low {low}, mean {mean}, sigma {sigma}, high {high}"
                    ),
                ));
            }
            Distribution::TruncatedNormal {
                mean,
                sigma,
                low,
                high,
            }
        }
        RawDistribution::Uniform { low, high } => {
            let (low, high) = (f("low", low)?, f("high", high)?);
            if low > high {
                return Err(issue(
                    field,
                    format!("expected low <= high, got low {low}, high {high}"),
                ));
            }
            Distribution::Uniform { low, high }
        }
    })
}

fn optional(field: &str, raw: &Option<RawDistribution>) -> Checked<Option<Distribution>> {
    raw.as_ref().map(|d| distribution(field, d)).transpose()
}

/// A relative dispersion: every value it can draw keeps 1 + x > 0.
fn relative(field: &str, raw: &Option<RawDistribution>) -> Checked<Option<Distribution>> {
    let d = optional(field, raw)?;
    let bounded_below = |low: f64| {
        if low > -1.0 {
            Ok(())
        } else {
            Err(issue(
                field,
                format!("a relative dispersion must keep 1 + x > 0: expected low > -1, got {low}"),
            ))
        }
    };
    match d {
        Some(Distribution::Uniform { low, .. }) => bounded_below(low)?,
        Some(Distribution::TruncatedNormal { low, .. }) => bounded_below(low)?,
        Some(Distribution::Normal { mean, sigma }) if mean - 6.0 * sigma <= -1.0 => {
            return Err(issue(
                field,
                format!("a relative dispersion must keep 1 + x > 0: mean - 6 sigma must be > -1 (use truncated_normal), got mean {mean}, sigma {sigma}"),
            ))
        }
        _ => {}
    }
    Ok(d)
}

fn profile_grid(
    field: &str,
    step: Option<f64>,
    top: Option<f64>,
    default_top: f64,
) -> Checked<(f64, f64)> {
    let step = positive(
        &join(field, "step_m"),
        step.unwrap_or(DEFAULT_PROFILE_STEP_M),
        "m",
    )?;
    let top = positive(&join(field, "top_m"), top.unwrap_or(default_top), "m")?;
    if top / step > MAX_PROFILE_POINTS {
        return Err(issue(
            join(field, "step_m"),
            format!("expected at most {MAX_PROFILE_POINTS} points up to top_m = {top} m, got step {step} m"),
        ));
    }
    Ok((step, top))
}

/// Check `[dispersions]` against the vehicle and the start.
pub(crate) fn validate_dispersions(
    raw: &RawDispersions,
    vehicle: &Vehicle,
    start: &Start,
) -> Checked<Dispersions> {
    let names: Vec<&str> = vehicle.segments.iter().map(|s| s.name.as_str()).collect();
    for key in raw.segments.keys() {
        if key != "all" && !names.contains(&key.as_str()) {
            return Err(issue(
                format!("dispersions.segments.{key}"),
                format!(
                    "no vehicle segment of that name; expected one of {} or \"all\"",
                    names.join(", ")
                ),
            ));
        }
    }
    let mut segments = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let (key, seg) = match raw.segments.get(*name) {
            Some(s) => (*name, s),
            None => match raw.segments.get("all") {
                Some(s) => ("all", s),
                None => continue,
            },
        };
        let p = format!("dispersions.segments.{key}");
        segments.push(SegmentDispersion {
            segment: k,
            name: name.to_string(),
            thrust: relative(&join(&p, "thrust"), &seg.thrust)?,
            mass_flow: relative(&join(&p, "mass_flow"), &seg.mass_flow)?,
            propellant: relative(&join(&p, "propellant"), &seg.propellant)?,
            jettison: relative(&join(&p, "jettison"), &seg.jettison)?,
        });
    }
    let density = match &raw.density {
        Some(d) => {
            let f = "dispersions.density";
            let (step_m, top_m) = profile_grid(f, d.step_m, d.top_m, DEFAULT_DENSITY_TOP_M)?;
            let sigma = non_negative(&join(f, "sigma"), d.sigma, "")?;
            if sigma >= 0.5 {
                return Err(issue(
                    join(f, "sigma"),
                    format!("expected a value in [0, 0.5), got {sigma}"),
                ));
            }
            Some(DensityDispersion {
                bias: relative(&join(f, "bias"), &d.bias)?,
                sigma,
                correlation_length_m: positive(
                    &join(f, "correlation_length_m"),
                    d.correlation_length_m
                        .unwrap_or(DEFAULT_CORRELATION_LENGTH_M),
                    "m",
                )?,
                step_m,
                top_m,
            })
        }
        None => None,
    };
    let wind = match &raw.wind {
        Some(w) => {
            let f = "dispersions.wind";
            let (step_m, top_m) = profile_grid(f, w.step_m, w.top_m, DEFAULT_WIND_TOP_M)?;
            Some(WindDispersion {
                speed_mps: distribution(&join(f, "speed_mps"), &w.speed_mps)?,
                direction_deg: match &w.direction_deg {
                    Some(d) => distribution(&join(f, "direction_deg"), d)?,
                    None => Distribution::Uniform {
                        low: 0.0,
                        high: 360.0,
                    },
                },
                peak_altitude_m: non_negative(&join(f, "peak_altitude_m"), w.peak_altitude_m, "m")?,
                width_m: positive(&join(f, "width_m"), w.width_m, "m")?,
                turbulence_sigma_mps: non_negative(
                    &join(f, "turbulence_sigma_mps"),
                    w.turbulence_sigma_mps,
                    "m/s",
                )?,
                correlation_length_m: positive(
                    &join(f, "correlation_length_m"),
                    w.correlation_length_m
                        .unwrap_or(DEFAULT_CORRELATION_LENGTH_M),
                    "m",
                )?,
                step_m,
                top_m,
            })
        }
        None => None,
    };
    let start_disp = match &raw.start {
        Some(s) => {
            let f = "dispersions.start.covariance";
            if !matches!(start, Start::State(_)) {
                return Err(issue(
                    f,
                    "a start-state covariance needs a [start] state; a lift-off mission starts at rest on the pad",
                ));
            }
            Some(start_covariance(f, &s.covariance)?)
        }
        None => None,
    };
    Ok(Dispersions {
        segments,
        start_mass_kg: optional("dispersions.start_mass_kg", &raw.start_mass_kg)?,
        axial_coefficient: relative("dispersions.axial_coefficient", &raw.axial_coefficient)?,
        normal_coefficient: relative("dispersions.normal_coefficient", &raw.normal_coefficient)?,
        density,
        wind,
        start: start_disp,
    })
}

/// A 6x6 symmetric positive semi-definite covariance and its symmetric square root.
fn start_covariance(field: &str, rows: &[Vec<f64>]) -> Checked<StartDispersion> {
    if rows.len() != 6 || rows.iter().any(|r| r.len() != 6) {
        return Err(issue(
            field,
            "expected 6 rows of 6 numbers (x, y, z in m, vx, vy, vz in m/s; ECI)",
        ));
    }
    let mut c = Matrix6::zeros();
    for (i, row) in rows.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            c[(i, j)] = finite(&format!("{field}[{i}][{j}]"), v)?;
        }
    }
    let scale = c.abs().max().max(f64::MIN_POSITIVE);
    if (c - c.transpose()).abs().max() > 1e-12 * scale {
        return Err(issue(field, "expected a symmetric matrix"));
    }
    let eig = c.symmetric_eigen();
    if eig.eigenvalues.min() < -1e-9 * scale {
        return Err(issue(
            field,
            format!(
                "expected a positive semi-definite matrix; its smallest eigenvalue is {:.3e}",
                eig.eigenvalues.min()
            ),
        ));
    }
    let sqrt = eig.eigenvalues.map(|l| l.max(0.0).sqrt());
    let square_root =
        eig.eigenvectors * Matrix6::from_diagonal(&sqrt) * eig.eigenvectors.transpose();
    Ok(StartDispersion {
        covariance: c,
        square_root,
    })
}
