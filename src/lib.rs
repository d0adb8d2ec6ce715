//! `ascent`: propellant-optimal launch-vehicle ascent planning after
//! "A fixed-point framework for launch vehicle ascent guidance" (the dissertation).
//!
//! The modules follow the data flow (docs/architecture.md):
//! mission file -> [`mission`] -> [`model`] -> solvers ([`endo`], [`vacuum`]) ->
//! [`junction`] -> closed loop ([`fly`]) -> [`output`]; [`app`] runs the jobs the command
//! line ([`cli`]) asks for. Below them: [`numerics`] (integration, Kepler coast) and
//! [`truth`] (the inverse-square truth simulator).
//!
//! Module map (paper section -> module):
//! - Sec. 3.2 nondimensionalisation, planet, atmosphere, aerodynamics (Eqs. 3.3-3.8,
//!   Appendix B), propulsion and throttle laws (Eqs. 3.37-3.42, 4.36-4.47), frames
//!   (Eqs. 3.9-3.22), orbital elements: [`model`]
//! - integration with events, Kepler coast by f and g (Sec. 5.3.2): [`numerics`]
//! - the shape all solvers share (termination, report, observer): [`solver`]
//! - Eq. 3.1 truth simulation: [`truth`]
//! - mission and vehicle files: [`mission`]
//! - Sec. 5.2 atmospheric solvers (FD, FPI): [`endo`]
//! - Ch. 4, Sec. 5.3, Appendix A vacuum guidance (AMS): [`vacuum`]
//! - Sec. 5.1 junction iteration, homotopy, throttle fixed point: [`junction`]
//! - Sec. 6.3.3-6.3.4 closed-loop guidance (`ascent fly`): [`fly`]
//! - outputs and figures (`ascent plot`): [`output`]
//! - the jobs behind the subcommands: [`app`]; the command line: [`cli`]

pub mod app;
pub mod cli;
pub mod endo;
pub mod error;
pub mod fly;
pub mod junction;
pub mod mission;
pub mod model;
pub mod numerics;
pub mod output;
pub mod solver;
pub mod truth;
pub mod vacuum;
