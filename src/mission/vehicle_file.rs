//! Step two for a vehicle file: check a [`RawVehicle`] and build the domain
//! [`Vehicle`] (Table 6.1 layout; aerodynamics of Eqs. 3.7-3.8, 8.43-8.48).

use super::checks::{above_upto, closed, column_within, finite, issue, join, table, Checked};
use super::plausible::*;
use super::raw::{RawAero, RawAeroModel, RawBurn, RawFit, RawLimits, RawSegment, RawVehicle};
use crate::model::aero::{AeroModel, RationalAero, RationalFit};
use crate::model::units::G_STD_MPS2;
use crate::model::vehicle::{BackPressure, BurnLength, ThrottleLimits, ThrustSegment, Vehicle};

/// Default prescribed throttle eta_0 (Eq. 3.42; docs/model.md).
pub const DEFAULT_NOMINAL_THROTTLE: f64 = 1.0;
/// Default minimum throttle eta_min (Eq. 3.42; docs/model.md).
pub const DEFAULT_MIN_THROTTLE: f64 = 0.4;
/// Default Mach clamp of the rational fits (Appendix B: "if Ma > 10, then set Ma = 10").
pub const DEFAULT_MACH_CLAMP: f64 = 10.0;
/// Points at which a fit's denominator is checked to be positive on [0, mach_clamp].
const DENOMINATOR_SAMPLES: usize = 10_001;
/// Highest power of Ma a fit may use (Appendix B goes to Ma^10).
const MAX_POWER: u32 = 20;

/// Check a raw vehicle and build the domain type.
/// `dir` is the vehicle file's directory (an aerodynamic table's CSV path is relative to it).
pub(crate) fn validate_vehicle(raw: &RawVehicle, dir: &std::path::Path) -> Checked<Vehicle> {
    if raw.name.trim().is_empty() {
        return Err(issue("name", "expected a non-empty vehicle name"));
    }
    let reference_area_m2 = above_upto(
        "reference_area_m2",
        raw.reference_area_m2,
        0.0,
        MAX_REFERENCE_AREA_M2,
        "m^2",
    )?;
    let limits = validate_limits(&raw.limits)?;
    let (liftoff_mass_kg, segments, condition_drops) = match (&raw.segments, &raw.parts) {
        (Some(raw_segments), None) => {
            let m = raw.liftoff_mass_kg.ok_or_else(|| {
                issue(
                    "liftoff_mass_kg",
                    "a vehicle described by [[segments]] needs liftoff_mass_kg (kg)",
                )
            })?;
            (
                above_upto("liftoff_mass_kg", m, 0.0, MAX_MASS_KG, "kg")?,
                validate_segments(raw_segments)?,
                Vec::new(),
            )
        }
        (None, Some(parts)) => {
            if raw.liftoff_mass_kg.is_some() {
                return Err(issue(
                    "liftoff_mass_kg",
                    "with [[parts]] the lift-off mass is the sum of the parts; leave liftoff_mass_kg out",
                ));
            }
            let d = super::vehicle_parts::segments_from_parts(parts)?;
            (d.liftoff_mass_kg, d.segments, d.condition_drops)
        }
        (Some(_), Some(_)) => {
            return Err(issue(
                "parts",
                "give the vehicle as [[segments]] or as [[parts]], not both",
            ))
        }
        (None, None) => {
            return Err(issue(
                "segments",
                "expected [[segments]] (thrust segments) or [[parts]] (stages, boosters, payload)",
            ))
        }
    };
    check_segment_order(&segments, if raw.parts.is_some() { "parts" } else { "" })?;
    let aero = validate_aero(&raw.aero, dir)?;
    let vehicle = Vehicle {
        name: raw.name.clone(),
        liftoff_mass_kg,
        reference_area_m2,
        segments,
        aero,
        limits,
        condition_drops,
    };
    if let Err(message) = mass_budget(&vehicle) {
        return Err(issue("liftoff_mass_kg", message));
    }
    Ok(vehicle)
}

/// Check the `[[segments]]` entries.
fn validate_segments(raw: &[RawSegment]) -> Checked<Vec<ThrustSegment>> {
    if raw.is_empty() {
        return Err(issue(
            "segments",
            "expected at least one [[segments]] entry",
        ));
    }
    let mut segments = Vec::with_capacity(raw.len());
    for (k, s) in raw.iter().enumerate() {
        let seg = validate_segment(&format!("segments[{k}]"), s)?;
        if let Some(j) = segments
            .iter()
            .position(|p: &ThrustSegment| p.name == seg.name)
        {
            return Err(issue(
                format!("segments[{k}].name"),
                format!(
                    "segment name \"{}\" is already used by segments[{j}]",
                    seg.name
                ),
            ));
        }
        segments.push(seg);
    }
    Ok(segments)
}

/// The lift-off mass must exceed all propellant and jettison mass, so that the vehicle
/// keeps a positive mass to the end of the last segment.
pub(crate) fn mass_budget(v: &Vehicle) -> Result<(), String> {
    let spent: f64 = v
        .segments
        .iter()
        .map(|s| s.propellant_kg + s.jettison_kg)
        .sum();
    if v.liftoff_mass_kg > spent {
        Ok(())
    } else {
        Err(format!(
            "lift-off mass {} kg must exceed the total propellant and jettison mass {spent} kg",
            v.liftoff_mass_kg
        ))
    }
}

fn validate_limits(raw: &RawLimits) -> Checked<ThrottleLimits> {
    let nominal = raw.nominal_throttle.unwrap_or(DEFAULT_NOMINAL_THROTTLE);
    let nominal = closed("limits.nominal_throttle", nominal, 0.0, 1.0, "")?;
    if nominal == 0.0 {
        return Err(issue(
            "limits.nominal_throttle",
            "expected a throttle in (0, 1], got 0",
        ));
    }
    let min = raw.min_throttle.unwrap_or(DEFAULT_MIN_THROTTLE);
    let min = closed("limits.min_throttle", min, 0.0, nominal, "")?;
    if min == 0.0 {
        return Err(issue(
            "limits.min_throttle",
            format!("expected a throttle in (0, {nominal}] (nominal_throttle), got 0"),
        ));
    }
    let max_dynamic_pressure_pa = match raw.max_dynamic_pressure_pa {
        Some(q) => Some(above_upto(
            "limits.max_dynamic_pressure_pa",
            q,
            0.0,
            MAX_DYNAMIC_PRESSURE_PA,
            "Pa",
        )?),
        None => None,
    };
    let max_axial_accel_mps2 = match raw.max_axial_accel_g {
        Some(g) => {
            let (lo, hi) = AXIAL_ACCEL_G_RANGE;
            Some(closed("limits.max_axial_accel_g", g, lo, hi, "g")? * G_STD_MPS2)
        }
        None => None,
    };
    Ok(ThrottleLimits {
        nominal,
        min,
        max_dynamic_pressure_pa,
        max_axial_accel_mps2,
    })
}

fn validate_segment(p: &str, s: &RawSegment) -> Checked<ThrustSegment> {
    if s.name.trim().is_empty() {
        return Err(issue(join(p, "name"), "expected a non-empty segment name"));
    }
    let vacuum_thrust_n = above_upto(
        &join(p, "vacuum_thrust_n"),
        s.vacuum_thrust_n,
        0.0,
        MAX_THRUST_N,
        "N",
    )?;
    let mass_flow_kg_s = above_upto(
        &join(p, "mass_flow_kg_s"),
        s.mass_flow_kg_s,
        0.0,
        MAX_MASS_FLOW_KG_S,
        "kg/s",
    )?;
    let exhaust = vacuum_thrust_n / mass_flow_kg_s;
    let (lo, hi) = EXHAUST_SPEED_RANGE;
    if !(lo..=hi).contains(&exhaust) {
        return Err(issue(
            join(p, "mass_flow_kg_s"),
            format!(
                "expected an effective exhaust speed vacuum_thrust_n / mass_flow_kg_s in \
                 [{lo}, {hi}] m/s, got {exhaust} m/s"
            ),
        ));
    }
    let propellant_kg = match (s.propellant_kg, s.duration_s) {
        (Some(m), None) => above_upto(&join(p, "propellant_kg"), m, 0.0, MAX_MASS_KG, "kg")?,
        (None, Some(t)) => {
            above_upto(&join(p, "duration_s"), t, 0.0, MAX_DURATION_S, "s")? * mass_flow_kg_s
        }
        (Some(_), Some(_)) => {
            return Err(issue(
                join(p, "duration_s"),
                "give exactly one of propellant_kg and duration_s, not both",
            ))
        }
        (None, None) => {
            return Err(issue(
                p,
                "missing propellant: give exactly one of propellant_kg (kg) and duration_s (s at full throttle)",
            ))
        }
    };
    let jettison_kg = closed(
        &join(p, "jettison_kg"),
        s.jettison_kg.unwrap_or(0.0),
        0.0,
        MAX_MASS_KG,
        "kg",
    )?;
    let burn = match s.burn.unwrap_or(RawBurn::Depletion) {
        RawBurn::Depletion => BurnLength::Depletion,
        RawBurn::Free => BurnLength::Free,
    };
    let back_pressure = match &s.back_pressure {
        Some(bp) => {
            let bp_p = join(p, "back_pressure");
            table(
                &bp_p,
                "altitude_m",
                &bp.altitude_m,
                2,
                &[("delta_thrust_n", &bp.delta_thrust_n)],
            )?;
            let (lo, hi) = TABLE_ALTITUDE_RANGE_M;
            column_within(&join(&bp_p, "altitude_m"), &bp.altitude_m, lo, hi, "m")?;
            column_within(
                &join(&bp_p, "delta_thrust_n"),
                &bp.delta_thrust_n,
                -vacuum_thrust_n,
                vacuum_thrust_n,
                "N (at most the vacuum thrust either way)",
            )?;
            Some(BackPressure {
                altitude_m: bp.altitude_m.clone(),
                delta_thrust_n: bp.delta_thrust_n.clone(),
            })
        }
        None => None,
    };
    Ok(ThrustSegment {
        name: s.name.clone(),
        vacuum_thrust_n,
        mass_flow_kg_s,
        propellant_kg,
        jettison_kg,
        burn,
        atmospheric: s.atmospheric,
        back_pressure,
        continues_previous: false,
    })
}

/// Atmospheric segments first, then at least one vacuum segment; only the last segment
/// may be `free` (its length is the optimiser's, Sec. 5.3).
fn check_segment_order(segments: &[ThrustSegment], parts: &str) -> Checked<()> {
    // With [[parts]] the segments are derived: name the part list and the segment.
    let at = |k: usize, key: &str| {
        if parts.is_empty() {
            format!("segments[{k}].{key}")
        } else {
            format!("parts (derived segment {k}, {})", segments[k].name)
        }
    };
    let first_vacuum = segments.iter().position(|s| !s.atmospheric);
    let Some(first_vacuum) = first_vacuum else {
        return Err(issue(
            at(segments.len() - 1, "atmospheric"),
            "expected at least one segment with atmospheric = false (the vacuum portion after tau_1)",
        ));
    };
    if let Some(k) = segments
        .iter()
        .skip(first_vacuum)
        .position(|s| s.atmospheric)
    {
        return Err(issue(
            at(first_vacuum + k, "atmospheric"),
            "atmospheric segments must all come before the first vacuum segment",
        ));
    }
    let last = segments.len() - 1;
    if let Some(k) = segments[..last]
        .iter()
        .position(|s| s.burn == BurnLength::Free)
    {
        return Err(issue(
            at(k, "burn"),
            "only the last segment may have burn = \"free\"; expected \"depletion\"",
        ));
    }
    Ok(())
}

fn validate_aero(raw: &RawAero, dir: &std::path::Path) -> Checked<AeroModel> {
    let fits = [
        ("ca0", &raw.ca0),
        ("ca1", &raw.ca1),
        ("ca2", &raw.ca2),
        ("cn0", &raw.cn0),
        ("cn1", &raw.cn1),
        ("cn2", &raw.cn2),
    ];
    if raw.model != RawAeroModel::Table && raw.table_csv.is_some() {
        return Err(issue(
            "aero.table_csv",
            "table_csv belongs to model = \"table\"",
        ));
    }
    match raw.model {
        RawAeroModel::Table => {
            if raw.cd.is_some() || raw.mach_clamp.is_some() {
                return Err(issue(
                    if raw.cd.is_some() {
                        "aero.cd"
                    } else {
                        "aero.mach_clamp"
                    },
                    "model = \"table\" takes its coefficients from table_csv only",
                ));
            }
            if let Some((name, _)) = fits.iter().find(|(_, f)| f.is_some()) {
                return Err(issue(
                    format!("aero.{name}"),
                    "rational fits belong to model = \"rational\", not \"table\"",
                ));
            }
            let file = raw.table_csv.as_ref().ok_or_else(|| {
                issue(
                    "aero.table_csv",
                    "model = \"table\" needs table_csv (a CSV file, relative to the vehicle file)",
                )
            })?;
            let path = dir.join(file);
            let text = std::fs::read_to_string(&path).map_err(|e| {
                issue(
                    "aero.table_csv",
                    format!("cannot read {}: {e}", path.display()),
                )
            })?;
            let bad = |e: String| issue("aero.table_csv", format!("{}: {e}", path.display()));
            // Columns mach and cd without alpha_deg: a drag curve C_D(Ma).
            if crate::model::aero::drag_table::is_drag_curve(&text) {
                let t = crate::model::aero::DragTable::from_csv(&text, file).map_err(bad)?;
                return Ok(AeroModel::DragTable(t));
            }
            let t = crate::model::aero::TableAero::from_csv(&text, file).map_err(bad)?;
            Ok(AeroModel::Table(t))
        }
        RawAeroModel::DragOnly => {
            if raw.mach_clamp.is_some() {
                return Err(issue(
                    "aero.mach_clamp",
                    "mach_clamp belongs to model = \"rational\", not \"drag_only\"",
                ));
            }
            if let Some((name, _)) = fits.iter().find(|(_, f)| f.is_some()) {
                return Err(issue(
                    format!("aero.{name}"),
                    "rational fits belong to model = \"rational\", not \"drag_only\"",
                ));
            }
            let cd = raw.cd.ok_or_else(|| {
                issue(
                    "aero.cd",
                    "model = \"drag_only\" needs cd (drag coefficient)",
                )
            })?;
            Ok(AeroModel::DragOnly {
                cd: closed("aero.cd", cd, 0.0, MAX_CD, "")?,
            })
        }
        RawAeroModel::Rational => {
            if raw.cd.is_some() {
                return Err(issue(
                    "aero.cd",
                    "cd belongs to model = \"drag_only\", not \"rational\"",
                ));
            }
            let mach_clamp = above_upto(
                "aero.mach_clamp",
                raw.mach_clamp.unwrap_or(DEFAULT_MACH_CLAMP),
                0.0,
                MAX_MACH_CLAMP,
                "",
            )?;
            let fit = |name: &str, f: &Option<RawFit>| -> Checked<RationalFit> {
                let p = format!("aero.{name}");
                let f = f.as_ref().ok_or_else(|| {
                    issue(
                        &p,
                        format!("model = \"rational\" needs the table [aero.{name}]"),
                    )
                })?;
                validate_fit(&p, f, mach_clamp)
            };
            Ok(AeroModel::Rational(RationalAero {
                ca0: fit("ca0", &raw.ca0)?,
                ca1: fit("ca1", &raw.ca1)?,
                ca2: fit("ca2", &raw.ca2)?,
                cn0: fit("cn0", &raw.cn0)?,
                cn1: fit("cn1", &raw.cn1)?,
                cn2: fit("cn2", &raw.cn2)?,
                mach_clamp,
            }))
        }
    }
}

fn validate_fit(p: &str, f: &RawFit, mach_clamp: f64) -> Checked<RationalFit> {
    for (powers_key, powers, coef_key, coef) in [
        ("num_powers", &f.num_powers, "num", &f.num),
        ("den_powers", &f.den_powers, "den", &f.den),
    ] {
        if powers.is_empty() {
            return Err(issue(join(p, powers_key), "expected at least one power"));
        }
        if let Some(k) = powers.iter().position(|&k| k > MAX_POWER) {
            return Err(issue(
                format!("{}[{k}]", join(p, powers_key)),
                format!("expected a power in [0, {MAX_POWER}], got {}", powers[k]),
            ));
        }
        if let Some(k) = (1..powers.len()).find(|&k| powers[k] <= powers[k - 1]) {
            return Err(issue(
                format!("{}[{k}]", join(p, powers_key)),
                format!(
                    "powers must be strictly increasing; entry {k} is {} after {}",
                    powers[k],
                    powers[k - 1]
                ),
            ));
        }
        if coef.len() != powers.len() {
            return Err(issue(
                join(p, coef_key),
                format!(
                    "expected {} coefficients to match {powers_key} ({} entries), got {}",
                    powers.len(),
                    powers.len(),
                    coef.len()
                ),
            ));
        }
        for (k, &c) in coef.iter().enumerate() {
            finite(&format!("{}[{k}]", join(p, coef_key)), c)?;
        }
    }
    let fit = RationalFit {
        num_powers: f.num_powers.clone(),
        num: f.num.clone(),
        den_powers: f.den_powers.clone(),
        den: f.den.clone(),
    };
    for j in 0..DENOMINATOR_SAMPLES {
        let mach = mach_clamp * j as f64 / (DENOMINATOR_SAMPLES - 1) as f64;
        let d: f64 = fit
            .den_powers
            .iter()
            .zip(&fit.den)
            .map(|(&k, &c)| c * mach.powi(k as i32))
            .sum();
        if d.is_nan() || d <= 0.0 {
            return Err(issue(
                join(p, "den"),
                format!("the denominator must stay positive on [0, {mach_clamp}] (mach_clamp); it is {d:e} at Ma = {mach}"),
            ));
        }
    }
    Ok(fit)
}
