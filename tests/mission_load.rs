//! Valid mission and vehicle files: the shipped files resolve to the dissertation's
//! numbers (Table 6.1, Appendix B, docs/model.md), defaults are applied, and `--set`
//! overrides reach the value they name.

use ascent::mission::{
    load_mission, load_vehicle, CoastMethod, EndoSolver, GravityReference, Mission, Start,
    TargetKind,
};
use ascent::model::aero::AeroModel;
use ascent::model::atmosphere::Atmosphere;
use ascent::model::frames::AeroFrame;
use ascent::model::vehicle::BurnLength;
use std::path::{Path, PathBuf};

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("missions")
        .join(name)
}

fn mission(name: &str, set: &[&str]) -> Mission {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    load_mission(&shipped(name), &set).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn generic_vehicle_is_table_6_1() {
    let v = load_vehicle(&shipped("vehicles/generic.toml"), &[]).unwrap();
    assert_eq!(v.name, "generic");
    assert_eq!(v.liftoff_mass_kg, 122176.39);
    assert_eq!(v.reference_area_m2, 149.388);
    let rows: Vec<(f64, f64, f64, bool, BurnLength)> = v
        .segments
        .iter()
        .map(|s| {
            (
                s.vacuum_thrust_n,
                s.mass_flow_kg_s,
                s.propellant_kg,
                s.atmospheric,
                s.burn,
            )
        })
        .collect();
    assert_eq!(
        rows,
        vec![
            (2303000.0, 275.0, 43008.0, true, BurnLength::Depletion),
            (1535333.33, 183.33, 38168.39, false, BurnLength::Depletion),
            (115150.0, 13.75, 6000.0, false, BurnLength::Free),
        ]
    );
    assert!(v
        .segments
        .iter()
        .all(|s| s.jettison_kg == 0.0 && s.back_pressure.is_none()));
    // Sec. 6.2: 79 168.39 kg at the start of stage 2, 41 000 kg at the start of stage 3.
    assert!((v.mass_at_segment_start_kg(1) - 79168.39).abs() < 1e-9);
    assert!((v.mass_at_segment_start_kg(2) - 41000.0).abs() < 1e-9);
    // Table 6.1 burn times: 156.39 s and 208.19 s (to the printed 2 decimals, rounding down).
    assert!((v.segments[0].full_throttle_burn_s() - 156.39).abs() < 0.005);
    assert!((v.segments[1].full_throttle_burn_s() - 208.19).abs() < 0.01);
    assert_eq!(v.limits.nominal, 1.0);
    assert_eq!(v.limits.min, 0.4);
    assert_eq!(v.limits.max_dynamic_pressure_pa, Some(18194.0));
    assert_eq!(v.limits.max_axial_accel_mps2, Some(4.0 * 9.80665));
}

#[test]
fn generic_aero_is_appendix_b() {
    let v = load_vehicle(&shipped("vehicles/generic.toml"), &[]).unwrap();
    let AeroModel::Rational(r) = &v.aero else {
        panic!("rational aero expected")
    };
    assert_eq!(r.mach_clamp, 10.0);
    // Powers of Eqs. 8.43-8.48: CA1 and CN1 use all powers, the others even powers;
    // CN0's denominator goes to Ma^10; every denominator starts with 1.0.
    assert_eq!(r.ca0.num_powers, vec![0, 2, 4, 6, 8]);
    assert_eq!(r.ca1.num_powers, vec![0, 1, 2, 3]);
    assert_eq!(r.ca1.den_powers, vec![0, 1, 2, 3, 4]);
    assert_eq!(r.ca2.num_powers, vec![0, 2, 4, 6]);
    assert_eq!(r.cn0.den_powers, vec![0, 2, 4, 6, 8, 10]);
    assert_eq!(r.cn1.num_powers, vec![0, 1, 2, 3, 4]);
    assert_eq!(r.cn2.den_powers, vec![0, 2, 4, 6, 8]);
    for fit in [&r.ca0, &r.ca1, &r.ca2, &r.cn0, &r.cn1, &r.cn2] {
        assert_eq!(fit.den[0], 1.0);
    }
    // Spot checks against Tables 8.1-8.6, first and last entries.
    assert_eq!(r.ca0.num[0], 0.1010592864758859);
    assert_eq!(r.ca1.den[4], -0.02122149396723018);
    assert_eq!(r.ca2.num[3], 0.4322170386496278);
    assert_eq!(r.cn0.den[5], -4.792601856211596e-05);
    assert_eq!(r.cn1.num[0], 3.21370924619896);
    assert_eq!(r.cn2.num[4], 0.004449787780680164);
}

#[test]
fn drag_only_vehicle_uses_the_rest_of_the_schema() {
    let v = load_vehicle(&shipped("vehicles/drag-only.toml"), &[]).unwrap();
    assert_eq!(v.aero, AeroModel::DragOnly { cd: 0.3 });
    assert_eq!(v.segments.len(), 4);
    assert_eq!(v.first_vacuum_segment(), 2);
    assert_eq!(v.segments[0].jettison_kg, 8000.0);
    let bp = v.segments[0].back_pressure.as_ref().unwrap();
    assert_eq!(bp.delta_thrust_n.len(), bp.altitude_m.len());
    // duration_s = 60 at 290 kg/s.
    assert!((v.segments[1].propellant_kg - 17400.0).abs() < 1e-9);
    assert_eq!(v.limits.min, 0.4);
    assert_eq!(v.limits.max_axial_accel_mps2, Some(5.0 * 9.80665));
}

#[test]
fn vacuum_missions_start_from_the_sec_6_2_state() {
    let m = mission("ch6-m1.toml", &[]);
    let Start::State(s) = &m.start else {
        panic!("given state expected")
    };
    assert_eq!(s.time_s, 156.39);
    assert_eq!(s.mass_kg, 79168.39);
    assert_eq!(m.vehicle.segments[s.segment].name, "stage2");
    assert_eq!(m.vehicle.segments[s.segment].propellant_kg, 38168.39);
    // Sec. 6.2: altitude 59.0767 km and speed 2164.76 m/s (printed to those digits).
    let h_km = (s.position_m.norm() - m.planet.radius_m) / 1000.0;
    assert!((h_km - 59.0767).abs() < 5e-4, "{h_km}");
    assert!((s.velocity_mps.norm() - 2164.76).abs() < 5e-3);
    assert_eq!(m.target.kind, TargetKind::Four);
    assert_eq!(m.target.insertion_altitude_km, 152.383325);
    assert_eq!(m.target.eccentricity, 0.005);
    let m2 = mission("ch6-m2.toml", &[]);
    assert_eq!(m2.target.kind, TargetKind::Five);
    assert_eq!(m2.target.raan_deg, Some(-104.0));
}

#[test]
fn liftoff_missions_load_37168_39_kg_in_stage_2() {
    for name in [
        "ch6-m3", "ch6-m4", "ch6-m5", "ch6-m6", "ch6-m7", "ch6-m8", "ch7-m1", "ch7-m2", "ch7-m3",
        "dogleg",
    ] {
        let m = mission(&format!("{name}.toml"), &[]);
        assert_eq!(m.start, Start::Liftoff, "{name}");
        assert_eq!(m.vehicle.segments[1].propellant_kg, 37168.39, "{name}");
        // 42 000 kg after stage 2 (Sec. 6.3) and 202.74 s at full throttle.
        assert!(
            (m.vehicle.mass_at_segment_start_kg(2) - 42000.0).abs() < 1e-9,
            "{name}"
        );
        assert!(
            (m.vehicle.segments[1].full_throttle_burn_s() - 202.74).abs() < 0.005,
            "{name}"
        );
    }
    let m = mission("ch7-m3.toml", &[]);
    let g = m.guess.unwrap();
    assert_eq!(
        (g.r1_km, g.v1_mps, g.gamma1_deg, g.inclination_deg),
        (45.0, 2200.0, 20.0, 36.0)
    );
}

#[test]
fn defaults_are_applied() {
    let m = mission("ch6-m3.toml", &[]);
    assert_eq!(m.planet, ascent::model::planet::Planet::default());
    assert_eq!(m.site, ascent::model::planet::LaunchSite::default());
    assert_eq!(m.atmosphere, Atmosphere::Us76);
    assert!(m.vacuum.coast);
    assert_eq!(m.vacuum.coast_method, CoastMethod::Universal);
    assert_eq!(m.vacuum.gravity_reference, GravityReference::AlongPath);
    assert_eq!(
        (
            m.vacuum.milne_panels,
            m.vacuum.tolerance,
            m.vacuum.max_iterations
        ),
        (4, 1e-10, 50)
    );
    assert_eq!(
        (m.endo.solver, m.endo.nodes, m.endo.q_limit),
        (EndoSolver::Fpi, 100, true)
    );
    assert_eq!(m.guess, None);
    let t = &m.truth;
    assert_eq!(
        (
            t.thrust_scale,
            t.mass_flow_scale,
            t.density_scale,
            t.aero_scale
        ),
        (1.0, 1.0, 1.0, 1.0)
    );
    assert_eq!(
        (t.rel_tol, t.abs_tol, t.wind.is_none()),
        (1e-10, 1e-12, true)
    );
    assert_eq!(m.guidance.cycle_s, 1.0);
    assert_eq!(m.guidance.junction_tolerance, 1e-7);
    assert_eq!(m.aero_frame, AeroFrame::HeadsUp);
    assert!(!m.target.descending);
    assert!(m.file.ends_with("missions/ch6-m3.toml"));
}

#[test]
fn overrides_reach_their_keys() {
    let m = mission(
        "ch6-m3.toml",
        &[
            "target.insertion_altitude_km=285.2",
            "endo.solver=fd",
            "vacuum.coast_method=series",
            "vacuum.gravity_reference={ radius_km = 6600.0 }",
            "truth.thrust_scale=1.02",
            "truth.wind={ altitude_m = [0.0, 1e4], east_mps = [5.0, 20.0], north_mps = [0.0, -3.0] }",
            "atmosphere.model=exponential",
            "atmosphere.rho0_kg_m3=1.225",
            "atmosphere.scale_height_m=7200",
            "atmosphere.temperature_k=288.15",
            "propellant_kg.stage3=5000",
            "vehicle.limits.min_throttle=0.5",
            "vehicle.segments[0].mass_flow_kg_s=280",
            "name=renamed",
        ],
    );
    assert_eq!(m.target.insertion_altitude_km, 285.2);
    assert_eq!(m.endo.solver, EndoSolver::Fd);
    assert_eq!(m.vacuum.coast_method, CoastMethod::Series { terms: 8 });
    assert_eq!(
        m.vacuum.gravity_reference,
        GravityReference::Fixed { radius_m: 6.6e6 }
    );
    assert_eq!(m.truth.thrust_scale, 1.02);
    assert_eq!(m.truth.wind.as_ref().unwrap().at(5000.0), (12.5, -1.5));
    assert_eq!(
        m.atmosphere,
        Atmosphere::Exponential {
            rho0_kg_m3: 1.225,
            scale_height_m: 7200.0,
            temperature_k: 288.15
        }
    );
    assert_eq!(m.vehicle.segments[2].propellant_kg, 5000.0);
    assert_eq!(m.vehicle.segments[1].propellant_kg, 37168.39);
    assert_eq!(m.vehicle.limits.min, 0.5);
    assert_eq!(m.vehicle.segments[0].mass_flow_kg_s, 280.0);
    assert_eq!(m.name, "renamed");
    // Later overrides win; array elements can be set by index.
    let m = mission(
        "ch6-m1.toml",
        &[
            "endo.nodes=60",
            "endo.nodes=40",
            "start.position_m.0=1050000",
        ],
    );
    assert_eq!(m.endo.nodes, 40);
    let Start::State(s) = &m.start else { panic!() };
    assert_eq!(s.position_m.x, 1050000.0);
}

#[test]
fn the_vehicle_file_itself_can_be_replaced() {
    let drag = shipped("vehicles/drag-only.toml");
    let set = format!("vehicle={}", drag.display());
    let m = mission("ch6-m5.toml", &[&set, "propellant_kg={}"]);
    assert_eq!(m.vehicle.name, "drag-only demo");
    assert_eq!(m.vehicle.aero, AeroModel::DragOnly { cd: 0.3 });
}

#[test]
fn the_example_in_the_docs_is_valid() {
    let doc = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/mission-format.md"),
    )
    .unwrap();
    let start = doc.find("## Example").unwrap();
    let block = &doc[start..];
    let body = &block[block.find("```toml\n").unwrap() + 8..];
    let body = &body[..body.find("```").unwrap()];
    let dir = std::env::temp_dir().join(format!("ascent-mission-doc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("example.toml");
    std::fs::write(&path, body).unwrap();
    let set = format!("vehicle={}", shipped("vehicles/generic.toml").display());
    let m = load_mission(&path, &[set]);
    let _ = std::fs::remove_dir_all(&dir);
    let m = m.unwrap();
    assert_eq!(m.target.insertion_altitude_km, 185.2);
    assert_eq!(m.guess.unwrap().r1_km, 60.0);
}

/// `[model] aero_frame` selects the convention for alpha and 1_n; other values are errors
/// that list the accepted ones.
#[test]
fn aero_frame_is_read_from_the_model_table() {
    let m = mission("ch6-m3.toml", &["model.aero_frame=zero_sideslip"]);
    assert_eq!(m.aero_frame, AeroFrame::ZeroSideslip);
    let m = mission("ch6-m3.toml", &["model.aero_frame=heads_up"]);
    assert_eq!(m.aero_frame, AeroFrame::HeadsUp);
    let e = load_mission(
        &shipped("ch6-m3.toml"),
        &["model.aero_frame=rolled".to_string()],
    )
    .expect_err("unknown frame");
    let text = e.to_string();
    assert!(
        text.contains("rolled") && text.contains("heads_up") && text.contains("zero_sideslip"),
        "{text}"
    );
}
