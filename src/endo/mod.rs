//! Atmospheric (endo-atmospheric) guidance: the two-point boundary-value problem on
//! [0, tau_1] of Sec. 5.1-5.2, x(0) = x0 (Eq. 5.3), p(tau_1) = p_tau1 (Eq. 5.4), solved by
//! finite differences (FD, Sec. 5.2.1) or by fixed-point iteration (FPI, Sec. 5.2.2-5.2.5).
//!
//! All in the nondimensional units of Sec. 3.2. y = (x, p) = (r, V, p_r, p_V) in R^12.

pub mod bvp;

// FD and FPI solvers (Sec. 5.2).
pub mod block;
pub mod fd;
pub mod fpi;
pub mod grid;
pub mod nodal;
pub mod relax;
#[cfg(test)]
mod tests;

// The atmospheric optimal-control problem (Ch. 3): dynamics, costates, control, Jacobian.
pub mod problem;

/// Why an atmospheric solve failed: the error of the solver that ran.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EndoError {
    #[error("{0}")]
    Fd(#[from] fd::FdError),
    #[error("{0}")]
    Fpi(#[from] fpi::FpiError),
}

impl EndoError {
    /// The work the failed solver did, with its termination reason, iterations and residual
    /// (`None` for an invalid option or setup).
    pub fn report(&self) -> Option<&crate::solver::SolveReport> {
        match self {
            EndoError::Fd(e) => e.report(),
            EndoError::Fpi(e) => e.report(),
        }
    }
}
