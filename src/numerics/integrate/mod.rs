//! Error-controlled integration with exact event location.
//!
//! An adaptive Dormand-Prince 5(4) integrator ([`Dopri5`]) over `nalgebra::SVector<f64, N>`
//! with PI step-size control, Shampine's dense output and events located on the dense
//! output by Brent's method. Callers drive it with [`Dopri5::step`], which returns a
//! [`StopReason`] (`Step`, `Event`, `TStop`), or use [`Dopri5::integrate_to`].
//!
//! ```
//! use ascent::numerics::integrate::{Direction, Dopri5, EventSpec, FnSystem, Options, StopReason};
//! use nalgebra::Vector2;
//! // Harmonic oscillator y = (cos t, -sin t); stop where cos t falls through zero.
//! let mut sys = FnSystem::new(|_t, y: &Vector2<f64>| Vector2::new(y[1], -y[0]))
//!     .with_event(EventSpec::new(Direction::Falling, true), |_t, y| y[0]);
//! let mut ode = Dopri5::new(Options::default(), &mut sys, 0.0, Vector2::new(1.0, 0.0)).unwrap();
//! match ode.integrate_to(&mut sys, 10.0).unwrap() {
//!     StopReason::Event { t, .. } => assert!((t - std::f64::consts::FRAC_PI_2).abs() < 1e-10),
//!     other => panic!("{other:?}"),
//! }
//! ```

mod dense;
mod dopri5;
mod error;
mod events;
mod options;
mod system;
pub mod tableau;

pub use dopri5::{Dopri5, Stats, StopReason};
pub use error::IntegrateError;
pub use events::{brent, Direction, EventSpec, Root};
pub use options::Options;
pub use system::{EventFn, FnSystem, OdeSystem};

#[cfg(test)]
mod tests;
