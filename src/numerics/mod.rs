//! Numerical building blocks with no physics of their own: error-controlled integration with
//! events (Dormand-Prince 5(4)) and the Kepler coast by universal variables (Sec. 5.3.2).

pub mod integrate;
pub mod kepler;
