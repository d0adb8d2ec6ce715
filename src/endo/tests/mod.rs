//! Tests of the atmospheric solvers: FD and FPI on problems with known solutions
//! ([`models`]), the nodal iteration with stored G, and Tables 6.6-6.8 on a mission.

mod mission_k;
pub(crate) mod models;
mod nodal_reuse;
mod solvers;
