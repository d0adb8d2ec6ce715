//! Numerical building blocks with no physics of their own: error-controlled integration with
//! events (Dormand-Prince 5(4)), the Kepler coast by universal variables (Sec. 5.3.2), and
//! the Anderson mixer of the fixed-point iterations.

pub mod anderson;
pub mod integrate;
pub mod kepler;
