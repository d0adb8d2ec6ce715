//! A problem with user input: which file, where, which field, what was expected (exit 2).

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
