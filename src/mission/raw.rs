//! Step one of reading a mission: serde structures that mirror the vehicle and mission
//! files one to one (`deny_unknown_fields`, every key named as in the file, units in the
//! key names). Nothing here is checked beyond its TOML type; [`super::validate`] and
//! [`super::vehicle_file`] turn these into the domain types. Schema: `docs/mission-format.md`.

use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt;

// ----------------------------------------------------------------------------- vehicle

/// A vehicle file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawVehicle {
    pub name: String,
    /// Required with `[[segments]]`; derived (and rejected) with `[[parts]]`.
    pub liftoff_mass_kg: Option<f64>,
    pub reference_area_m2: f64,
    #[serde(default)]
    pub limits: RawLimits,
    /// Exactly one of `segments` and `parts`.
    pub segments: Option<Vec<RawSegment>>,
    pub parts: Option<Vec<RawPart>>,
    pub aero: RawAero,
}

/// One `[[parts]]` entry: a booster set, a stage, a payload or a fairing.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPart {
    pub name: String,
    /// Identical units that burn and drop together (default 1).
    pub count: Option<u32>,
    /// Per unit.
    pub dry_mass_kg: f64,
    /// Per unit (default 0).
    pub propellant_kg: Option<f64>,
    /// Full-throttle burn time; sets the mass flow instead of the engines' isp_s or
    /// mass_flow_kg_s.
    pub burn_time_s: Option<f64>,
    /// Per unit.
    pub engines: Option<Vec<RawEngine>>,
    pub ignite: Option<RawEvent>,
    pub drop: Option<RawEvent>,
    pub burn: Option<RawBurn>,
    pub atmospheric: Option<bool>,
}

/// One `[[parts.engines]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEngine {
    pub count: Option<u32>,
    pub vacuum_thrust_n: f64,
    pub isp_s: Option<f64>,
    pub mass_flow_kg_s: Option<f64>,
    pub back_pressure: Option<RawBackPressure>,
}

/// `ignite` / `drop`: a word (`"liftoff"`, `"burnout"`, `"never"`) or a table
/// (`{ time_s = ... }`, `{ after = "part" }`: at that part's burnout; for the drop of a part
/// without propellant also `{ altitude_m = ... }` or `{ dynamic_pressure_pa = ... }`).
#[derive(Debug, Clone)]
pub enum RawEvent {
    Word(String),
    At(RawEventAt),
}

/// A word, or the table read key by key (so that a bad key or value inside it is named,
/// not reported as "no variant matched").
impl<'de> Deserialize<'de> for RawEvent {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct EventVisitor;
        impl<'de> Visitor<'de> for EventVisitor {
            type Value = RawEvent;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "\"liftoff\", \"burnout\", \"never\" or a table such as { time_s = ... }",
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawEvent, E> {
                Ok(RawEvent::Word(v.to_string()))
            }
            fn visit_map<M: MapAccess<'de>>(self, map: M) -> Result<RawEvent, M::Error> {
                RawEventAt::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(RawEvent::At)
            }
        }
        d.deserialize_any(EventVisitor)
    }
}

/// The table form of [`RawEvent`].
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEventAt {
    pub time_s: Option<f64>,
    pub after: Option<String>,
    pub altitude_m: Option<f64>,
    pub dynamic_pressure_pa: Option<f64>,
}

/// `epoch_utc`: a string, or a TOML date-time written without quotes.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum RawEpoch {
    Text(String),
    Toml(toml::value::Datetime),
}

impl RawEpoch {
    /// The text to parse (a TOML date-time as TOML writes it).
    pub fn text(&self) -> String {
        match self {
            Self::Text(s) => s.clone(),
            Self::Toml(d) => d.to_string(),
        }
    }
}

/// `[limits]`: throttle settings and path-constraint limits.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLimits {
    pub nominal_throttle: Option<f64>,
    pub min_throttle: Option<f64>,
    pub max_dynamic_pressure_pa: Option<f64>,
    /// In standard gravities (g_std = 9.80665 m/s^2).
    pub max_axial_accel_g: Option<f64>,
}

/// `burn = "depletion" | "free"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawBurn {
    Depletion,
    Free,
}

/// One `[[segments]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSegment {
    pub name: String,
    pub vacuum_thrust_n: f64,
    pub mass_flow_kg_s: f64,
    /// Exactly one of `propellant_kg` and `duration_s` (full-throttle burn time).
    pub propellant_kg: Option<f64>,
    pub duration_s: Option<f64>,
    pub jettison_kg: Option<f64>,
    pub burn: Option<RawBurn>,
    pub atmospheric: bool,
    pub back_pressure: Option<RawBackPressure>,
}

/// `back_pressure = { altitude_m = [...], delta_thrust_n = [...] }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBackPressure {
    pub altitude_m: Vec<f64>,
    pub delta_thrust_n: Vec<f64>,
}

/// `model = "rational" | "drag_only"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawAeroModel {
    Rational,
    DragOnly,
    Table,
}

/// `[aero]`: the keys of both models; the validation pass checks which belong.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAero {
    pub model: RawAeroModel,
    pub mach_clamp: Option<f64>,
    pub ca0: Option<RawFit>,
    pub ca1: Option<RawFit>,
    pub ca2: Option<RawFit>,
    pub cn0: Option<RawFit>,
    pub cn1: Option<RawFit>,
    pub cn2: Option<RawFit>,
    pub cd: Option<f64>,
    /// `model = "table"`: the CSV file, relative to the vehicle file.
    pub table_csv: Option<String>,
}

/// `[aero.ca0]` etc.: one rational fit in Mach number (Eqs. 8.43-8.48).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFit {
    pub num_powers: Vec<u32>,
    pub num: Vec<f64>,
    pub den_powers: Vec<u32>,
    pub den: Vec<f64>,
}

// ----------------------------------------------------------------------------- mission

/// A mission file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMission {
    pub name: String,
    /// Path of the vehicle file, relative to the mission file.
    pub vehicle: String,
    /// Lift-off epoch (t = 0), ISO 8601 UTC, e.g. `2026-06-01T12:00:00Z`, quoted or as a
    /// TOML date-time.
    pub epoch_utc: Option<RawEpoch>,
    /// UT1 - UTC at the epoch (s).
    pub ut1_minus_utc_s: Option<f64>,
    #[serde(default)]
    pub planet: RawPlanet,
    #[serde(default)]
    pub site: RawSite,
    #[serde(default)]
    pub atmosphere: RawAtmosphere,
    pub target: RawTarget,
    pub start: Option<RawStart>,
    /// Per-segment propellant loads (kg) by segment name, replacing the vehicle's.
    #[serde(default)]
    pub propellant_kg: BTreeMap<String, f64>,
    #[serde(default)]
    pub vacuum: RawVacuum,
    #[serde(default)]
    pub endo: RawEndo,
    pub guess: Option<RawGuess>,
    #[serde(default)]
    pub robustness: RawRobustness,
    #[serde(default)]
    pub truth: RawTruth,
    #[serde(default)]
    pub guidance: RawGuidance,
    #[serde(default)]
    pub model: RawModel,
    #[serde(default)]
    pub dispersions: super::dispersions_validate::RawDispersions,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPlanet {
    pub mu_m3_s2: Option<f64>,
    pub radius_m: Option<f64>,
    pub rotation_rad_s: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSite {
    pub latitude_deg: Option<f64>,
    pub longitude_deg: Option<f64>,
}

/// `model = "us76" | "exponential"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawAtmosphereModel {
    #[default]
    Us76,
    Exponential,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAtmosphere {
    #[serde(default)]
    pub model: RawAtmosphereModel,
    pub rho0_kg_m3: Option<f64>,
    pub scale_height_m: Option<f64>,
    pub temperature_k: Option<f64>,
}

/// `kind = "four" | "five" | "elements"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawTargetKind {
    Four,
    Five,
    Elements,
}

/// An element name in `target.elements`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawElement {
    A,
    E,
    I,
    Raan,
    Argp,
    Fpa,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTarget {
    pub kind: RawTargetKind,
    pub insertion_altitude_km: f64,
    pub eccentricity: f64,
    pub inclination_deg: f64,
    pub raan_deg: Option<f64>,
    #[serde(default)]
    pub descending: bool,
    pub arg_perigee_deg: Option<f64>,
    pub elements: Option<Vec<RawElement>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStart {
    pub time_s: f64,
    /// Exactly 3 numbers (checked by the validation pass, which names the entry).
    pub position_m: Vec<f64>,
    pub velocity_mps: Vec<f64>,
    pub mass_kg: f64,
    pub segment: String,
    pub propellant_used_kg: Option<f64>,
}

/// `coast_method = "universal" | "series"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawCoastMethod {
    #[default]
    Universal,
    Series,
}

/// `gravity_reference = "per_arc"`, `"along_path"`, `"mean"` or `{ radius_km = ... }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RawGravityReference {
    PerArc,
    AlongPath,
    Mean,
    Fixed { radius_km: f64 },
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawVacuum {
    pub coast: Option<bool>,
    pub coast_method: Option<RawCoastMethod>,
    pub series_terms: Option<usize>,
    pub gravity_reference: Option<RawGravityReference>,
    pub milne_panels: Option<usize>,
    pub tolerance: Option<f64>,
    pub max_iterations: Option<usize>,
}

/// `solver = "fpi" | "fd"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawEndoSolver {
    #[default]
    Fpi,
    Fd,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEndo {
    pub solver: Option<RawEndoSolver>,
    pub nodes: Option<usize>,
    pub q_limit: Option<bool>,
    pub algorithm: Option<RawFpiAlgorithm>,
    pub inner_relaxation: Option<RawRelaxation>,
    pub outer_relaxation: Option<RawRelaxation>,
    pub fpi_acceleration: Option<bool>,
    pub junction_relaxation: Option<f64>,
    pub junction_tolerance: Option<f64>,
    pub junction_anderson_depth: Option<usize>,
    pub aero_continuation: Option<bool>,
    pub vertical_rise_s: Option<f64>,
    pub junction_state: Option<RawJunctionState>,
}

/// `junction_state = "flown" | "grid"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawJunctionState {
    Flown,
    Grid,
}

/// `algorithm = "f1" | "f2"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawFpiAlgorithm {
    F1,
    F2,
}

/// `"none" | "direct_proportion" | "spectral_radius" | "matrix_norm"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawRelaxation {
    None,
    DirectProportion,
    SpectralRadius,
    MatrixNorm,
    FullMatrix,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGuess {
    pub r1_km: f64,
    pub v1_mps: f64,
    pub gamma1_deg: f64,
    pub inclination_deg: f64,
}

/// `[robustness]`: the initial guesses of `ascent robustness`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRobustness {
    #[serde(default)]
    pub guesses: Vec<RawRobustnessGuess>,
}

/// One `[[robustness.guesses]]` entry: a `[guess]` with its table number and the solvers
/// the table reports converging.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRobustnessGuess {
    pub id: u32,
    pub r1_km: f64,
    pub v1_mps: f64,
    pub gamma1_deg: f64,
    pub inclination_deg: f64,
    pub table_works: Option<Vec<RawEndoSolver>>,
}

/// A file read by `ascent robustness --guesses FILE`: its `[robustness]` table (other
/// top-level keys are ignored, so a mission file serves).
#[derive(Debug, Clone, Deserialize)]
pub struct RawGuessFile {
    pub robustness: RawRobustness,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWind {
    pub altitude_m: Vec<f64>,
    pub east_mps: Vec<f64>,
    pub north_mps: Vec<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTruth {
    pub thrust_scale: Option<f64>,
    pub mass_flow_scale: Option<f64>,
    pub density_scale: Option<f64>,
    pub aero_scale: Option<f64>,
    pub axial_scale: Option<f64>,
    pub normal_scale: Option<f64>,
    pub rel_tol: Option<f64>,
    pub abs_tol: Option<f64>,
    pub wind: Option<RawWind>,
    pub density_factor: Option<RawDensityFactor>,
    pub check_tolerance: Option<RawTolerance>,
}

/// `[truth.density_factor]`: density factor against altitude.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDensityFactor {
    pub altitude_m: Vec<f64>,
    pub factor: Vec<f64>,
}

/// `[guidance.insertion_tolerance]` and `[truth.check_tolerance]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTolerance {
    pub radius_m: Option<f64>,
    pub speed_mps: Option<f64>,
    pub flight_path_deg: Option<f64>,
    pub inclination_deg: Option<f64>,
    pub eccentricity: Option<f64>,
    pub raan_deg: Option<f64>,
    pub semi_major_axis_m: Option<f64>,
    pub arg_perigee_deg: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGuidance {
    pub cycle_s: Option<f64>,
    pub endgame_s: Option<f64>,
    pub junction_tolerance: Option<f64>,
    pub cutoff: Option<RawCutoff>,
    pub first_stage: Option<RawFirstStage>,
    pub insertion_tolerance: Option<RawTolerance>,
}

/// `cutoff = "energy" | "time"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawCutoff {
    Energy,
    Time,
}

/// `first_stage = "closed_loop" | "open_loop"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawFirstStage {
    ClosedLoop,
    OpenLoop,
}

/// `aero_frame = "heads_up" | "zero_sideslip"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawAeroFrame {
    HeadsUp,
    ZeroSideslip,
}

/// `[model]`: physical-model choices shared by the planner and the truth model.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawModel {
    pub aero_frame: Option<RawAeroFrame>,
    pub planner_atmosphere: Option<RawPlannerAtmosphere>,
}

/// `planner_atmosphere = "smooth" | "exact"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawPlannerAtmosphere {
    Smooth,
    Exact,
}

impl<'de> Deserialize<'de> for RawGravityReference {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct GravityVisitor;
        const EXPECTED: &str =
            "\"per_arc\", \"along_path\", \"mean\" or a table { radius_km = <radius in km> }";
        impl<'de> Visitor<'de> for GravityVisitor {
            type Value = RawGravityReference;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(EXPECTED)
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                if v == "mean" {
                    Ok(RawGravityReference::Mean)
                } else if v == "per_arc" {
                    Ok(RawGravityReference::PerArc)
                } else if v == "along_path" {
                    Ok(RawGravityReference::AlongPath)
                } else {
                    Err(E::invalid_value(de::Unexpected::Str(v), &self))
                }
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut radius_km = None;
                while let Some(key) = map.next_key::<String>()? {
                    if key == "radius_km" {
                        radius_km = Some(map.next_value::<f64>()?);
                    } else {
                        return Err(de::Error::unknown_field(&key, &["radius_km"]));
                    }
                }
                radius_km
                    .map(|radius_km| RawGravityReference::Fixed { radius_km })
                    .ok_or_else(|| de::Error::missing_field("radius_km"))
            }
        }
        deserializer.deserialize_any(GravityVisitor)
    }
}
