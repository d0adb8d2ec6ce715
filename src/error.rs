//! Top-level error type and the exit codes of the `ascent` binary.
//!
//! Exit codes: 0 success; 1 a solver did not converge (or another run-time failure);
//! 2 bad input (mission or vehicle file, command-line value).

use thiserror::Error;

pub use crate::mission::InputError;

/// Everything the binary can fail with.
#[derive(Debug, Error)]
pub enum Error {
    #[error("bad input: {0}")]
    Input(#[from] InputError),
    #[error("{0}")]
    NotConverged(String),
    #[error("i/o error on {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{0}")]
    Other(String),
}

impl Error {
    /// Process exit code for this error (see module docs).
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input(_) => 2,
            _ => 1,
        }
    }
}
