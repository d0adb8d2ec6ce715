//! The Kepler coast of Sec. 5.3.2 (Eq. 5.72: r = f r0 + g v0, v = fdot r0 + gdot v0) and
//! its state transition matrix (Appendix A, Eqs. 8.17-8.21).
//!
//! - [`propagate_universal`]: Lagrange coefficients in closed form through the universal
//!   variable chi (Stumpff functions in [`stumpff`]), Kepler's equation solved by
//!   bracketed Newton; valid for any conic and any sign of dt.
//! - [`propagate_series`]: the truncated f and g series of Eq. 5.73, as the dissertation
//!   uses (8 terms).
//! - [`propagate_with_partials`]: the analytic d(r, v)/d(r0, v0) of Eqs. 8.18-8.20 by the
//!   chain rule through chi; [`KeplerSolution::state_rate`] is the partial in dt.
//!
//! Units: anything consistent with `mu` (SI, or Sec. 3.2 units with mu = 1).

mod series;
mod stm;
pub mod stumpff;
mod universal;

pub use series::propagate_series;
pub use stm::propagate_with_partials;
pub use universal::{propagate_universal, MAX_ITERATIONS};

use nalgebra::{Vector3, Vector6};
use thiserror::Error;

/// End state of a coast of duration dt from (r0, v0) and the Lagrange coefficients that
/// map one to the other (Eq. 5.72).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeplerSolution {
    /// Position at t0 + dt.
    pub r: Vector3<f64>,
    /// Velocity at t0 + dt.
    pub v: Vector3<f64>,
    pub f: f64,
    pub g: f64,
    pub fdot: f64,
    pub gdot: f64,
    /// Universal anomaly chi (length^(1/2)): the root of Kepler's equation for the
    /// universal solution; for the series, chi = alpha sqrt(mu) dt + sigma - sigma0 evaluated
    /// with the series' end state (the same identity the exact solution satisfies).
    pub chi: f64,
    /// Newton/bisection steps taken on Kepler's equation (0 for the series).
    pub iterations: usize,
}

impl KeplerSolution {
    /// Partial of the end state (r, v) in the coast duration dt: (v, -mu r/|r|^3).
    pub fn state_rate(&self, mu: f64) -> Vector6<f64> {
        let a = -mu / self.r.norm().powi(3) * self.r;
        Vector6::new(self.v.x, self.v.y, self.v.z, a.x, a.y, a.z)
    }
}

/// Errors of the Kepler propagation.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum KeplerError {
    #[error("Kepler coast: {what} must be finite and positive, got {value}")]
    InvalidInput { what: &'static str, value: f64 },
    #[error(
        "Kepler coast of dt = {dt} did not converge: residual {residual_time} (time units) \
         after {iterations} iterations, chi = {chi}"
    )]
    NotConverged {
        dt: f64,
        residual_time: f64,
        iterations: usize,
        chi: f64,
    },
}

/// Checks mu > 0, a non-zero finite r0, finite v0 and dt.
fn validate(r0: &Vector3<f64>, v0: &Vector3<f64>, dt: f64, mu: f64) -> Result<(), KeplerError> {
    let bad = |what, value: f64| Err(KeplerError::InvalidInput { what, value });
    if !(mu > 0.0 && mu.is_finite()) {
        return bad("mu", mu);
    }
    let rn = r0.norm();
    if !(rn > 0.0 && rn.is_finite()) {
        return bad("|r0|", rn);
    }
    if !v0.norm().is_finite() {
        return bad("|v0|", v0.norm());
    }
    if !dt.is_finite() {
        return bad("|dt| (finite)", dt);
    }
    Ok(())
}

/// The invariants of the initial state that f and g depend on: |r0|,
/// sigma0 = r0.v0/sqrt(mu), alpha = 2/|r0| - |v0|^2/mu (reciprocal semi-major axis).
#[derive(Debug, Clone, Copy)]
struct Invariants {
    r0: f64,
    sigma0: f64,
    alpha: f64,
    sqrt_mu: f64,
}

impl Invariants {
    fn new(r0: &Vector3<f64>, v0: &Vector3<f64>, mu: f64) -> Self {
        let rn = r0.norm();
        let sqrt_mu = mu.sqrt();
        Self {
            r0: rn,
            sigma0: r0.dot(v0) / sqrt_mu,
            alpha: 2.0 / rn - v0.norm_squared() / mu,
            sqrt_mu,
        }
    }
}

#[cfg(test)]
mod tests;
