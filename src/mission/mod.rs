//! Missions: what to fly and where to go, as validated domain types (SI units).
//!
//! Files are read in two steps (`raw` mirrors the TOML one to one, `validate` turns it
//! into these types); see `docs/mission-format.md` for the schema.

mod checks;
pub mod derived;
pub mod dispersions;
mod dispersions_validate;
mod guess;
mod input_error;
pub mod load;
pub mod overrides;
pub mod plausible;
pub mod raw;
mod robustness;
pub mod validate;
pub mod vehicle_file;
mod vehicle_parts;

pub use derived::{guidance_y_axis, inclination_reachable, launch_azimuth_deg};
pub use input_error::InputError;
pub use load::{load_guesses, load_mission, load_vehicle};

use crate::model::atmosphere::Atmosphere;
use crate::model::frames::AeroFrame;
use crate::model::planet::{LaunchSite, Planet};
use crate::model::vehicle::Vehicle;
use nalgebra::Vector3;
use serde::Serialize;
use std::path::PathBuf;

/// Terminal-constraint sets of Sec. 4.2.4 and the general element subsets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TargetKind {
    /// a*, e*, i*, flight-path angle 0 at perigee; free node (Eqs. 4.21-4.26).
    Four,
    /// r*, V*, flight-path angle 0, i*, Omega* (Eqs. 4.29-4.34).
    Five,
    /// Any subset of the orbital elements (`Target::elements`), transversality in the
    /// multiplier form of Eqs. 4.13-4.14.
    Elements,
}

/// An orbital element a target of kind `Elements` may fix.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OrbitElement {
    /// a* = r*/(1 - e*) from `insertion_altitude_km` and `eccentricity`.
    SemiMajorAxis,
    Eccentricity,
    Inclination,
    /// Omega* = `raan_deg`.
    Raan,
    /// omega* = `arg_perigee_deg`.
    ArgPerigee,
    /// Flight-path angle 0 at insertion.
    FlightPath,
}

/// The target orbit. Insertion is at perigee: r* = a*(1 - e*) (Eq. 4.16).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Target {
    pub kind: TargetKind,
    /// Insertion (perigee) radius minus R0 (km).
    pub insertion_altitude_km: f64,
    pub eccentricity: f64,
    pub inclination_deg: f64,
    /// Longitude of the ascending node in ECI (deg); required for `Five`.
    pub raan_deg: Option<f64>,
    /// Descending-node launch (Eq. 3.10) instead of ascending (Eq. 3.9).
    pub descending: bool,
    /// Argument of perigee (deg); kind `Elements` with `ArgPerigee` only.
    pub arg_perigee_deg: Option<f64>,
    /// The constrained elements of a kind `Elements` target (empty otherwise).
    pub elements: Vec<OrbitElement>,
}

/// A given state to start from (the vacuum-only cases of Sec. 6.2).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StartState {
    pub time_s: f64,
    pub position_m: Vector3<f64>,
    pub velocity_mps: Vector3<f64>,
    pub mass_kg: f64,
    /// Index into `vehicle.segments` of the segment burning at `time_s`.
    pub segment: usize,
    /// Propellant of that segment already burned (kg).
    pub segment_propellant_used_kg: f64,
}

/// Where the flight starts.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Start {
    /// On the pad at t = 0, at rest on the rotating Earth.
    Liftoff,
    State(StartState),
}

/// How the coast arc is propagated (Sec. 5.3.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CoastMethod {
    /// Exact Lagrange coefficients by universal variables.
    Universal,
    /// Truncated f and g series (Eq. 5.73) with this many terms.
    Series { terms: usize },
}

/// The reference radius behind the Schuler frequency omega of Eq. 4.2.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GravityReference {
    /// Each arc has its own r_bar: the time-averaged radius along that arc in the
    /// solution, found by re-solving until the radii settle (linear gravity, Eq. 4.2).
    PerArc,
    /// The default. The burns fly the inverse-square field along their own trajectory (a
    /// known forcing on top of linear gravity) on sub-arcs of at most 150 s, each with its
    /// own r_bar, and every arc's costate is that of the inverse-square field along the
    /// same trajectory (`vacuum::gravity`, `vacuum::costate_flow`; docs/model.md Sec. 10):
    /// the truth flight lands on the orbit and the plan is the inverse-square optimum.
    AlongPath,
    /// r_bar = mean of the radius at the start of the vacuum phase and the target radius.
    Mean,
    /// r_bar = this radius (m).
    Fixed { radius_m: f64 },
}

/// Options of the vacuum solver (AMS, Sec. 5.3).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VacuumOptions {
    /// Insert an optimal coast before the last (free) burn.
    pub coast: bool,
    pub coast_method: CoastMethod,
    pub gravity_reference: GravityReference,
    /// Milne (Boole) panels per burn arc for the thrust integrals (Eq. 5.71).
    pub milne_panels: usize,
    /// Convergence tolerance on the residual norm |S| (Eq. 5.86).
    pub tolerance: f64,
    pub max_iterations: usize,
}

/// Which atmospheric solver (Sec. 5.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EndoSolver {
    Fpi,
    Fd,
}

impl EndoSolver {
    /// The name in mission files, `--set endo.solver=...` and every output: `fd` or `fpi`.
    pub fn name(self) -> &'static str {
        match self {
            EndoSolver::Fd => "fd",
            EndoSolver::Fpi => "fpi",
        }
    }
}

/// FPI algorithm (Sec. 5.2.2): which loop is outer (the solver's
/// [`crate::endo::fpi::Algorithm`] is this type).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FpiAlgorithm {
    /// Outer loop on the states.
    F1,
    /// Outer loop on the costates.
    F2,
}

/// A relaxation of Sec. 5.2.4 for one of the FPI loops, as a mission file chooses it (the
/// solver's [`crate::endo::relax::Relaxation`] carries the parameters, e.g. the c of
/// Direct Proportion, that [`crate::junction::fpi_options`] fills in).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RelaxationChoice {
    /// The plain fixed-point iteration.
    None,
    /// Approach 1, Eq. 5.36.
    DirectProportion,
    /// Approach 2, Eqs. 5.41-5.50 (inner loops only).
    SpectralRadius,
    /// Approach 3, Eqs. 5.62-5.65 (inner loops only).
    MatrixNorm,
    /// Theta = (I - G)^{-1}, Newton on the nodal equation (inner loops only; not in the
    /// dissertation).
    FullMatrix,
}

/// Options of the atmospheric solver (Sec. 5.2) and the junction (Sec. 5.1).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EndoOptions {
    pub solver: EndoSolver,
    pub nodes: usize,
    /// Enforce the dynamic-pressure throttle law inside the plan.
    pub q_limit: bool,
    pub algorithm: FpiAlgorithm,
    pub inner_relaxation: RelaxationChoice,
    pub outer_relaxation: RelaxationChoice,
    /// The project's FPI accelerations (stored nodal Jacobians, inexact inner loops and
    /// junction solves, outer Anderson mixing, full-matrix nodal fallback); false runs the
    /// dissertation's FPI of Sec. 5.2.5 ([`crate::junction::fpi_options`]).
    pub fpi_acceleration: bool,
    /// eps of Eq. 5.1, (0, 1].
    pub junction_relaxation: f64,
    /// delta of Sec. 5.1 step 4 (nondimensional).
    pub junction_tolerance: f64,
    /// Anderson depth accelerating Eq. 5.1 (0 = plain).
    pub junction_anderson_depth: usize,
    /// Where an atmospheric solve fails, retry it by continuation in the aerodynamic
    /// forces from 0 to 1 ([`crate::junction::homotopy`]).
    pub aero_continuation: bool,
    /// Vertical rise (s) after lift-off: the body axis is the pad's vertical, fixed in
    /// ECI, before guidance steers (a project choice, docs/model.md). Default 10 s; 0 gives the
    /// unconstrained optimum, which pitches over on the pad and skims the ground.
    pub vertical_rise_s: f64,
    /// Where a lift-off plan's vacuum arcs start ([`JunctionState`]).
    pub junction_state: JunctionState,
}

/// Where the vacuum arcs of a lift-off plan start (`endo.junction_state`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum JunctionState {
    /// From the state the plan's atmospheric steering reaches in the truth flight, the
    /// vacuum arcs re-solved there (`app::anchor`; the default).
    Flown,
    /// From the atmospheric grid's x(tau_1), the junction iteration's own (Sec. 5.1).
    Grid,
}

/// Initial guess of Sec. 7.3: a vacuum solution from lift-off to (r1, v1, gamma1, i).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JunctionGuess {
    pub r1_km: f64,
    pub v1_mps: f64,
    pub gamma1_deg: f64,
    pub inclination_deg: f64,
}

/// One initial guess of a cold-start robustness matrix (`[[robustness.guesses]]`,
/// Sec. 7.3, Tables 7.2-7.4; run by `ascent robustness`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustnessGuess {
    /// The guess's number in its table ("Initial Guess 5" is 5); unique in the list.
    pub id: u32,
    pub guess: JunctionGuess,
    /// The solvers the source table reports converging from this guess (it reports the
    /// others failing); `None` when the file gives no `table_works`. For comparison only.
    pub table_works: Option<Vec<EndoSolver>>,
}

/// Wind relative to the rotating Earth: altitude -> east and north speed, linearly
/// interpolated, held constant beyond the table ends.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindProfile {
    pub altitude_m: Vec<f64>,
    pub east_mps: Vec<f64>,
    pub north_mps: Vec<f64>,
}

impl WindProfile {
    /// (east, north) wind (m/s) at an altitude.
    pub fn at(&self, altitude_m: f64) -> (f64, f64) {
        let h = &self.altitude_m;
        if h.is_empty() {
            return (0.0, 0.0);
        }
        if altitude_m <= h[0] {
            return (self.east_mps[0], self.north_mps[0]);
        }
        let n = h.len();
        if altitude_m >= h[n - 1] {
            return (self.east_mps[n - 1], self.north_mps[n - 1]);
        }
        let k = h.partition_point(|&x| x <= altitude_m) - 1;
        let w = (altitude_m - h[k]) / (h[k + 1] - h[k]);
        (
            self.east_mps[k] + w * (self.east_mps[k + 1] - self.east_mps[k]),
            self.north_mps[k] + w * (self.north_mps[k + 1] - self.north_mps[k]),
        )
    }
}

/// A multiplicative density factor against altitude (the truth density is the model's
/// times the factor), linearly interpolated, held constant beyond the table ends.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DensityFactorProfile {
    pub altitude_m: Vec<f64>,
    pub factor: Vec<f64>,
}

impl DensityFactorProfile {
    /// (factor, d factor / d altitude (1/m)) at an altitude; the slope is 0 beyond the
    /// table ends and that of the right-hand interval on a node.
    pub fn at(&self, altitude_m: f64) -> (f64, f64) {
        let h = &self.altitude_m;
        let n = h.len();
        if n == 0 {
            return (1.0, 0.0);
        }
        if altitude_m <= h[0] {
            return (self.factor[0], 0.0);
        }
        if altitude_m >= h[n - 1] {
            return (self.factor[n - 1], 0.0);
        }
        let k = h.partition_point(|&x| x <= altitude_m) - 1;
        let slope = (self.factor[k + 1] - self.factor[k]) / (h[k + 1] - h[k]);
        (self.factor[k] + slope * (altitude_m - h[k]), slope)
    }
}

/// How close to the target an insertion must land to count as reaching the orbit
/// (`[guidance.insertion_tolerance]` for `fly`, `[truth.check_tolerance]` for the open-loop
/// truth check of `plan`). Each bound applies to the absolute error; which errors are
/// checked depends on the target (docs/mission-format.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct InsertionTolerance {
    pub radius_m: f64,
    pub speed_mps: f64,
    pub flight_path_deg: f64,
    pub inclination_deg: f64,
    pub eccentricity: f64,
    pub raan_deg: f64,
    pub semi_major_axis_m: f64,
    pub arg_perigee_deg: f64,
}

/// How the truth model differs from the planner's (off-nominal flights) and how
/// tightly it is integrated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TruthOptions {
    pub thrust_scale: f64,
    pub mass_flow_scale: f64,
    pub density_scale: f64,
    pub aero_scale: f64,
    /// C_A times this (on top of `aero_scale`).
    pub axial_scale: f64,
    /// C_N and the side force C_Y times this (on top of `aero_scale`).
    pub normal_scale: f64,
    /// Density times this altitude profile (on top of `density_scale`); None = 1.
    pub density_factor: Option<DensityFactorProfile>,
    pub wind: Option<WindProfile>,
    /// Tolerance of the open-loop truth check of `ascent plan`.
    pub check_tolerance: InsertionTolerance,
    /// Relative and absolute tolerance of the Dormand-Prince integrator.
    pub rel_tol: f64,
    pub abs_tol: f64,
}

impl TruthOptions {
    /// The same options on the nominal vehicle and air: every scale 1, no density profile,
    /// no wind; the check tolerance and the integrator's tolerances kept. What the planner's
    /// own flights (the throttle law) fly.
    pub fn nominal(&self) -> Self {
        Self::nominal_with(self.check_tolerance, self.rel_tol, self.abs_tol)
    }

    /// Nominal options with this check tolerance and these integrator tolerances.
    pub fn nominal_with(check_tolerance: InsertionTolerance, rel_tol: f64, abs_tol: f64) -> Self {
        Self {
            thrust_scale: 1.0,
            mass_flow_scale: 1.0,
            density_scale: 1.0,
            aero_scale: 1.0,
            axial_scale: 1.0,
            normal_scale: 1.0,
            density_factor: None,
            wind: None,
            check_tolerance,
            rel_tol,
            abs_tol,
        }
    }
}

/// How the final burn of a closed-loop flight is cut off (`[guidance] cutoff`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CutoffRule {
    /// When the orbital energy V^2/2 - mu/r reaches the target's -mu/(2 a*), located
    /// exactly; targets that do not fix a* fall back to `Time`.
    Energy,
    /// At the final time of the newest plan.
    Time,
}

/// How the atmospheric (first) stage is guided in a closed-loop flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FirstStageGuidance {
    /// Planned once at lift-off (atmospheric solver + AMS + junction) and flown open loop
    /// to tau_1; the vacuum solver re-plans from then on.
    OpenLoop,
    /// Re-planned every cycle from the current state (atmospheric solver + AMS + junction
    /// on [t, tau_1], Sec. 6.3), until the last cycle at least
    /// `crate::fly::HANDOVER_S` before the planned tau_1; the vacuum solver after tau_1.
    ClosedLoop,
}

/// Closed-loop guidance settings (`[guidance]`).
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct GuidanceOptions {
    /// Re-planning cycle (s).
    pub cycle_s: f64,
    /// Re-planning stops at the first cycle whose planned time to go is at most this
    /// (s); the last plan is flown to cut-off.
    pub endgame_s: f64,
    /// Junction tolerance delta (Eq. 5.1, nondimensional) of the in-flight first-stage
    /// re-plans; the plan on the pad uses `endo.junction_tolerance`.
    pub junction_tolerance: f64,
    pub cutoff: CutoffRule,
    pub first_stage: FirstStageGuidance,
    /// When a flight counts as having reached the orbit.
    pub insertion_tolerance: InsertionTolerance,
}

/// A validated mission.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mission {
    pub name: String,
    /// The mission file it was read from.
    pub file: PathBuf,
    pub vehicle: Vehicle,
    pub planet: Planet,
    pub site: LaunchSite,
    pub atmosphere: Atmosphere,
    pub target: Target,
    pub start: Start,
    pub vacuum: VacuumOptions,
    pub endo: EndoOptions,
    pub guess: Option<JunctionGuess>,
    /// The initial guesses of `ascent robustness` (`[[robustness.guesses]]`; empty if none).
    pub robustness: Vec<RobustnessGuess>,
    pub truth: TruthOptions,
    /// Closed-loop guidance (`[guidance]`, `ascent fly`).
    pub guidance: GuidanceOptions,
    /// Convention for alpha and 1_n (`[model] aero_frame`), used by the planner and the
    /// truth model alike; see [`crate::model::frames`] ("aero").
    pub aero_frame: AeroFrame,
    /// The atmosphere the planner's atmospheric model uses (`[model] planner_atmosphere`):
    /// [`Atmosphere::smoothed`] of `atmosphere` by default ("smooth"), or `atmosphere`
    /// itself ("exact"). The truth model always flies `atmosphere`.
    pub planner_atmosphere: Atmosphere,
    /// The lift-off epoch (`epoch_utc`, `ut1_minus_utc_s`): the UTC instant of t = 0, which
    /// places the trajectory in calendar time and in the inertial frames of other tools
    /// (`ascent export`); None when the mission gives none.
    pub epoch: Option<crate::model::frames::epoch::LiftoffEpoch>,
    /// The dispersions of `ascent montecarlo` (`[dispersions]`; empty if none).
    pub dispersions: crate::mission::dispersions::Dispersions,
}
