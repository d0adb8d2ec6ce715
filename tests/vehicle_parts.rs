//! Vehicles described as parts (`[[parts]]`) give the thrust segments the solvers fly.

use ascent::mission::load_vehicle;
use std::path::PathBuf;

fn path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

#[test]
fn the_generic_vehicle_as_parts_gives_its_segments() {
    let segs = load_vehicle(&path("missions/vehicles/generic.toml"), &[]).unwrap();
    let parts = load_vehicle(&path("tests/data/generic-parts.toml"), &[]).unwrap();
    assert!((parts.liftoff_mass_kg - segs.liftoff_mass_kg).abs() < 1e-9);
    assert_eq!(parts.segments.len(), segs.segments.len());
    for (a, b) in parts.segments.iter().zip(&segs.segments) {
        assert_eq!(a.name, b.name);
        assert_eq!(a.vacuum_thrust_n, b.vacuum_thrust_n);
        assert_eq!(a.mass_flow_kg_s, b.mass_flow_kg_s);
        assert!(
            (a.propellant_kg - b.propellant_kg).abs() < 1e-9 * b.propellant_kg,
            "{a:?} {b:?}"
        );
        assert_eq!(a.jettison_kg, b.jettison_kg);
        assert_eq!(a.burn, b.burn);
        assert_eq!(a.atmospheric, b.atmospheric);
    }
    assert_eq!(parts.aero, segs.aero);
}

#[test]
fn isp_sets_the_mass_flow_with_standard_gravity() {
    // mdot = T / (g0 Isp), g0 = 9.80665 m/s^2: 2303000 N at 853.98... s is 275 kg/s.
    let isp = 2_303_000.0 / (275.0 * 9.806_65);
    let set = [format!(
        "vehicle.parts[0].engines[0]={{ vacuum_thrust_n = 2303000.0, isp_s = {isp:.17} }}"
    )];
    let m = ascent::mission::load_mission(&path("tests/data/generic-parts-mission.toml"), &set)
        .unwrap();
    assert!((m.vehicle.segments[0].mass_flow_kg_s - 275.0).abs() < 1e-9);
}

#[test]
fn bad_parts_are_named_errors() {
    let cases: [(&str, &str); 5] = [
        (
            "vehicle.parts[1].ignite={ after = \"nope\" }",
            "parts[1].ignite.after",
        ),
        (
            "vehicle.parts[0].engines[0]={ vacuum_thrust_n = 1.0 }",
            "parts[0].engines[0]",
        ),
        ("vehicle.parts[1].ignite={ time_s = 400.0 }", "parts"),
        ("vehicle.parts[0].burn=\"free\"", "parts"),
        ("vehicle.liftoff_mass_kg=1000.0", "liftoff_mass_kg"),
    ];
    for (set, field) in cases {
        let e = ascent::mission::load_mission(
            &path("tests/data/generic-parts-mission.toml"),
            &[set.to_string()],
        )
        .expect_err(set)
        .to_string();
        assert!(e.contains(field), "{set}: {e}");
    }
}
