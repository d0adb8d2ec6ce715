//! Errors of the truth simulator.

use crate::model::frames::FrameError;
use crate::numerics::integrate::IntegrateError;
use thiserror::Error;

/// Why a truth simulation failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TruthError {
    #[error("phase {phase}: integration failed: {source}")]
    Integrate {
        phase: usize,
        source: IntegrateError,
    },
    #[error(
        "steering command at t = {t_s} s: body axis norm {axis_norm}, throttle {throttle} \
         (need a finite non-zero axis and a throttle in [{throttle_min}, 1])"
    )]
    BadCommand {
        t_s: f64,
        axis_norm: f64,
        throttle: f64,
        throttle_min: f64,
    },
    #[error("steering table row {row}: {message}")]
    SteeringTable { row: usize, message: String },
    #[error("phase {phase} burns segment {segment}, but segment {expected} is next (segments burn in order)")]
    SegmentOrder {
        phase: usize,
        segment: usize,
        expected: usize,
    },
    #[error("phase {phase} burns segment {segment}, but the vehicle has {count} segments")]
    NoSuchSegment {
        phase: usize,
        segment: usize,
        count: usize,
    },
    #[error("phase {phase} ends at t = {end_t_s} s, before its start at t = {t_s} s")]
    EndBeforeStart {
        phase: usize,
        end_t_s: f64,
        t_s: f64,
    },
    #[error("phase {phase}: the vehicle hit the ground (altitude below -1 m) at t = {t_s} s")]
    Impact { phase: usize, t_s: f64 },
    #[error("phase {phase}: mass {mass_kg} kg is not positive at t = {t_s} s")]
    NoMass {
        phase: usize,
        t_s: f64,
        mass_kg: f64,
    },
    #[error("segment {segment}: {message}")]
    Engine { segment: usize, message: String },
    #[error("truth setting {name} = {value}: {expected}")]
    InvalidSetting {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error("start state: {field} = {value}: {expected}")]
    BadStart {
        field: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error("guidance frame: {0}")]
    Frame(#[from] FrameError),
}
