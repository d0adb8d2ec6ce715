//! The physical model in SI units: planet and launch site, nondimensional scales (Sec. 3.2),
//! atmosphere, aerodynamics, propulsion and throttle laws, frames, the vehicle, orbital
//! elements. Pure functions and parameter structs; nothing here imports a solver.

pub mod aero;
pub mod atmosphere;
pub mod elements;
pub mod frames;
pub mod planet;
pub mod propulsion;
pub mod units;
pub mod vehicle;
pub mod vehicle_drops;
