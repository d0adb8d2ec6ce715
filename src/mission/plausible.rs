//! Physical plausibility ranges of the mission and vehicle numbers. A value outside its
//! range is bad input (exit 2) found by `check` and `plan` alike, before anything is
//! solved; each message quotes the range. The ranges are wide enough for any launch
//! vehicle and planet this model describes (the Moon to Jupiter, a sounding rocket to a
//! Saturn V) and narrow enough that every accepted number means something to the
//! solvers; the tolerance bounds are measured (docs/mission-format.md, "Ranges").

/// Highest insertion (perigee) altitude and highest start altitude (km): beyond the
/// geostationary radius an "ascent" is no longer one.
pub const MAX_ALTITUDE_KM: f64 = 40_000.0;
/// Highest target eccentricity: the apogee radius is then at most 199 perigee radii.
pub const MAX_ECCENTRICITY: f64 = 0.99;
/// Latest start time (s): one day after lift-off.
pub const MAX_START_TIME_S: f64 = 86_400.0;

/// Gravitational parameter range (m^3/s^2): the Moon (4.9e12) to Jupiter (1.27e17).
pub const MU_RANGE: (f64, f64) = (1e11, 1e18);
/// Planet radius range (m).
pub const RADIUS_RANGE: (f64, f64) = (1e5, 1e8);
/// Largest |rotation rate| (rad/s): Jupiter turns at 1.76e-4 rad/s.
pub const MAX_ROTATION_RAD_S: f64 = 1e-3;

/// Exponential atmosphere: surface density (kg/m^3), scale height (m), temperature (K).
pub const RHO0_RANGE: (f64, f64) = (0.0, 100.0);
pub const SCALE_HEIGHT_RANGE: (f64, f64) = (100.0, 1e6);
pub const TEMPERATURE_RANGE: (f64, f64) = (10.0, 5000.0);

/// Vehicle masses (kg): lift-off mass, a segment's propellant and jettison mass.
pub const MAX_MASS_KG: f64 = 1e7;
/// Reference area (m^2).
pub const MAX_REFERENCE_AREA_M2: f64 = 1000.0;
/// Vacuum thrust of one segment (N): a Saturn V first stage gives 3.5e7 N.
pub const MAX_THRUST_N: f64 = 1e8;
/// Mass flow of one segment (kg/s).
pub const MAX_MASS_FLOW_KG_S: f64 = 1e5;
/// Effective exhaust speed vacuum_thrust_n / mass_flow_kg_s (m/s): solid motors give
/// ~2500, hydrogen engines ~4500; the generic vehicle of Table 6.1 has 8375.
pub const EXHAUST_SPEED_RANGE: (f64, f64) = (1000.0, 12_000.0);
/// Full-throttle burn time of a segment given by `duration_s` (s).
pub const MAX_DURATION_S: f64 = 10_000.0;
/// Dynamic-pressure limit (Pa).
pub const MAX_DYNAMIC_PRESSURE_PA: f64 = 1e6;
/// Axial-acceleration limit (g).
pub const AXIAL_ACCEL_G_RANGE: (f64, f64) = (0.1, 20.0);
/// Mach clamp of the rational fits.
pub const MAX_MACH_CLAMP: f64 = 100.0;
/// Drag coefficient of the drag-only model.
pub const MAX_CD: f64 = 100.0;
/// Altitudes of the back-pressure and wind tables (m).
pub const TABLE_ALTITUDE_RANGE_M: (f64, f64) = (-1000.0, 1e6);
/// Wind speed components (m/s): jet streams reach ~100 m/s.
pub const MAX_WIND_MPS: f64 = 300.0;

/// Truth-model scale factors (thrust, mass flow, density, aerodynamic forces).
pub const TRUTH_SCALE_RANGE: (f64, f64) = (0.5, 2.0);
/// Guidance cycle (s).
pub const GUIDANCE_CYCLE_RANGE_S: (f64, f64) = (0.01, 60.0);
/// End-game threshold (s).
pub const MAX_ENDGAME_S: f64 = 60.0;
/// Node count of the atmospheric solvers (Table 6.6 uses 100).
pub const ENDO_NODES_RANGE: (usize, usize) = (3, 2000);
/// Iteration caps.
pub const MAX_ITERATIONS: usize = 10_000;
/// Highest junction speed of a `[guess]` (m/s).
pub const MAX_GUESS_SPEED_MPS: f64 = 20_000.0;

/// Loosest `vacuum.tolerance` (|S| of Eq. 5.86). Measured on Missions 1 and 2 (`ascent
/// plan missions/ch6-m1.toml --set vacuum.tolerance=T`): the plan's own insertion error
/// |dr| is 1e-6 m at 1e-10 (the default), 0.02 m at 1e-5, 0.9 m (Mission 2: 2 m) at 1e-4,
/// 32 m at 1e-3 and 2.6 km at 1e-2 (0.5: 43 km, 0.9: 124 km); m(tau_f) moves 4 g at 1e-4
/// and 0.25 kg at 1e-3. Up to 1e-4 a converged plan meets its target within a few metres,
/// far inside the truth check's open-loop gap (~0.7 km).
pub const MAX_VACUUM_TOLERANCE: f64 = 1e-4;
/// Loosest `endo.junction_tolerance` (delta of Sec. 5.1, nondimensional: units of the
/// Earth radius and the circular speed). Measured on Mission 3 with the q-limit off (FD;
/// `ascent plan missions/ch6-m3.toml --set endo.solver=fd --set endo.q_limit=false --set
/// endo.junction_tolerance=T`), against 1e-9: m(tau_f) within 7 g and the truth check's dr
/// within 1.5 m up to 1e-5; at 1e-4 +0.19 kg and 70 m, at 1e-2 -1.5 kg and 0.9 km, and at
/// 0.1 the open-loop flight of the plan hits the ground. (With the q-limit on, the
/// throttle fixed point closes the junction tighter than asked, to 1e-8, whatever delta.)
pub const MAX_JUNCTION_TOLERANCE: f64 = 1e-5;
/// Loosest `guidance.junction_tolerance`: the same delta for the in-flight re-plans, so
/// the same bound.
pub const MAX_GUIDANCE_JUNCTION_TOLERANCE: f64 = MAX_JUNCTION_TOLERANCE;
/// Loosest `truth.rel_tol` and `truth.abs_tol` of the Dormand-Prince integrator.
/// Measured with `ascent fly missions/ch6-m7.toml --set endo.solver=fd --set
/// truth.rel_tol=T`: m(tau_f) moves 3 g from 1e-10 to 1e-6 and 45 g at 1e-3 (the closed
/// loop keeps the insertion within 5e-7 m at every value). abs_tol has the same bound.
pub const MAX_TRUTH_TOLERANCE: f64 = 1e-6;
