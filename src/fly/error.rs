//! Errors of a closed-loop flight.

use crate::truth::TruthError;
use thiserror::Error;

/// Why a closed-loop flight stopped without reaching cut-off.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FlyError {
    #[error("guidance cycle {cycle} at t = {t_s:.3} s: no plan to fly ({solver}: {message})")]
    NoPlan {
        cycle: usize,
        t_s: f64,
        solver: String,
        message: String,
    },
    #[error("guidance cycle {cycle} at t = {t_s:.3} s: truth simulation failed: {source}")]
    Truth {
        cycle: usize,
        t_s: f64,
        source: TruthError,
    },
    #[error("truth model: {0}")]
    Model(TruthError),
    #[error("the flight did not reach cut-off within {cycles} guidance cycles (t = {t_s:.1} s)")]
    TooLong { cycles: usize, t_s: f64 },
    #[error("the flight passed its wall-clock cap at guidance cycle {cycle} (t = {t_s:.1} s)")]
    TimeCap { cycle: usize, t_s: f64 },
}
