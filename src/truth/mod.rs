//! The truth simulator: Eq. 3.1 integrated in SI-equivalent scaled variables,
//!
//! r' = V, V' = -mu r/|r|^3 + (T 1_b + A + N)/m, m' = -mdot,
//!
//! with the vehicle's thrust segments burned in order, depletion located exactly,
//! jettison, coasts, the throttle laws of Sec. 3.5 (q limit Eqs. 3.39-3.42, axial limit
//! Eq. 3.37) and the off-nominal scales and winds of `mission.truth` (docs/model.md).
//!
//! - [`TruthModel`]: the forces at one state ([`TruthModel::flow`]); built from a mission
//!   ([`TruthModel::from_mission`]) or from parts.
//! - [`Steering`]: the body axis and commanded throttle, evaluated inside the derivative;
//!   [`SteeringTable`] and closures implement it.
//! - [`Phase`] schedules and [`TruthModel::fly`] -> [`Trajectory`] (samples and events).
//!
//! Model choices (docs/model.md): V_r = V - omega_E x r - V_w (Eq. 3.6) with the
//! wind profile's east/north components along the local east/north; q = 0.5 rho V_r^2;
//! Ma = V_r / a; aerodynamic forces only while an atmospheric segment burns; the
//! commanded throttle is lowered by the q law (atmospheric segments) and then by the
//! axial law (all burns), and the mass flow follows the throttle flown; in a coast the
//! reported body axis is the inertial-velocity direction. Off-nominal scales: thrust
//! (including DeltaT) times `thrust_scale`, mass flow times `mass_flow_scale`, density
//! (and its slope) times `density_scale`, C_A, C_N (and the heads-up side force C_Y)
//! times `aero_scale`. alpha, 1_n and the side force follow the mission's
//! `model.aero_frame` ([`crate::model::frames`], "aero").
//!
//! Integration: [`crate::numerics::integrate::Dopri5`] with `truth.rel_tol` / `truth.abs_tol`
//! (mission defaults 1e-10 / 1e-12) on the state (r/R0, V/sqrt(R0 g0), m/m_start), time in
//! seconds; burnout located to [`EVENT_TOL_S`] on the dense output.

mod error;
mod model;
pub mod observables;
mod sim;
mod state;
mod steering;
mod system;

pub use error::TruthError;
pub use model::{Flow, TruthModel, TruthSettings};
pub use sim::{start_state, EVENT_TOL_S};
pub use state::{EventKind, Phase, Sample, Trajectory, TruthEvent, TruthState};
pub use steering::{Command, Steering, SteeringTable};

#[cfg(test)]
mod tests;
