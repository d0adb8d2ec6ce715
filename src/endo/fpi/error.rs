//! Why an FPI solve (Sec. 5.2.2-5.2.5) failed.

use crate::endo::grid::SetupError;
use thiserror::Error;

/// Which sweep a failing node belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sweep {
    /// Eq. 5.12, x_i = zeta_i(x_i).
    State,
    /// Eq. 5.11, p_{i-1} = eta_i(p_{i-1}).
    Costate,
}

/// Why an FPI solve failed.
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
    #[error("FPI {sweep:?} fixed point at node {node} failed to converge in {iterations} iterations (outer iteration {outer_iteration}): residual {residual:e}")]
    NodeNotConverged {
        sweep: Sweep,
        node: usize,
        outer_iteration: usize,
        iterations: usize,
        residual: f64,
    },
    #[error("FPI outer loop did not converge in {iterations} iterations: residual {residual:e}")]
    OuterNotConverged { iterations: usize, residual: f64 },
}
