//! Dog-leg ascents (issue 14, item 7): `missions/dogleg.toml` fixes the node and the
//! argument of perigee so that the target plane passes 3.16 deg south of the site at
//! lift-off; the vehicle turns its plane in flight. Planned from the defaults (no
//! `[guess]`) with FD and FPI, its cost against the in-plane launch (the same orbit with
//! the node and argp free), a wider dog-leg that only the continuation on the node
//! (`junction::node_continuation`) plans, one beyond the vehicle, and `ascent fly`.

mod common;
use ascent::app::plan::plan;
use ascent::endo::problem::ThrustHistory;
use ascent::junction::input::JunctionInput;
use ascent::junction::{plan_with_history, JunctionError};
use ascent::mission::{Mission, OrbitElement};
use ascent::output::summary::Insertion;
use nalgebra::Vector3;

/// The orbit normal of an insertion (unit).
fn normal(ins: &Insertion) -> Vector3<f64> {
    let (i, o) = (ins.inclination_deg.to_radians(), ins.raan_deg.to_radians());
    Vector3::new(o.sin() * i.sin(), -o.cos() * i.sin(), i.cos())
}

/// The mission's elements reached to within the precision of a converged plan.
fn assert_on_target(tag: &str, m: &Mission, ins: &Insertion) {
    let t = &m.target;
    let a_km = (m.planet.radius_m / 1e3 + t.insertion_altitude_km) / (1.0 - t.eccentricity);
    assert!(
        (ins.semi_major_axis_km - a_km).abs() < 1e-3,
        "{tag}: {ins:?}"
    );
    assert!(
        (ins.eccentricity - t.eccentricity).abs() < 1e-8,
        "{tag}: {ins:?}"
    );
    assert!(
        (ins.inclination_deg - t.inclination_deg).abs() < 1e-6,
        "{tag}: {ins:?}"
    );
    assert!(
        (ins.raan_deg - t.raan_deg.unwrap()).abs() < 1e-6,
        "{tag}: {ins:?}"
    );
    assert!(
        (ins.arg_perigee_deg - t.arg_perigee_deg.unwrap()).abs() < 1e-5,
        "{tag}: {ins:?}"
    );
}

/// The same orbit with the node and argp free: the best in-plane launch.
fn in_plane(m: &Mission) -> Mission {
    let mut m = m.clone();
    m.target.elements = vec![
        OrbitElement::SemiMajorAxis,
        OrbitElement::Eccentricity,
        OrbitElement::Inclination,
    ];
    m.target.raan_deg = None;
    m.target.arg_perigee_deg = None;
    m
}

#[test]
fn the_dogleg_plans_from_the_defaults_with_fd_and_fpi_and_costs_its_plane_change() {
    let base = common::mission("dogleg", &[]);
    assert!(base.guess.is_none(), "planned from the default guess");
    let off = ascent::vacuum::liftoff::site_offset_rad(&base.planet, &base.site, &base.target)
        .unwrap()
        .to_degrees();
    assert!((off - 3.157).abs() < 1e-3, "site offset {off} deg");
    let mut masses = Vec::new();
    for solver in ["fd", "fpi"] {
        let set = format!("endo.solver={solver}");
        let m = common::mission("dogleg", &[&set]);
        let out = plan(&m).unwrap_or_else(|e| panic!("{solver}: {e}"));
        assert!(out.summary.converged);
        assert_on_target(solver, &m, &out.summary.insertion);
        let inplane = plan(&in_plane(&m)).unwrap_or_else(|e| panic!("{solver} in-plane: {e}"));
        let (dog, flat) = (out.summary.final_mass_kg, inplane.summary.final_mass_kg);
        // The plane change: the angle between the target plane and the one the node-free
        // optimum picks (its node -105.11 deg).
        let turn = normal(&out.summary.insertion)
            .angle(&normal(&inplane.summary.insertion))
            .to_degrees();
        eprintln!(
            "{solver}: dog-leg {dog:.3} kg, in-plane {flat:.3} kg (node {:.3} deg), cost {:.3} kg, plane change {turn:.3} deg",
            inplane.summary.insertion.raan_deg,
            flat - dog
        );
        // Measured (FD and FPI alike): dog-leg 38577.097 kg, in-plane 39152.466 kg,
        // cost 575.37 kg, plane change 3.132 deg. Pinned to 0.05 kg: a change of the
        // vacuum model moves them (re-measured when the vacuum arcs moved to the flown
        // junction state: 38576.929 / 39152.334 kg from the grid's x(tau_1); and when they
        // moved to the true field along the path: 38558.558 / 39141.222 kg, 3.137 deg with
        // linear gravity per arc).
        assert!((dog - 38577.097).abs() < 0.05, "{solver}: {dog}");
        assert!((flat - 39152.466).abs() < 0.05, "{solver}: {flat}");
        assert!((turn - 3.132).abs() < 2e-3, "{solver}: {turn}");
        masses.push(dog);
    }
    assert!((masses[0] - masses[1]).abs() < 0.01, "FD vs FPI {masses:?}");
}

/// Node 12.1 deg east of the site's plane (the target plane 9.4 deg south of the site):
/// the cold start's first vacuum solve finds the target out of reach from the lift-off
/// guess's x(tau_1), which flies stage 1 in the site's plane; the continuation on the node
/// plans it.
#[test]
fn a_wide_dogleg_needs_the_continuation_on_the_node() {
    let m = common::mission("dogleg", &["endo.solver=fd", "target.raan_deg=-94"]);
    let input = JunctionInput::from_mission(&m);
    let (history, _) = ThrustHistory::full_throttle(&input.endo).expect("history");
    let direct = plan_with_history(&input, history, &input.options, None);
    assert!(
        matches!(direct, Err(JunctionError::Vacuum { iteration: 0, .. })),
        "{direct:?}"
    );
    let out = plan(&m).unwrap_or_else(|e| panic!("{e}"));
    assert_on_target("raan -94", &m, &out.summary.insertion);
    // Measured: 36265.800 kg (36265.598 kg from the grid's x(tau_1), 36172.155 kg with
    // linear gravity per arc).
    assert!(
        (out.summary.final_mass_kg - 36265.800).abs() < 0.05,
        "{}",
        out.summary.final_mass_kg
    );
}

/// Node 14.1 deg east: beyond the vehicle. The continuation stops at -93.5 deg,
/// and says why: the propellant shortfall there.
#[test]
fn a_dogleg_beyond_the_vehicle_says_how_far_it_got_and_why() {
    let m = common::mission("dogleg", &["endo.solver=fd", "target.raan_deg=-92"]);
    let e = plan(&m).expect_err("out of reach");
    let text = e.to_string();
    assert!(
        text.contains("continuation on the node (dog-leg)"),
        "{text}"
    );
    assert!(text.contains("stopped at -93.5"), "{text}");
    assert!(text.contains("out of reach"), "{text}");
    assert!(text.contains("kg short"), "{text}");
}

#[test]
fn check_says_where_the_target_plane_passes_the_site() {
    let path = common::cli::shipped("dogleg");
    let o = common::cli::run(&["check", path.to_str().unwrap()]);
    let (out, err) = common::cli::text(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        out.contains("dog-leg: the target plane passes 3.1573 deg south of the site at lift-off"),
        "{out}"
    );
    assert!(out.contains("-106.0892 deg"), "{out}");
}

/// `ascent fly` (FD, closed loop from lift-off) lands on the dog-leg's orbit. Measured:
/// 1154 cycles, none failed, 38556.36 kg (11 kg below the plan: the q-limited first
/// stage re-planned in flight), every element within the insertion tolerances by
/// orders of magnitude (de 1.5e-11, dOmega 1.4e-11 deg).
#[test]
fn fly_reaches_the_dogleg_orbit() {
    let dir = common::cli::tmpdir("fly");
    let path = common::cli::shipped("dogleg");
    let o = common::cli::run(&[
        "fly",
        path.to_str().unwrap(),
        "--set",
        "endo.solver=fd",
        "-o",
        dir.to_str().unwrap(),
    ]);
    let (out, err) = common::cli::text(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    // The summary line gives the errors of the constrained elements (the insertion point
    // is free: no dr, dV, dgamma).
    assert!(
        out.contains("delta_a_m ") && out.contains("delta_argp_deg ") && !out.contains("NaN"),
        "{out}"
    );
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["outcome"]["orbit_reached"], true, "{s}");
    let ins = &s["insertion"];
    assert!(
        (ins["raan_deg"].as_f64().unwrap() + 101.11).abs() < 1e-3,
        "{ins}"
    );
    assert!(
        (ins["arg_perigee_deg"].as_f64().unwrap() - 85.5).abs() < 0.1,
        "{ins}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
