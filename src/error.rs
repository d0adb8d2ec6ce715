//! Top-level error type and the exit codes of the `ascent` binary.
//!
//! Exit codes: the table `EXIT_STATUSES` of the command line (0 success; 1 a solver did not converge or
//! another run-time failure; 2 bad input; 3 the orbit was not reached).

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
            _ => 1,
        }
    }
}
