//! Top-level error type and the exit codes of the `ascent` binary.
//!
//! Exit codes: the table `EXIT_STATUSES` of the command line (0 success; 1 a solver did not converge or
//! another run-time failure; 2 bad input; 3 the orbit was not reached: a `fly` outside its
//! insertion tolerances, a `montecarlo` campaign with any run that did not reach it).

use thiserror::Error;

pub use crate::mission::InputError;

/// Everything the binary can fail with, one variant per layer (the text a user sees is
/// the layer's own message, prefixed by the mission where there is one).
#[derive(Debug, Error)]
pub enum Error {
    #[error("bad input: {0}")]
    Input(#[from] InputError),
    /// The vacuum solver (AMS, Sec. 5.3) of a vacuum-only plan.
    #[error("{mission}: {source}")]
    Vacuum {
        mission: String,
        source: Box<crate::vacuum::plan::PlanError>,
    },
    /// The lift-off plan: the junction iteration (Sec. 5.1) and the solvers inside it.
    #[error("{mission}: {source}")]
    Junction {
        mission: String,
        source: Box<crate::junction::JunctionError>,
    },
    /// Placing the drops at a flight condition (a fairing): the planner's fixed point.
    #[error("{mission}: {source}")]
    Drop {
        mission: String,
        source: Box<crate::model::vehicle_drops::DropError>,
    },
    /// The closed loop (Sec. 6.3).
    #[error("{mission}: {source}")]
    Fly {
        mission: String,
        source: Box<crate::fly::FlyError>,
    },
    /// The open-loop truth flight of a plan.
    #[error("truth check: {0}")]
    Truth(#[from] crate::truth::TruthError),
    #[error("i/o error on {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    /// Rendering an output (JSON, CSV, SVG) failed.
    #[error("{0}")]
    Output(String),
    #[error("{0}")]
    Other(String),
    /// The flight (or campaign) ran, its outputs are written, and the orbit was not
    /// reached (exit 3).
    #[error("{0}")]
    OrbitMissed(String),
}

impl Error {
    /// Whether this is a write to a closed pipe (`ascent ... | head`): the reader has
    /// gone, and the command ends quietly with status 0.
    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, Error::Io { source, .. } if source.kind() == std::io::ErrorKind::BrokenPipe)
    }

    /// Process exit code for this error (see module docs).
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input(_) => 2,
            Error::OrbitMissed(_) => 3,
            _ => 1,
        }
    }
}
