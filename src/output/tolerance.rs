//! One insertion error against its tolerance ([`super::outcome`], the truth check of a
//! plan in [`super::summary`]).

use serde::Serialize;

/// One error against its bound.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct ToleranceCheck {
    /// The error's name as in summary.json's `errors` (`delta_r_m`, ...).
    pub name: &'static str,
    pub error: f64,
    pub tolerance: f64,
    /// |error| <= tolerance (false for a non-finite error).
    pub within: bool,
}

impl ToleranceCheck {
    pub fn new(name: &'static str, error: f64, tolerance: f64) -> Self {
        Self {
            name,
            error,
            tolerance,
            within: error.abs() <= tolerance,
        }
    }

    /// |error| / tolerance (infinite for a non-finite error).
    pub fn ratio(&self) -> f64 {
        let r = self.error.abs() / self.tolerance;
        if r.is_nan() {
            f64::INFINITY
        } else {
            r
        }
    }

    /// "delta_r_m = -1.335e5 (tolerance 10)".
    pub fn describe(&self) -> String {
        format!(
            "{} = {:.4e} (tolerance {})",
            self.name, self.error, self.tolerance
        )
    }
}
