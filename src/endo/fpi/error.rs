//! Why an FPI solve (Sec. 5.2.2-5.2.5) failed.

use crate::endo::grid::SetupError;
use crate::solver::SolveReport;
use thiserror::Error;

/// Which sweep a failing node belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sweep {
    /// Eq. 5.12, x_i = zeta_i(x_i).
    State,
    /// Eq. 5.11, p_{i-1} = eta_i(p_{i-1}).
    Costate,
}

/// Why an FPI solve failed. Every failure of the iteration carries the report of the outer
/// iterations done ([`FpiError::report`]: outer iterations completed, the sum of Eq. 5.13
/// at the last of them, evaluations, the termination reason).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FpiError {
    #[error("FPI option {name} = {value}: {expected}")]
    InvalidOption {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error("FPI outer relaxation {relaxation} needs the Jacobian of the outer map (Eq. 5.22): inner loops only")]
    InnerOnlyRelaxation { relaxation: &'static str },
    #[error("FPI setup: {0}")]
    Setup(#[from] SetupError),
    #[error("FPI {sweep:?} fixed point at node {node} failed to converge in {iterations} iterations (outer iteration {outer_iteration}): residual {residual:e}; outer loop: {} iterations done, residual {:e}", .report.iterations, .report.residual)]
    NodeNotConverged {
        sweep: Sweep,
        node: usize,
        outer_iteration: usize,
        iterations: usize,
        residual: f64,
        report: Box<SolveReport>,
    },
    #[error("FPI outer loop did not converge in {} iterations: residual {:e}", .report.iterations, .report.residual)]
    OuterNotConverged { report: Box<SolveReport> },
}

impl FpiError {
    /// The work done before the failure: `None` when the iteration did not start (an
    /// invalid option or setup).
    pub fn report(&self) -> Option<&SolveReport> {
        match self {
            FpiError::InvalidOption { .. }
            | FpiError::InnerOnlyRelaxation { .. }
            | FpiError::Setup(_) => None,
            FpiError::NodeNotConverged { report, .. } | FpiError::OuterNotConverged { report } => {
                Some(report)
            }
        }
    }
}
