//! Errors of the integrator; every variant carries the numbers needed to locate it.

use thiserror::Error;

/// Why an integration failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum IntegrateError {
    /// The controller asked for a step too small to advance time.
    #[error("step size {h} too small at t = {t} (minimum {h_min})")]
    StepSizeTooSmall { t: f64, h: f64, h_min: f64 },
    /// More than `max_steps` attempted steps.
    #[error("more than {max_steps} steps without reaching the end (t = {t})")]
    TooManySteps { t: f64, max_steps: usize },
    /// A derivative component evaluated to NaN or infinity.
    #[error("non-finite derivative (component {component} = {value}) at t = {t}")]
    NonFiniteDerivative {
        t: f64,
        component: usize,
        value: f64,
    },
    /// An event function evaluated to NaN or infinity.
    #[error("non-finite value {value} of event function {index} at t = {t}")]
    NonFiniteEvent { t: f64, index: usize, value: f64 },
    /// An option outside its documented range (the message quotes the range).
    #[error("integrator option {name} = {value}: {expected}")]
    InvalidOption {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// The integrator only runs forward in time.
    #[error("stop time {t_stop} is before the current time {t}; integration runs forward only")]
    StopTimeBehind { t: f64, t_stop: f64 },
    /// Dense output requested outside the last accepted step.
    #[error("dense output at t = {t} is outside the last step [{t0}, {t1}]")]
    OutsideLastStep { t: f64, t0: f64, t1: f64 },
    /// Dense output requested before any step was accepted.
    #[error("no step accepted yet: dense output unavailable at t = {t}")]
    NoStepYet { t: f64 },
}
