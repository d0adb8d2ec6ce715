//! Step two for a mission file: check a [`RawMission`] against its (validated) vehicle
//! and build the domain [`Mission`]. Every default is named here and documented in
//! `docs/mission-format.md`.

use super::checks::{
    above_upto, closed, column_within, count, issue, join, num, positive, table, tolerance, vector,
    Checked,
};
use super::guess::{reachable_inclination, validate_guess};
use super::plausible::*;
use super::raw::*;
use super::vehicle_file::mass_budget;
use super::*;
use crate::model::frames::epoch::{LiftoffEpoch, MAX_UT1_MINUS_UTC_S};
use crate::model::frames::AeroFrame;
use crate::model::planet::{LaunchSite, Planet};
use std::path::Path;

/// Lowest insertion altitude accepted (km): below it the "vacuum" arc is not one.
pub const MIN_INSERTION_ALTITUDE_KM: f64 = 80.0;
/// Default number of f and g series terms (Eq. 5.73) when `coast_method = "series"`.
pub const DEFAULT_SERIES_TERMS: usize = 8;
/// Default Milne (Boole) panels per burn arc (Eq. 5.71).
pub const DEFAULT_MILNE_PANELS: usize = 4;
/// Default AMS convergence tolerance on |S| (Eq. 5.86).
pub const DEFAULT_VACUUM_TOLERANCE: f64 = 1e-10;
pub const DEFAULT_VACUUM_MAX_ITERATIONS: usize = 50;
/// Default node count of the atmospheric solvers (Table 6.6 uses 100).
pub const DEFAULT_ENDO_NODES: usize = 100;
pub const DEFAULT_REL_TOL: f64 = 1e-10;
pub const DEFAULT_ABS_TOL: f64 = 1e-12;
/// Default guidance cycle (Sec. 6.3: "in 1 HZ cycle").
pub const DEFAULT_GUIDANCE_CYCLE_S: f64 = 1.0;

/// Default end-game threshold (s): see `crate::fly` ("End game").
pub const DEFAULT_GUIDANCE_ENDGAME_S: f64 = 2.0;
/// Junction tolerance of the in-flight re-plans: 1e-7 of the Earth radius and of the
/// circular speed (0.6 m, 0.8 mm/s at tau_1), far inside the plan's own discretisation
/// error; each cycle re-plans from the flown state, so the error does not build up.
/// Measured on Mission 7 (FD): 501 junction iterations over the 162 first-stage cycles
/// against 763 at 1e-9, the same m(tau_f) to 1 g and insertion errors to 1e-8 m.
pub const DEFAULT_GUIDANCE_JUNCTION_TOLERANCE: f64 = 1e-7;

/// Default `[guidance.insertion_tolerance]`: the precision issue 5 asks of a closed-loop
/// insertion after Table 6.12 (|dr| < 10 m, |dV| < 0.5 m/s, |dgamma| < 0.01 deg,
/// |di| < 1e-3 deg, |de| < 1e-4; Omega as i). The nominal flights of ch6-m1..m8 land
/// within 1e-5 m and 1e-8 m/s of the target (tests/regress_closed_loop.rs, README
/// "Closed-loop guidance"), and the off-nominal ones of tests/fly_closed_loop.rs within
/// 0.06 m; a flight that runs dry misses by kilometres. a* (elements targets): 1 km, the
/// change of a a 0.5 m/s speed error makes in low orbit (2 a^2 V dV / mu); omega: 0.1 deg.
pub const DEFAULT_INSERTION_TOLERANCE: InsertionTolerance = InsertionTolerance {
    radius_m: 10.0,
    speed_mps: 0.5,
    flight_path_deg: 0.01,
    inclination_deg: 1e-3,
    eccentricity: 1e-4,
    raan_deg: 1e-3,
    semi_major_axis_m: 1000.0,
    arg_perigee_deg: 0.1,
};

/// Default `[truth.check_tolerance]` of the open-loop truth check of `plan`: the plan's
/// linear-gravity arcs flown in inverse-square gravity without re-planning (README
/// "Truth check"). About twice the worst of the shipped missions ch6-m1..m8, ch7-m1..m3
/// and of ch6-m1/m2 at 185.2-550.4 km: |dr| 2.64 km, |dV| 1.95 m/s, |dgamma| 0.0054 deg,
/// |di| 5.4e-4 deg, |de| 1.3e-4, |dOmega| 3.8e-4 deg (ch6-m1 at 550.4 km the largest).
pub const DEFAULT_CHECK_TOLERANCE: InsertionTolerance = InsertionTolerance {
    radius_m: 5000.0,
    speed_mps: 5.0,
    flight_path_deg: 0.05,
    inclination_deg: 0.01,
    eccentricity: 1e-3,
    raan_deg: 0.01,
    semi_major_axis_m: 10_000.0,
    arg_perigee_deg: 1.0,
};

/// A tolerance table: each key > 0, defaults from `default`.
fn validate_tolerance(
    prefix: &str,
    raw: &Option<RawTolerance>,
    default: &InsertionTolerance,
) -> Checked<InsertionTolerance> {
    let r = raw.clone().unwrap_or_default();
    let p = |key: &str, v: Option<f64>, d: f64, unit: &str| {
        positive(&join(prefix, key), v.unwrap_or(d), unit)
    };
    Ok(InsertionTolerance {
        radius_m: p("radius_m", r.radius_m, default.radius_m, "m")?,
        speed_mps: p("speed_mps", r.speed_mps, default.speed_mps, "m/s")?,
        flight_path_deg: p(
            "flight_path_deg",
            r.flight_path_deg,
            default.flight_path_deg,
            "deg",
        )?,
        inclination_deg: p(
            "inclination_deg",
            r.inclination_deg,
            default.inclination_deg,
            "deg",
        )?,
        eccentricity: p("eccentricity", r.eccentricity, default.eccentricity, "")?,
        raan_deg: p("raan_deg", r.raan_deg, default.raan_deg, "deg")?,
        semi_major_axis_m: p(
            "semi_major_axis_m",
            r.semi_major_axis_m,
            default.semi_major_axis_m,
            "m",
        )?,
        arg_perigee_deg: p(
            "arg_perigee_deg",
            r.arg_perigee_deg,
            default.arg_perigee_deg,
            "deg",
        )?,
    })
}

/// Check a raw mission against its vehicle and build the domain type.
pub(crate) fn validate_mission(
    raw: &RawMission,
    mut vehicle: Vehicle,
    file: &Path,
) -> Checked<Mission> {
    if raw.name.trim().is_empty() {
        return Err(issue("name", "expected a non-empty mission name"));
    }
    let planet = validate_planet(&raw.planet)?;
    let site = validate_site(&raw.site)?;
    let atmosphere = validate_atmosphere(&raw.atmosphere)?;
    let target = validate_target(&raw.target, &site)?;
    apply_propellant(&raw.propellant_kg, &mut vehicle)?;
    let start = match &raw.start {
        Some(s) => Start::State(validate_start(s, &vehicle, &planet)?),
        None => Start::Liftoff,
    };
    let guess = match &raw.guess {
        Some(g) => Some(validate_guess("guess", g, &site, &start, &vehicle)?),
        None => None,
    };
    let robustness =
        super::robustness::validate_robustness(&raw.robustness, &site, &start, &vehicle)?;
    let vacuum = validate_vacuum(&raw.vacuum, &planet)?;
    let epoch = validate_epoch(raw)?;
    let dispersions =
        super::dispersions_validate::validate_dispersions(&raw.dispersions, &vehicle, &start)?;
    Ok(Mission {
        name: raw.name.clone(),
        file: file.to_path_buf(),
        vehicle,
        planet,
        site,
        atmosphere,
        target,
        start,
        vacuum,
        endo: validate_endo(&raw.endo)?,
        guess,
        robustness,
        truth: validate_truth(&raw.truth)?,
        guidance: validate_guidance(&raw.guidance)?,
        aero_frame: match raw.model.aero_frame {
            None | Some(RawAeroFrame::HeadsUp) => AeroFrame::HeadsUp,
            Some(RawAeroFrame::ZeroSideslip) => AeroFrame::ZeroSideslip,
        },
        planner_atmosphere: match raw.model.planner_atmosphere {
            None | Some(RawPlannerAtmosphere::Smooth) => atmosphere.smoothed(),
            Some(RawPlannerAtmosphere::Exact) => atmosphere,
        },
        epoch,
        dispersions,
    })
}

/// `epoch_utc` (ISO 8601 UTC) and `ut1_minus_utc_s` (only with an epoch).
fn validate_epoch(raw: &RawMission) -> Checked<Option<LiftoffEpoch>> {
    match (&raw.epoch_utc, raw.ut1_minus_utc_s) {
        (None, None) => Ok(None),
        (None, Some(_)) => Err(issue(
            "ut1_minus_utc_s",
            "UT1 - UTC is only used with a lift-off epoch: give epoch_utc too",
        )),
        (Some(text), dut1) => {
            let dut1 = dut1.unwrap_or(0.0);
            if !(dut1.is_finite() && dut1.abs() <= MAX_UT1_MINUS_UTC_S) {
                return Err(issue(
                    "ut1_minus_utc_s",
                    format!(
                        "expected UT1 - UTC in [-{MAX_UT1_MINUS_UTC_S}, {MAX_UT1_MINUS_UTC_S}] s, got {dut1}"
                    ),
                ));
            }
            LiftoffEpoch::parse(&text.text(), dut1)
                .map(Some)
                .map_err(|m| issue("epoch_utc", m))
        }
    }
}

fn validate_planet(raw: &RawPlanet) -> Checked<Planet> {
    let d = Planet::default();
    Ok(Planet {
        mu_m3_s2: closed(
            "planet.mu_m3_s2",
            raw.mu_m3_s2.unwrap_or(d.mu_m3_s2),
            MU_RANGE.0,
            MU_RANGE.1,
            "m^3/s^2",
        )?,
        radius_m: closed(
            "planet.radius_m",
            raw.radius_m.unwrap_or(d.radius_m),
            RADIUS_RANGE.0,
            RADIUS_RANGE.1,
            "m",
        )?,
        rotation_rad_s: closed(
            "planet.rotation_rad_s",
            raw.rotation_rad_s.unwrap_or(d.rotation_rad_s),
            -MAX_ROTATION_RAD_S,
            MAX_ROTATION_RAD_S,
            "rad/s",
        )?,
    })
}

fn validate_site(raw: &RawSite) -> Checked<LaunchSite> {
    let d = LaunchSite::default();
    let latitude_deg = raw.latitude_deg.unwrap_or(d.latitude_deg);
    if !(latitude_deg.is_finite() && latitude_deg.abs() < 90.0) {
        return Err(issue(
            "site.latitude_deg",
            format!(
                "expected a latitude in (-90, 90) deg, got {}",
                num(latitude_deg)
            ),
        ));
    }
    let longitude_deg = closed(
        "site.longitude_deg",
        raw.longitude_deg.unwrap_or(d.longitude_deg),
        -180.0,
        180.0,
        "deg",
    )?;
    Ok(LaunchSite {
        latitude_deg,
        longitude_deg,
    })
}

fn validate_atmosphere(raw: &RawAtmosphere) -> Checked<Atmosphere> {
    let keys = [
        ("rho0_kg_m3", raw.rho0_kg_m3, "kg/m^3", RHO0_RANGE),
        (
            "scale_height_m",
            raw.scale_height_m,
            "m",
            SCALE_HEIGHT_RANGE,
        ),
        ("temperature_k", raw.temperature_k, "K", TEMPERATURE_RANGE),
    ];
    match raw.model {
        RawAtmosphereModel::Us76 => {
            if let Some((key, ..)) = keys.iter().find(|(_, v, ..)| v.is_some()) {
                return Err(issue(
                    format!("atmosphere.{key}"),
                    format!("{key} belongs to model = \"exponential\", not \"us76\""),
                ));
            }
            Ok(Atmosphere::Us76)
        }
        RawAtmosphereModel::Exponential => {
            let mut v = [0.0; 3];
            for (slot, (key, value, unit, (lo, hi))) in v.iter_mut().zip(keys) {
                let field = format!("atmosphere.{key}");
                let value = value.ok_or_else(|| {
                    issue(
                        &field,
                        format!("model = \"exponential\" needs {key} ({unit})"),
                    )
                })?;
                *slot = above_upto(&field, value, lo, hi, unit)?;
            }
            Ok(Atmosphere::Exponential {
                rho0_kg_m3: v[0],
                scale_height_m: v[1],
                temperature_k: v[2],
            })
        }
    }
}

fn validate_target(raw: &RawTarget, site: &LaunchSite) -> Checked<Target> {
    let h = raw.insertion_altitude_km;
    if !(h.is_finite() && (MIN_INSERTION_ALTITUDE_KM..=MAX_ALTITUDE_KM).contains(&h)) {
        return Err(issue(
            "target.insertion_altitude_km",
            format!(
                "expected an insertion altitude in [{MIN_INSERTION_ALTITUDE_KM}, {MAX_ALTITUDE_KM}] km, got {}",
                num(h)
            ),
        ));
    }
    let e = raw.eccentricity;
    if !(e.is_finite() && (0.0..=MAX_ECCENTRICITY).contains(&e)) {
        return Err(issue(
            "target.eccentricity",
            format!(
                "expected an eccentricity in [0, {MAX_ECCENTRICITY}], got {}",
                num(e)
            ),
        ));
    }
    let inclination_deg =
        reachable_inclination("target.inclination_deg", raw.inclination_deg, site)?;
    let (kind, raan_deg) = match (raw.kind, raw.raan_deg) {
        (RawTargetKind::Four, None) => (TargetKind::Four, None),
        (RawTargetKind::Four, Some(_)) => {
            return Err(issue(
                "target.raan_deg",
                "kind = \"four\" leaves the node free; remove raan_deg or use kind = \"five\"",
            ))
        }
        (RawTargetKind::Five, Some(o)) => (
            TargetKind::Five,
            Some(closed("target.raan_deg", o, -360.0, 360.0, "deg")?),
        ),
        (RawTargetKind::Five, None) => {
            return Err(issue(
                "target.raan_deg",
                "kind = \"five\" needs raan_deg (deg, in [-360, 360])",
            ))
        }
        (RawTargetKind::Elements, o) => (
            TargetKind::Elements,
            o.map(|o| closed("target.raan_deg", o, -360.0, 360.0, "deg"))
                .transpose()?,
        ),
    };
    let (elements, arg_perigee_deg) = validate_elements(raw, kind, raan_deg, e)?;
    Ok(Target {
        kind,
        insertion_altitude_km: h,
        eccentricity: e,
        inclination_deg,
        raan_deg,
        descending: raw.descending,
        arg_perigee_deg,
        elements,
    })
}

/// `target.elements` and `target.arg_perigee_deg` (kind = "elements" only).
fn validate_elements(
    raw: &RawTarget,
    kind: TargetKind,
    raan_deg: Option<f64>,
    e: f64,
) -> Checked<(Vec<OrbitElement>, Option<f64>)> {
    if kind != TargetKind::Elements {
        if raw.elements.is_some() {
            return Err(issue(
                "target.elements",
                "only kind = \"elements\" takes a list of elements",
            ));
        }
        if raw.arg_perigee_deg.is_some() {
            return Err(issue(
                "target.arg_perigee_deg",
                "only kind = \"elements\" with \"argp\" takes arg_perigee_deg",
            ));
        }
        return Ok((vec![], None));
    }
    let names = raw.elements.clone().unwrap_or_default();
    let mut out: Vec<OrbitElement> = Vec::new();
    for n in &names {
        let el = match n {
            RawElement::A => OrbitElement::SemiMajorAxis,
            RawElement::E => OrbitElement::Eccentricity,
            RawElement::I => OrbitElement::Inclination,
            RawElement::Raan => OrbitElement::Raan,
            RawElement::Argp => OrbitElement::ArgPerigee,
            RawElement::Fpa => OrbitElement::FlightPath,
        };
        if out.contains(&el) {
            return Err(issue("target.elements", "each element may appear once"));
        }
        out.push(el);
    }
    if out.is_empty() || out.len() > 6 {
        return Err(issue(
            "target.elements",
            "expected 1 to 6 of \"a\", \"e\", \"i\", \"raan\", \"argp\", \"fpa\"",
        ));
    }
    if out.contains(&OrbitElement::Eccentricity) && e < 1e-3 {
        return Err(issue(
            "target.eccentricity",
            format!("constraining \"e\" needs eccentricity >= 0.001 (got {e}); for circular orbits use kind = \"four\" or \"five\""),
        ));
    }
    if out.contains(&OrbitElement::Raan) != raan_deg.is_some() {
        return Err(issue(
            "target.raan_deg",
            "raan_deg is required exactly when \"raan\" is in target.elements",
        ));
    }
    let argp = match (out.contains(&OrbitElement::ArgPerigee), raw.arg_perigee_deg) {
        (true, Some(w)) => Some(closed("target.arg_perigee_deg", w, -360.0, 360.0, "deg")?),
        (false, None) => None,
        _ => {
            return Err(issue(
                "target.arg_perigee_deg",
                "arg_perigee_deg is required exactly when \"argp\" is in target.elements",
            ))
        }
    };
    Ok((out, argp))
}

fn segment_names(v: &Vehicle) -> String {
    v.segments
        .iter()
        .map(|s| format!("\"{}\"", s.name))
        .collect::<Vec<_>>()
        .join(", ")
}

fn segment_index(field: &str, name: &str, v: &Vehicle) -> Checked<usize> {
    v.segments
        .iter()
        .position(|s| s.name == name)
        .ok_or_else(|| {
            issue(
                field,
                format!(
                    "vehicle \"{}\" has no segment \"{name}\"; expected one of {}",
                    v.name,
                    segment_names(v)
                ),
            )
        })
}

/// `[propellant_kg]`: replace segment propellant loads by name.
fn apply_propellant(
    overrides: &std::collections::BTreeMap<String, f64>,
    v: &mut Vehicle,
) -> Checked<()> {
    for (name, &kg) in overrides {
        let field = format!("propellant_kg.{name}");
        let k = segment_index(&field, name, v)?;
        v.segments[k].propellant_kg = above_upto(&field, kg, 0.0, MAX_MASS_KG, "kg")?;
    }
    if !overrides.is_empty() {
        mass_budget(v).map_err(|m| issue("propellant_kg", m))?;
    }
    Ok(())
}

fn validate_start(raw: &RawStart, v: &Vehicle, planet: &Planet) -> Checked<StartState> {
    if let Some(d) = v
        .condition_drops
        .iter()
        .find(|d| d.placed_segment.is_none())
    {
        return Err(issue(
            "start",
            format!(
                "part \"{}\" of the vehicle drops at {}, whose time the planner finds only from lift-off; with a [start] state give its drop as {{ time_s = ... }} or {{ after = \"part\" }}",
                d.part, d.condition
            ),
        ));
    }
    let time_s = closed("start.time_s", raw.time_s, 0.0, MAX_START_TIME_S, "s")?;
    let position_m = Vector3::from(vector::<3>("start.position_m", &raw.position_m)?);
    let velocity_mps = Vector3::from(vector::<3>("start.velocity_mps", &raw.velocity_mps)?);
    let r = position_m.norm();
    let r_max = planet.radius_m + MAX_ALTITUDE_KM * 1000.0;
    if !(planet.radius_m..=r_max).contains(&r) {
        return Err(issue(
            "start.position_m",
            format!(
                "expected a position between the surface and {MAX_ALTITUDE_KM} km above it \
                 (|r| in [{}, {r_max}] m), got |r| = {r} m",
                planet.radius_m
            ),
        ));
    }
    let escape = (2.0 * planet.mu_m3_s2 / r).sqrt();
    if velocity_mps.norm() >= escape {
        return Err(issue(
            "start.velocity_mps",
            format!(
                "expected a speed below the escape speed at that radius (|v| < {escape:.1} m/s), \
                 got |v| = {} m/s",
                velocity_mps.norm()
            ),
        ));
    }
    let segment = segment_index("start.segment", &raw.segment, v)?;
    let seg = &v.segments[segment];
    let used = raw.propellant_used_kg.unwrap_or(0.0);
    if !(used.is_finite() && used >= 0.0 && used < seg.propellant_kg) {
        return Err(issue(
            "start.propellant_used_kg",
            format!(
                "expected a value in [0, {}) kg (segment \"{}\" propellant), got {}",
                seg.propellant_kg,
                seg.name,
                num(used)
            ),
        ));
    }
    let still_spent: f64 = v.segments[segment..]
        .iter()
        .map(|s| s.propellant_kg + s.jettison_kg)
        .sum::<f64>()
        - used;
    let mass_kg = raw.mass_kg;
    if !(mass_kg.is_finite() && mass_kg > still_spent && mass_kg <= v.liftoff_mass_kg) {
        return Err(issue(
            "start.mass_kg",
            format!(
                "expected a mass in ({still_spent}, {}] kg (above the propellant and jettison mass still \
                 to go, at most the lift-off mass), got {}",
                v.liftoff_mass_kg,
                num(mass_kg)
            ),
        ));
    }
    Ok(StartState {
        time_s,
        position_m,
        velocity_mps,
        mass_kg,
        segment,
        segment_propellant_used_kg: used,
    })
}

fn validate_vacuum(raw: &RawVacuum, planet: &Planet) -> Checked<VacuumOptions> {
    let coast_method = match (raw.coast_method.unwrap_or_default(), raw.series_terms) {
        (RawCoastMethod::Universal, None) => CoastMethod::Universal,
        (RawCoastMethod::Universal, Some(_)) => {
            return Err(issue(
                "vacuum.series_terms",
                "series_terms applies only to coast_method = \"series\"",
            ))
        }
        (RawCoastMethod::Series, n) => CoastMethod::Series {
            terms: count(
                "vacuum.series_terms",
                n.unwrap_or(DEFAULT_SERIES_TERMS),
                2,
                30,
            )?,
        },
    };
    let gravity_reference = match raw
        .gravity_reference
        .unwrap_or(RawGravityReference::AlongPath)
    {
        RawGravityReference::PerArc => GravityReference::PerArc,
        RawGravityReference::AlongPath => GravityReference::AlongPath,
        RawGravityReference::Mean => GravityReference::Mean,
        RawGravityReference::Fixed { radius_km } => {
            let r0_km = planet.radius_m / 1000.0;
            GravityReference::Fixed {
                radius_m: 1000.0
                    * closed(
                        "vacuum.gravity_reference.radius_km",
                        radius_km,
                        r0_km,
                        r0_km + MAX_ALTITUDE_KM,
                        "km (from the planet's surface to 40000 km above it)",
                    )?,
            }
        }
    };
    Ok(VacuumOptions {
        coast: raw.coast.unwrap_or(true),
        coast_method,
        gravity_reference,
        milne_panels: count(
            "vacuum.milne_panels",
            raw.milne_panels.unwrap_or(DEFAULT_MILNE_PANELS),
            1,
            1000,
        )?,
        tolerance: tolerance(
            "vacuum.tolerance",
            raw.tolerance.unwrap_or(DEFAULT_VACUUM_TOLERANCE),
            MAX_VACUUM_TOLERANCE,
        )?,
        max_iterations: count(
            "vacuum.max_iterations",
            raw.max_iterations.unwrap_or(DEFAULT_VACUUM_MAX_ITERATIONS),
            1,
            MAX_ITERATIONS,
        )?,
    })
}

fn validate_endo(raw: &RawEndo) -> Checked<EndoOptions> {
    Ok(EndoOptions {
        solver: match raw.solver.unwrap_or_default() {
            RawEndoSolver::Fpi => EndoSolver::Fpi,
            RawEndoSolver::Fd => EndoSolver::Fd,
        },
        nodes: count(
            "endo.nodes",
            raw.nodes.unwrap_or(DEFAULT_ENDO_NODES),
            ENDO_NODES_RANGE.0,
            ENDO_NODES_RANGE.1,
        )?,
        q_limit: raw.q_limit.unwrap_or(true),
        algorithm: match raw.algorithm {
            Some(RawFpiAlgorithm::F2) => FpiAlgorithm::F2,
            _ => FpiAlgorithm::F1,
        },
        inner_relaxation: relaxation(
            raw.inner_relaxation,
            if raw.fpi_acceleration.unwrap_or(true) {
                RelaxationChoice::FullMatrix
            } else {
                RelaxationChoice::MatrixNorm
            },
        ),
        outer_relaxation: match relaxation(raw.outer_relaxation, RelaxationChoice::DirectProportion) {
            r @ (RelaxationChoice::SpectralRadius
            | RelaxationChoice::MatrixNorm
            | RelaxationChoice::FullMatrix) => {
                return Err(issue(
                    "endo.outer_relaxation",
                    format!("{r:?} needs the Jacobian of the outer map (Eq. 5.22); expected \"none\" or \"direct_proportion\""),
                ))
            }
            r => r,
        },
        junction_relaxation: {
            let e = raw.junction_relaxation.unwrap_or(1.0);
            if !(e.is_finite() && e > 0.0 && e <= 1.0) {
                return Err(issue("endo.junction_relaxation", format!("expected eps in (0, 1] (Eq. 5.1), got {}", num(e))));
            }
            e
        },
        junction_tolerance: tolerance("endo.junction_tolerance", raw.junction_tolerance.unwrap_or(1e-9), MAX_JUNCTION_TOLERANCE)?,
        junction_anderson_depth: count("endo.junction_anderson_depth", raw.junction_anderson_depth.unwrap_or(4), 0, 20)?,
        fpi_acceleration: raw.fpi_acceleration.unwrap_or(true),
        aero_continuation: raw.aero_continuation.unwrap_or(true),
        junction_state: match raw.junction_state {
            Some(RawJunctionState::Grid) => JunctionState::Grid,
            Some(RawJunctionState::Flown) | None => JunctionState::Flown,
        },
        vertical_rise_s: {
            let t = raw.vertical_rise_s.unwrap_or(10.0);
            if !(t.is_finite() && (0.0..=60.0).contains(&t)) {
                return Err(issue("endo.vertical_rise_s", format!("expected a time in [0, 60] s, got {}", num(t))));
            }
            t
        },
    })
}

fn relaxation(raw: Option<RawRelaxation>, default: RelaxationChoice) -> RelaxationChoice {
    match raw {
        None => default,
        Some(RawRelaxation::None) => RelaxationChoice::None,
        Some(RawRelaxation::DirectProportion) => RelaxationChoice::DirectProportion,
        Some(RawRelaxation::SpectralRadius) => RelaxationChoice::SpectralRadius,
        Some(RawRelaxation::MatrixNorm) => RelaxationChoice::MatrixNorm,
        Some(RawRelaxation::FullMatrix) => RelaxationChoice::FullMatrix,
    }
}

fn validate_guidance(raw: &RawGuidance) -> Checked<GuidanceOptions> {
    Ok(GuidanceOptions {
        cycle_s: closed(
            "guidance.cycle_s",
            raw.cycle_s.unwrap_or(DEFAULT_GUIDANCE_CYCLE_S),
            GUIDANCE_CYCLE_RANGE_S.0,
            GUIDANCE_CYCLE_RANGE_S.1,
            "s",
        )?,
        endgame_s: closed(
            "guidance.endgame_s",
            raw.endgame_s.unwrap_or(DEFAULT_GUIDANCE_ENDGAME_S),
            0.0,
            MAX_ENDGAME_S,
            "s",
        )?,
        junction_tolerance: tolerance(
            "guidance.junction_tolerance",
            raw.junction_tolerance
                .unwrap_or(DEFAULT_GUIDANCE_JUNCTION_TOLERANCE),
            MAX_GUIDANCE_JUNCTION_TOLERANCE,
        )?,
        cutoff: match raw.cutoff {
            None | Some(RawCutoff::Energy) => CutoffRule::Energy,
            Some(RawCutoff::Time) => CutoffRule::Time,
        },
        first_stage: match raw.first_stage {
            None | Some(RawFirstStage::ClosedLoop) => FirstStageGuidance::ClosedLoop,
            Some(RawFirstStage::OpenLoop) => FirstStageGuidance::OpenLoop,
        },
        insertion_tolerance: validate_tolerance(
            "guidance.insertion_tolerance",
            &raw.insertion_tolerance,
            &DEFAULT_INSERTION_TOLERANCE,
        )?,
    })
}

fn validate_truth(raw: &RawTruth) -> Checked<TruthOptions> {
    let scale = |key: &str, v: Option<f64>| {
        let (lo, hi) = TRUTH_SCALE_RANGE;
        closed(&join("truth", key), v.unwrap_or(1.0), lo, hi, "")
    };
    let wind = match &raw.wind {
        Some(w) => {
            table(
                "truth.wind",
                "altitude_m",
                &w.altitude_m,
                1,
                &[("east_mps", &w.east_mps), ("north_mps", &w.north_mps)],
            )?;
            let (lo, hi) = TABLE_ALTITUDE_RANGE_M;
            column_within("truth.wind.altitude_m", &w.altitude_m, lo, hi, "m")?;
            for (key, col) in [("east_mps", &w.east_mps), ("north_mps", &w.north_mps)] {
                let field = format!("truth.wind.{key}");
                column_within(&field, col, -MAX_WIND_MPS, MAX_WIND_MPS, "m/s")?;
            }
            Some(WindProfile {
                altitude_m: w.altitude_m.clone(),
                east_mps: w.east_mps.clone(),
                north_mps: w.north_mps.clone(),
            })
        }
        None => None,
    };
    let density_factor = match &raw.density_factor {
        Some(d) => {
            table(
                "truth.density_factor",
                "altitude_m",
                &d.altitude_m,
                1,
                &[("factor", &d.factor)],
            )?;
            for (k, &f) in d.factor.iter().enumerate() {
                positive(&format!("truth.density_factor.factor[{k}]"), f, "")?;
            }
            Some(DensityFactorProfile {
                altitude_m: d.altitude_m.clone(),
                factor: d.factor.clone(),
            })
        }
        None => None,
    };
    Ok(TruthOptions {
        thrust_scale: scale("thrust_scale", raw.thrust_scale)?,
        mass_flow_scale: scale("mass_flow_scale", raw.mass_flow_scale)?,
        density_scale: scale("density_scale", raw.density_scale)?,
        aero_scale: scale("aero_scale", raw.aero_scale)?,
        axial_scale: scale("axial_scale", raw.axial_scale)?,
        normal_scale: scale("normal_scale", raw.normal_scale)?,
        density_factor,
        check_tolerance: validate_tolerance(
            "truth.check_tolerance",
            &raw.check_tolerance,
            &DEFAULT_CHECK_TOLERANCE,
        )?,
        wind,
        rel_tol: tolerance(
            "truth.rel_tol",
            raw.rel_tol.unwrap_or(DEFAULT_REL_TOL),
            MAX_TRUTH_TOLERANCE,
        )?,
        abs_tol: tolerance(
            "truth.abs_tol",
            raw.abs_tol.unwrap_or(DEFAULT_ABS_TOL),
            MAX_TRUTH_TOLERANCE,
        )?,
    })
}
