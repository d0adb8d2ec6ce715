//! `ascent`: propellant-optimal launch-vehicle ascent planning after
//! "A fixed-point framework for launch vehicle ascent guidance" (the dissertation).
//!
//! Module map (paper section -> module):
//! - Sec. 3.2 nondimensionalisation: [`units`]; planet and launch site: [`planet`]
//! - Sec. 3.1-3.2 atmosphere (US76, exponential): [`atmosphere`]
//! - Eqs. 3.3-3.8, Appendix B aerodynamics: [`aero`]
//! - Eqs. 3.5, 3.37-3.42, 4.36-4.47 propulsion and throttle laws: [`propulsion`]
//! - Sec. 3.3 frames, Eqs. 3.9-3.22: [`frames`]; orbital elements: [`elements`]
//! - Sec. 5.3.2 Kepler coast by f and g: [`kepler`]
//! - error-controlled integration with events: [`integrate`]
//! - Eq. 3.1 truth simulation: [`truth`]
//! - vehicle and mission files: [`vehicle`], [`mission`]
//! - Ch. 4, Sec. 5.3, Appendix A vacuum guidance (AMS): [`vacuum`]
//! - Sec. 6.3.3-6.3.4 closed-loop guidance (`ascent fly`): [`fly`]
//! - outputs: [`output`]; figures (`ascent plot`): [`plot`]; progress bars: [`progress`]
//! - the command line (`ascent check`, ...): [`cli`]

pub mod aero;
pub mod atmosphere;
pub mod cli;
pub mod elements;
pub mod endo;
pub mod error;
pub mod fly;
pub mod frames;
pub mod integrate;
pub mod junction;
pub mod junction_accel;
pub mod junction_homotopy;
pub mod junction_throttle;
pub mod kepler;
pub mod mission;
pub mod output;
pub mod planet;
pub mod plot;
pub mod progress;
pub mod propulsion;
pub mod run;
pub mod truth;
pub mod units;
pub mod vacuum;
pub mod vehicle;
