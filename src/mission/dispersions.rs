//! `[dispersions]`: the random truth of a Monte Carlo campaign (`ascent montecarlo`),
//! validated. Each run draws its truth from these distributions; the guidance keeps
//! planning with the nominal mission. Schema and meaning: docs/mission-format.md
//! ("[dispersions]"); sampling: `crate::app::montecarlo::draw`.

use nalgebra::Matrix6;
use serde::Serialize;

/// A scalar distribution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "dist", rename_all = "snake_case")]
pub enum Distribution {
    /// Gaussian with this mean and standard deviation (sigma >= 0).
    Normal { mean: f64, sigma: f64 },
    /// Gaussian restricted to [low, high] (rejection sampling; the bounds lie at least
    /// half a sigma either side of the mean, so at least 38 % of draws are accepted).
    TruncatedNormal {
        mean: f64,
        sigma: f64,
        low: f64,
        high: f64,
    },
    /// Uniform on [low, high).
    Uniform { low: f64, high: f64 },
}

/// Dispersions of one thrust segment; each draw x is relative: the truth value is the
/// nominal times (1 + x).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentDispersion {
    /// Index into `vehicle.segments`.
    pub segment: usize,
    pub name: String,
    /// Vacuum thrust and its back-pressure table DeltaT(h).
    pub thrust: Option<Distribution>,
    /// Mass flow at full throttle (at fixed thrust, Isp scales by 1/(1 + x)).
    pub mass_flow: Option<Distribution>,
    /// Propellant load (the start mass changes by the same kilograms).
    pub propellant: Option<Distribution>,
    /// Mass dropped at the end of the segment (the start mass changes with it).
    pub jettison: Option<Distribution>,
}

/// Density: a bias and a first-order Gauss-Markov process in altitude; the truth density
/// is the model's times (1 + bias) (1 + x(h)), x stationary with standard deviation
/// `sigma` and autocorrelation exp(-|dh| / `correlation_length_m`), tabulated every
/// `step_m` from 0 to `top_m` (factor held beyond), the factor floored at
/// [`MIN_DENSITY_FACTOR`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DensityDispersion {
    pub bias: Option<Distribution>,
    pub sigma: f64,
    pub correlation_length_m: f64,
    pub step_m: f64,
    pub top_m: f64,
}

/// Smallest density factor a draw can give.
pub const MIN_DENSITY_FACTOR: f64 = 0.05;

/// Winds: a jet of speed `speed_mps` (drawn) blowing toward `direction_deg` (drawn,
/// clockwise from north) with a Gaussian altitude shape exp(-((h - peak)/width)^2 / 2),
/// plus east and north first-order Gauss-Markov turbulence in altitude (standard
/// deviation `turbulence_sigma_mps`, correlation length `correlation_length_m`), tabulated
/// every `step_m` from 0 to `top_m` (the wind is held beyond the top).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindDispersion {
    pub speed_mps: Distribution,
    pub direction_deg: Distribution,
    pub peak_altitude_m: f64,
    pub width_m: f64,
    pub turbulence_sigma_mps: f64,
    pub correlation_length_m: f64,
    pub step_m: f64,
    pub top_m: f64,
}

/// Start-state dispersion of a `[start]` mission: a zero-mean Gaussian in ECI position (m)
/// and velocity (m/s) with this covariance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StartDispersion {
    /// Rows/columns x, y, z (m), vx, vy, vz (m/s).
    pub covariance: Matrix6<f64>,
    /// S with S S^T = covariance (symmetric square root from the eigen-decomposition, so
    /// a singular covariance, e.g. zero, works).
    pub square_root: Matrix6<f64>,
}

/// All dispersions of a mission (every part optional; empty = the nominal truth).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Dispersions {
    /// In vehicle segment order.
    pub segments: Vec<SegmentDispersion>,
    /// Added to the start mass (kg), e.g. the payload.
    pub start_mass_kg: Option<Distribution>,
    /// C_A times (1 + x).
    pub axial_coefficient: Option<Distribution>,
    /// C_N (and the side force) times (1 + x).
    pub normal_coefficient: Option<Distribution>,
    pub density: Option<DensityDispersion>,
    pub wind: Option<WindDispersion>,
    pub start: Option<StartDispersion>,
}

impl Dispersions {
    /// True when nothing is dispersed.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
}
