//! Settings of the Dormand-Prince integrator, validated once.

use super::error::IntegrateError;

/// Integrator settings. Defaults follow Hairer's `dopri5.f` where it has one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance; range [0, 1). Default 1e-10.
    pub rel_tol: f64,
    /// Absolute tolerance (units of y); range (0, inf). Default 1e-12.
    pub abs_tol: f64,
    /// First step size; None = Hairer's starting-step heuristic (`HINIT` of `dopri5.f`).
    pub initial_step: Option<f64>,
    /// Largest step size; range (0, inf]. Default inf.
    pub max_step: f64,
    /// Smallest step size before `StepSizeTooSmall`; range [0, inf). Default 0 (the
    /// round-off floor 10 * eps * |t| still applies, as in `dopri5.f`).
    pub min_step: f64,
    /// Most attempted steps per integrator; range [1, inf). Default 100 000 (`dopri5.f`).
    pub max_steps: usize,
    /// Safety factor of the step controller; range (1e-4, 1). Default 0.9 (`dopri5.f`).
    pub safety: f64,
    /// Smallest step ratio h_new/h; range (0, 1]. Default 0.2 (`dopri5.f` FAC1).
    pub min_factor: f64,
    /// Largest step ratio h_new/h; range [1, inf). Default 10 (`dopri5.f` FAC2).
    pub max_factor: f64,
    /// PI-control exponent beta on the previous error; range [0, 0.2]. Default 0.04
    /// (`dopri5.f`; Hairer, Norsett, Wanner Vol. I, Sec. IV.2, Eq. 2.43c).
    pub beta: f64,
    /// Event-location tolerance (units of t): the bracket width at which the root finder
    /// stops; range (0, inf). Default 1e-12. Round-off (2 eps |t|) is added.
    pub event_tol: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rel_tol: 1e-10,
            abs_tol: 1e-12,
            initial_step: None,
            max_step: f64::INFINITY,
            min_step: 0.0,
            max_steps: 100_000,
            safety: 0.9,
            min_factor: 0.2,
            max_factor: 10.0,
            beta: 0.04,
            event_tol: 1e-12,
        }
    }
}

impl Options {
    /// Options with these tolerances and every other field at its default.
    pub fn with_tolerances(rel_tol: f64, abs_tol: f64) -> Self {
        Self {
            rel_tol,
            abs_tol,
            ..Self::default()
        }
    }

    /// Check every field against its documented range.
    pub fn validate(&self) -> Result<(), IntegrateError> {
        let bad = |name, value, expected| {
            Err(IntegrateError::InvalidOption {
                name,
                value,
                expected,
            })
        };
        if !(self.rel_tol >= 0.0 && self.rel_tol < 1.0) {
            return bad("rel_tol", self.rel_tol, "range [0, 1)");
        }
        if !(self.abs_tol > 0.0 && self.abs_tol.is_finite()) {
            return bad("abs_tol", self.abs_tol, "range (0, inf)");
        }
        if let Some(h) = self.initial_step {
            if !(h > 0.0 && h.is_finite()) {
                return bad("initial_step", h, "range (0, inf)");
            }
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return bad("max_step", self.max_step, "range (0, inf]");
        }
        if !(self.min_step >= 0.0 && self.min_step.is_finite()) {
            return bad("min_step", self.min_step, "range [0, inf)");
        }
        if self.max_steps == 0 {
            return bad("max_steps", 0.0, "range [1, inf)");
        }
        if !(self.safety > 1e-4 && self.safety < 1.0) {
            return bad("safety", self.safety, "range (1e-4, 1)");
        }
        if !(self.min_factor > 0.0 && self.min_factor <= 1.0) {
            return bad("min_factor", self.min_factor, "range (0, 1]");
        }
        if !(self.max_factor >= 1.0 && self.max_factor.is_finite()) {
            return bad("max_factor", self.max_factor, "range [1, inf)");
        }
        if !(0.0..=0.2).contains(&self.beta) {
            return bad("beta", self.beta, "range [0, 0.2]");
        }
        if !(self.event_tol > 0.0 && self.event_tol.is_finite()) {
            return bad("event_tol", self.event_tol, "range (0, inf)");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_valid_and_ranges_enforced() {
        assert!(Options::default().validate().is_ok());
        let e = Options {
            rel_tol: 2.0,
            ..Options::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(
            e,
            IntegrateError::InvalidOption {
                name: "rel_tol",
                value: 2.0,
                expected: "range [0, 1)"
            }
        );
        assert!(Options {
            beta: 0.3,
            ..Options::default()
        }
        .validate()
        .is_err());
        assert!(Options {
            abs_tol: 0.0,
            ..Options::default()
        }
        .validate()
        .is_err());
        assert!(Options {
            max_step: f64::NAN,
            ..Options::default()
        }
        .validate()
        .is_err());
    }
}
