//! `ascent check MISSION [--set K=V ...]`: validate a mission and print it resolved, in
//! words: vehicle and segments with full-throttle burn times, site and launch azimuth
//! (Eqs. 3.9-3.10), target orbit and insertion point (Eqs. 4.15-4.16), solver options.
//! Writes no files.

use crate::error::Error;
use crate::mission::{
    launch_azimuth_deg, load_mission, CoastMethod, EndoSolver, GravityReference, Mission,
    OrbitElement, Start, TargetKind,
};
use crate::model::aero::AeroModel;
use crate::model::atmosphere::Atmosphere;
use crate::model::units::G_STD_MPS2;
use crate::model::vehicle::{BurnLength, Vehicle};
use clap::Args;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

/// Arguments of `ascent check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The mission file (TOML; see docs/mission-format.md).
    pub mission: PathBuf,
    /// Override a mission key by its dotted path, e.g. `--set target.insertion_altitude_km=285.2`
    /// or `--set endo.solver=fd`; `vehicle.<path>=...` overrides a vehicle-file key.
    /// May be repeated; applied in order.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// Validate the mission and print [`describe`] to stdout.
pub fn run(args: &CheckArgs) -> Result<(), Error> {
    let mission = load_mission(&args.mission, &args.set)?;
    let text = describe(&mission);
    std::io::stdout()
        .lock()
        .write_all(text.as_bytes())
        .map_err(|source| Error::Io {
            path: "stdout".into(),
            source,
        })
}

/// The resolved mission in words (SI units, with km and deg where the file uses them).
pub fn describe(m: &Mission) -> String {
    let mut s = String::new();
    // Writing to a String cannot fail.
    let _ = write_all(&mut s, m);
    s
}

fn write_all(s: &mut String, m: &Mission) -> std::fmt::Result {
    writeln!(s, "mission \"{}\" ({})", m.name, m.file.display())?;
    match &m.epoch {
        Some(e) => writeln!(
            s,
            "lift-off epoch {} (UT1 - UTC {} s)",
            e.iso_utc(),
            e.ut1_minus_utc_s
        )?,
        None => writeln!(
            s,
            "no lift-off epoch (epoch_utc): `ascent export` needs --epoch"
        )?,
    }
    write_vehicle(s, &m.vehicle)?;
    let p = &m.planet;
    writeln!(
        s,
        "planet: mu {:e} m^3/s^2, radius R0 {} m, rotation {:e} rad/s",
        p.mu_m3_s2, p.radius_m, p.rotation_rad_s
    )?;
    let t = &m.target;
    let node_word = if t.descending {
        "descending (Eq. 3.10)"
    } else {
        "ascending (Eq. 3.9)"
    };
    write!(
        s,
        "site: latitude {} deg, longitude {} deg; ",
        m.site.latitude_deg, m.site.longitude_deg
    )?;
    match launch_azimuth_deg(m.site.latitude_deg, t.inclination_deg, t.descending) {
        Some(az) => writeln!(s, "launch azimuth {az:.4} deg from north, {node_word}")?,
        None => writeln!(s, "no launch azimuth reaches the target inclination")?,
    }
    match m.atmosphere {
        Atmosphere::Us76 | Atmosphere::Us76Smooth => writeln!(
            s,
            "atmosphere: U.S. Standard Atmosphere 1976, exponential above 86 km"
        )?,
        Atmosphere::Exponential {
            rho0_kg_m3,
            scale_height_m,
            temperature_k,
        } => writeln!(
            s,
            "atmosphere: exponential, rho0 {rho0_kg_m3} kg/m^3, scale height {scale_height_m} m, \
             temperature {temperature_k} K"
        )?,
    }
    write_start(s, m)?;
    let kind = match t.kind {
        TargetKind::Four => {
            "four constraints (a, e, i, flight-path angle 0; node free)".to_string()
        }
        TargetKind::Five => "five constraints (r, V, flight-path angle 0, i, node)".to_string(),
        TargetKind::Elements => format!(
            "{} element constraints {:?} (transversality with multipliers, Eqs. 4.13-4.14)",
            t.elements.len(),
            t.elements
        ),
    };
    writeln!(s, "target: {kind}")?;
    let r0 = p.radius_m;
    writeln!(
        s,
        "  perigee altitude {:.6} km, apogee altitude {:.6} km, a {:.6} km, e {}, i {} deg, node {}",
        t.insertion_altitude_km,
        (t.apogee_radius_m(p) - r0) / 1000.0,
        t.semi_major_axis_m(p) / 1000.0,
        t.eccentricity,
        t.inclination_deg,
        t.raan_deg.map_or("free".to_string(), |o| format!("{o} deg")),
    )?;
    if let Some(w) = t.arg_perigee_deg {
        writeln!(s, "  argument of perigee {w} deg")?;
    }
    write_plane_offset(s, m)?;
    if t.kind == TargetKind::Elements && !t.elements.contains(&OrbitElement::FlightPath) {
        writeln!(
            s,
            "  insertion point free along the orbit (no flight-path angle constraint): the \
             listed elements are the insertion conditions"
        )?;
    } else {
        writeln!(
            s,
            "  insertion at perigee: radius {:.6} km (Eq. 4.16), speed {:.4} m/s (Eq. 4.15), flight-path angle 0",
            t.insertion_radius_m(p) / 1000.0,
            t.insertion_speed_mps(p)
        )?;
    }
    write_solvers(s, m)
}

/// Where a fixed-node target's plane passes the site at lift-off: over it, or off it (a
/// dog-leg: the vehicle turns its plane in flight).
fn write_plane_offset(s: &mut String, m: &Mission) -> std::fmt::Result {
    let launched = m.start == crate::mission::Start::Liftoff;
    let (Some(off), true) = (
        crate::vacuum::liftoff::site_offset_rad(&m.planet, &m.site, &m.target),
        launched,
    ) else {
        return Ok(());
    };
    let off_deg = off.to_degrees();
    // The pad on the orbit normal's side of a prograde plane is north of it.
    let north_of_plane = (off_deg > 0.0) == (m.target.inclination_deg < 90.0);
    let pad_node = crate::vacuum::liftoff::pad_plane_node_rad(&m.planet, &m.site, &m.target)
        .map_or(
            "none (no plane of this inclination passes over the site)".to_string(),
            |n| format!("{:.4} deg", n.to_degrees()),
        );
    if off_deg.abs() < 1e-3 {
        return writeln!(s, "  the target plane passes over the site at lift-off");
    }
    writeln!(
        s,
        "  dog-leg: the target plane passes {:.4} deg {} of the site at lift-off (of the planes \
         of this inclination through the site, the one whose node is nearer has node \
         {pad_node}); the vehicle turns its plane in flight",
        off_deg.abs(),
        if north_of_plane { "south" } else { "north" },
    )
}

fn write_vehicle(s: &mut String, v: &Vehicle) -> std::fmt::Result {
    writeln!(
        s,
        "vehicle \"{}\": lift-off mass {} kg, reference area {} m^2",
        v.name, v.liftoff_mass_kg, v.reference_area_m2
    )?;
    match &v.aero {
        AeroModel::Rational(r) => writeln!(
            s,
            "  aero: rational fits in Mach (Eqs. 8.43-8.48), Mach clamped to {}",
            r.mach_clamp
        )?,
        AeroModel::DragOnly { cd } => writeln!(s, "  aero: drag only, cd {cd}")?,
        AeroModel::Table(t) => writeln!(
            s,
            "  aero: table {} ({} Mach numbers, quadratics in alpha, natural cubic splines in Mach)",
            t.source,
            t.fits[0].knots().len()
        )?,
        AeroModel::DragTable(t) => writeln!(
            s,
            "  aero: drag only, C_D against Mach from table {} ({} Mach numbers, Ma {} to {}, natural cubic spline, held at its end values outside)",
            t.source,
            t.cd.knots().len(),
            t.cd.knots()[0],
            t.cd.knots()[t.cd.knots().len() - 1]
        )?,
    }
    let l = &v.limits;
    write!(s, "  throttle: nominal {}, minimum {}", l.nominal, l.min)?;
    match l.max_dynamic_pressure_pa {
        Some(q) => write!(s, "; dynamic-pressure limit {q} Pa")?,
        None => write!(s, "; no dynamic-pressure limit")?,
    }
    match l.max_axial_accel_mps2 {
        Some(a) => writeln!(
            s,
            "; axial-acceleration limit {a} m/s^2 ({} g)",
            a / G_STD_MPS2
        )?,
        None => writeln!(s, "; no axial-acceleration limit")?,
    }
    for (k, seg) in v.segments.iter().enumerate() {
        let phase = if seg.atmospheric {
            "atmospheric"
        } else {
            "vacuum"
        };
        let burn = match seg.burn {
            BurnLength::Depletion => format!(
                "burns to depletion, {:.3} s at full throttle",
                seg.full_throttle_burn_s()
            ),
            BurnLength::Free => format!(
                "free burn, at most {:.3} s at full throttle",
                seg.full_throttle_burn_s()
            ),
        };
        writeln!(
            s,
            "  segment {} \"{}\" ({phase}): vacuum thrust {} N, mass flow {} kg/s, propellant {} kg, \
             jettison {} kg; {burn}; mass at start {} kg",
            k + 1,
            seg.name,
            seg.vacuum_thrust_n,
            seg.mass_flow_kg_s,
            seg.propellant_kg,
            seg.jettison_kg,
            v.mass_at_segment_start_kg(k)
        )?;
        if let Some(bp) = &seg.back_pressure {
            writeln!(
                s,
                "    back-pressure thrust table: {} points",
                bp.altitude_m.len()
            )?;
        }
    }
    for d in &v.condition_drops {
        writeln!(
            s,
            "  part \"{}\" ({} kg) drops at {}: the planner finds the time and splits the segment burning then; until then it is aboard",
            d.part, d.mass_kg, d.condition
        )?;
    }
    Ok(())
}

fn write_start(s: &mut String, m: &Mission) -> std::fmt::Result {
    match &m.start {
        Start::Liftoff => writeln!(
            s,
            "start: lift-off from the pad at t = 0 s, at rest on the rotating Earth"
        ),
        Start::State(st) => {
            let r = st.position_m.norm();
            let v = st.velocity_mps.norm();
            let fpa = (st.position_m.dot(&st.velocity_mps) / (r * v))
                .asin()
                .to_degrees();
            let seg = &m.vehicle.segments[st.segment];
            writeln!(
                s,
                "start: given state at t = {} s: altitude {:.4} km, inertial speed {:.4} m/s, \
                 inertial flight-path angle {:.4} deg, mass {} kg, in segment \"{}\" with {} kg of its \
                 propellant used",
                st.time_s,
                (r - m.planet.radius_m) / 1000.0,
                v,
                fpa,
                st.mass_kg,
                seg.name,
                st.segment_propellant_used_kg
            )
        }
    }
}

fn write_solvers(s: &mut String, m: &Mission) -> std::fmt::Result {
    let vac = &m.vacuum;
    let coast = match (vac.coast, vac.coast_method) {
        (false, _) => "no coast".to_string(),
        (true, CoastMethod::Universal) => "optimal coast by universal variables".to_string(),
        (true, CoastMethod::Series { terms }) => {
            format!("optimal coast by f and g series, {terms} terms (Eq. 5.73)")
        }
    };
    let gravity = match vac.gravity_reference {
        GravityReference::PerArc => "per-arc mean radius (re-solved until settled)".to_string(),
        GravityReference::AlongPath => {
            "true gravity and its costate along the path, burn sub-arcs of at most 150 s (re-solved until settled)"
                .to_string()
        }
        GravityReference::Mean => "mean radius".to_string(),
        GravityReference::Fixed { radius_m } => format!("fixed radius {} km", radius_m / 1000.0),
    };
    writeln!(
        s,
        "vacuum solver (AMS): {coast}; gravity reference {gravity}; {} Milne panels; tolerance {:e}; \
         at most {} iterations",
        vac.milne_panels, vac.tolerance, vac.max_iterations
    )?;
    // The atmospheric solver, its initial guess and the first-stage guidance act only
    // on a mission that starts on the pad.
    let liftoff = m.start == Start::Liftoff;
    if liftoff {
        let solver = match m.endo.solver {
            EndoSolver::Fpi => "fixed-point iteration (FPI)",
            EndoSolver::Fd => "finite differences (FD)",
        };
        writeln!(
            s,
            "atmospheric solver: {solver}, {} nodes, dynamic-pressure limit {}",
            m.endo.nodes,
            if m.endo.q_limit { "enforced" } else { "off" }
        )?;
        match &m.guess {
            Some(g) => writeln!(
                s,
                "initial guess (Sec. 7.3): r1 {} km, v1 {} m/s, gamma1 {} deg, i {} deg",
                g.r1_km, g.v1_mps, g.gamma1_deg, g.inclination_deg
            )?,
            None => {
                let g = crate::vacuum::liftoff::default_guess(
                    &crate::vacuum::VacuumInput::from_mission(m),
                );
                writeln!(
                    s,
                    "initial guess: default, from a pitch-program flight of the vehicle: r1 {:.1} km, v1 {:.1} m/s, gamma1 {:.2} deg, i {} deg",
                    g.r1_km, g.v1_mps, g.gamma1_deg, g.inclination_deg
                )?
            }
        }
    }
    let tr = &m.truth;
    writeln!(
        s,
        "truth model: thrust x{}, mass flow x{}, density x{}, aero x{}; {}; rel_tol {:e}, abs_tol {:e}",
        tr.thrust_scale,
        tr.mass_flow_scale,
        tr.density_scale,
        tr.aero_scale,
        tr.wind.as_ref().map_or("no wind".to_string(), |w| format!("wind table of {} points", w.altitude_m.len())),
        tr.rel_tol,
        tr.abs_tol
    )?;
    let g = &m.guidance;
    let cutoff = match g.cutoff {
        crate::mission::CutoffRule::Energy => "the target energy",
        crate::mission::CutoffRule::Time => "the planned tau_f",
    };
    let first = match g.first_stage {
        crate::mission::FirstStageGuidance::OpenLoop => "open loop (planned on the pad)",
        crate::mission::FirstStageGuidance::ClosedLoop => "closed loop (re-planned every cycle)",
    };
    write!(
        s,
        "guidance (fly): cycle {} s; end game {} s before tau_f; cut-off at {cutoff}",
        g.cycle_s, g.endgame_s
    )?;
    if liftoff {
        write!(s, "; first stage {first}")?;
    }
    writeln!(s)
}
