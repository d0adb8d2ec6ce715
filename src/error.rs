//! Top-level error type and the exit codes of the `ascent` binary.
//!
//! Exit codes: 0 success; 1 a solver did not converge (or another run-time failure);
//! 2 bad input (mission or vehicle file, command-line value); 3 the orbit was not reached
//! (a `fly` whose insertion is outside the target tolerances, a `montecarlo` campaign with
//! any run that did not reach it; the outputs are written).

use thiserror::Error;

/// A problem with user input: which file, where, which field, what was expected.
#[derive(Debug, Clone, Error, PartialEq)]
#[error("{file}{location}: {}{message}", field_prefix(field))]
pub struct InputError {
    pub file: String,
    /// ":line:column" when known, else empty.
    pub location: String,
    /// Dotted key path, e.g. `target.eccentricity`.
    pub field: String,
    pub message: String,
}

/// `field: ` or nothing when the error concerns no particular key (a TOML syntax error).
fn field_prefix(field: &str) -> String {
    if field.is_empty() {
        String::new()
    } else {
        format!("{field}: ")
    }
}

impl InputError {
    pub fn new(
        file: impl Into<String>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Self {
            file: file.into(),
            location: String::new(),
            field: field.into(),
            message: message.into(),
        }
    }
    pub fn at(mut self, line: usize, column: usize) -> Self {
        self.location = format!(":{line}:{column}");
        self
    }
}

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
    /// The flight (or campaign) ran, its outputs are written, and the orbit was not
    /// reached (exit 3).
    #[error("{0}")]
    OrbitMissed(String),
}

impl Error {
    /// Process exit code for this error (see module docs).
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input(_) => 2,
            Error::OrbitMissed(_) => 3,
            _ => 1,
        }
    }
}
