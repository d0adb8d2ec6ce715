//! Atmosphere models: the 1976 U.S. Standard Atmosphere with the exponential extension
//! above 86 km (docs/model.md), and a plain exponential atmosphere.
//!
//! Every model returns an [`AtmosphereSample`]: density, pressure, temperature and speed
//! of sound with their analytic derivatives with respect to geometric altitude
//! h = |r| - R0 (so d/dh = d/dr, the `rho_r` of Eq. 3.40).

mod exponential;
mod smooth;
mod us76;

pub use smooth::{
    HIGH_M as SMOOTH_HIGH_M, KNOT_SPACING_M as SMOOTH_KNOT_SPACING_M,
    MAX_DENSITY_REL_ERR as SMOOTH_MAX_DENSITY_REL_ERR,
};

use serde::Serialize;

/// Specific gas constant of air (J/(kg K)), the 1976 standard's R*/M0.
pub const R_AIR_J_KG_K: f64 = 287.0531;
/// Ratio of specific heats of air (the 1976 standard's speed of sound).
pub const GAMMA_AIR: f64 = 1.4;

/// Which atmosphere a mission flies through.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum Atmosphere {
    /// U.S. Standard Atmosphere 1976, 0-86 km, exponential above (scale height 5630 m).
    Us76,
    /// The planner's C1 interpolant of [`Atmosphere::Us76`] (module `smooth`).
    Us76Smooth,
    /// rho = rho0 * exp(-h / H); temperature and sound speed constant at `temperature_k`.
    Exponential {
        rho0_kg_m3: f64,
        scale_height_m: f64,
        temperature_k: f64,
    },
}

/// The state of the air at one altitude, with derivatives with respect to geometric
/// altitude (equivalently radius r).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AtmosphereSample {
    pub density_kg_m3: f64,
    pub pressure_pa: f64,
    pub temperature_k: f64,
    pub sound_speed_mps: f64,
    /// d rho / d r (kg/m^4).
    pub density_slope_kg_m4: f64,
    /// d p / d r (Pa/m).
    pub pressure_slope_pa_m: f64,
    /// d T / d r (K/m).
    pub temperature_slope_k_m: f64,
    /// d a / d r (1/s).
    pub sound_speed_slope_per_s: f64,
}

impl Atmosphere {
    /// The air at geometric altitude `altitude_m` above the sphere of radius R0.
    ///
    /// US76 extends its lowest layer below 0 m (down to -5 km, held constant below that);
    /// the exponential model is evaluated as written for any altitude.
    pub fn sample(&self, altitude_m: f64) -> AtmosphereSample {
        match *self {
            Atmosphere::Us76 => us76::sample(altitude_m),
            Atmosphere::Us76Smooth => smooth::sample(altitude_m),
            Atmosphere::Exponential {
                rho0_kg_m3,
                scale_height_m,
                temperature_k,
            } => exponential::sample(rho0_kg_m3, scale_height_m, temperature_k, altitude_m),
        }
    }

    /// Checks the parameters of the model; the message quotes the valid range.
    /// The planner's form of this atmosphere: [`Atmosphere::Us76Smooth`] for the 1976
    /// standard (its slopes are continuous), the model itself otherwise.
    pub fn smoothed(self) -> Self {
        match self {
            Atmosphere::Us76 | Atmosphere::Us76Smooth => Atmosphere::Us76Smooth,
            other => other,
        }
    }

    pub fn validate(&self) -> Result<(), String> {
        match *self {
            Atmosphere::Us76 | Atmosphere::Us76Smooth => Ok(()),
            Atmosphere::Exponential {
                rho0_kg_m3,
                scale_height_m,
                temperature_k,
            } => {
                let positive = [
                    ("rho0_kg_m3", rho0_kg_m3),
                    ("scale_height_m", scale_height_m),
                    ("temperature_k", temperature_k),
                ];
                for (name, v) in positive {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(format!("{name} = {v}: must be finite and > 0"));
                    }
                }
                Ok(())
            }
        }
    }
}

/// Speed of sound (m/s) and its derivative with respect to temperature (m/(s K)):
/// a = sqrt(gamma R T).
fn sound_speed(temperature_k: f64) -> (f64, f64) {
    let a = (GAMMA_AIR * R_AIR_J_KG_K * temperature_k).sqrt();
    (a, 0.5 * GAMMA_AIR * R_AIR_J_KG_K / a)
}

#[cfg(test)]
pub(crate) mod test_util {
    use super::AtmosphereSample;

    /// Compares every slope of `f` at `h` with a central difference of step `step_m`.
    /// The error is relative to max(|analytic|, |central difference|, |value| * 1e-7 /m),
    /// the last term so that a slope that is zero analytically must be zero to rounding.
    pub fn check_slopes(f: impl Fn(f64) -> AtmosphereSample, h: f64, step_m: f64, rel: f64) {
        let s = f(h);
        let (up, dn) = (f(h + step_m), f(h - step_m));
        let fd = |a: f64, b: f64| (a - b) / (2.0 * step_m);
        let rows = [
            (
                "density",
                s.density_slope_kg_m4,
                fd(up.density_kg_m3, dn.density_kg_m3),
                s.density_kg_m3,
            ),
            (
                "pressure",
                s.pressure_slope_pa_m,
                fd(up.pressure_pa, dn.pressure_pa),
                s.pressure_pa,
            ),
            (
                "temperature",
                s.temperature_slope_k_m,
                fd(up.temperature_k, dn.temperature_k),
                s.temperature_k,
            ),
            (
                "sound speed",
                s.sound_speed_slope_per_s,
                fd(up.sound_speed_mps, dn.sound_speed_mps),
                s.sound_speed_mps,
            ),
        ];
        for (name, analytic, numeric, value) in rows {
            let scale = analytic.abs().max(numeric.abs()).max(value.abs() * 1e-7);
            let err = (analytic - numeric).abs() / scale;
            assert!(
                err < rel,
                "{name} slope at h = {h} m: analytic {analytic:e}, central difference \
                 {numeric:e}, rel err {err:e} >= {rel:e}"
            );
        }
    }
}
