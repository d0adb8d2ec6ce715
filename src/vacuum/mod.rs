//! Vacuum guidance by Analytical Multiple Shooting (AMS): Ch. 4, Sec. 5.3, Appendix A.
//!
//! Everything here works in the nondimensional units of Sec. 3.2 (see [`crate::model::units`]):
//! mu = 1, accelerations in g0, masses in kg, mass flow in kg per unit time.
//!
//! - [`costate`]: the analytical costate of Eq. 5.66 under linear gravity (Eq. 4.2).
//! - [`costate_flow`]: the costate of the inverse-square field along a reference
//!   trajectory (the `along_path` gravity model).
//! - [`quadrature`]: composite Milne rule of Eq. 5.71.
//! - [`thrust`]: thrust-acceleration history of a burn, with the constant-acceleration
//!   arc of Sec. 4.3.2.
//! - [`burn`]: the semi-analytical burn arc, Eqs. 5.67-5.70, and its partials (Appendix A,
//!   Eqs. 8.7-8.13).
//! - [`coast`]: the coast arc, state by f and g (Sec. 5.3.2, Eq. 5.72), costate by Eq. 5.66.
//! - [`terminal`]: terminal conditions of Sec. 4.2.3-4.2.4 and H(tau_f) = 0 (Eq. 4.9).
//! - [`shooting`]: unknowns and residuals of Eqs. 5.76-5.83 for any arc sequence, and
//!   their analytical Jacobian.
//! - [`newton`]: the modified Newton method with step halving, Eqs. 5.85-5.87.
//! - [`reference`]: whether a solution still flies the reference trajectories of its
//!   gravity models.
//! - [`guess`]: initial guesses built from the mission alone.
//! - [`input`]: what the solver knows of a mission ([`VacuumInput`], built once from it).
//! - [`plan`]: from a [`VacuumInput`] to a solved vacuum plan.

pub mod burn;
pub mod coast;
pub mod costate;
pub mod costate_flow;
pub mod elements_target;
pub mod gravity;
pub mod guess;
pub mod input;
pub mod liftoff;
pub mod newton;
pub mod pitch_program;
pub mod plan;
pub mod profile;
pub mod quadrature;
pub mod reference;
pub mod shooting;
pub mod terminal;
pub mod thrust;

pub use input::VacuumInput;
