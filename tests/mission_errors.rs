//! Bad mission and vehicle files: each kind of mistake gives one error that names the
//! file, the line and column (when the value is in a file), the dotted key and the range
//! expected. Every case writes its files into a fresh temporary directory.

use ascent::error::InputError;
use ascent::mission::load_mission;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

const MISSION: &str = r#"name = "test"
vehicle = "vehicle.toml"

[target]
kind = "four"
insertion_altitude_km = 185.2
eccentricity = 0.0
inclination_deg = 51.6
"#;

/// A temporary directory holding `mission.toml` and `vehicle.toml`, removed on drop.
struct Case {
    dir: PathBuf,
}

impl Case {
    fn new(mission: &str, vehicle: &str) -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "ascent-mission-errors-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::SeqCst)
        ));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("mission.toml"), mission).unwrap();
        std::fs::write(dir.join("vehicle.toml"), vehicle).unwrap();
        Self { dir }
    }
    fn mission(&self) -> PathBuf {
        self.dir.join("mission.toml")
    }
    fn load(&self, set: &[&str]) -> Result<ascent::mission::Mission, InputError> {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        load_mission(&self.mission(), &set)
    }
}

impl Drop for Case {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn generic() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/vehicles/generic.toml");
    std::fs::read_to_string(p).unwrap()
}

/// Replace exactly one occurrence (so a test cannot silently edit nothing).
fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    text.replacen(from, to, 1)
}

/// Load a mission edited from MISSION and the generic vehicle edited as given.
fn mission_err(mission: &str) -> InputError {
    Case::new(mission, &generic())
        .load(&[])
        .expect_err("must be rejected")
}

fn vehicle_err(vehicle: &str) -> InputError {
    Case::new(MISSION, vehicle)
        .load(&[])
        .expect_err("must be rejected")
}

/// ":line:column" of `value` inside the one occurrence of `context` in `text`.
fn at(text: &str, context: &str, value: &str) -> String {
    assert_eq!(
        text.matches(context).count(),
        1,
        "`{context}` must occur once"
    );
    let offset = text.find(context).unwrap() + context.find(value).expect("value inside context");
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |k| k + 1) + 1;
    format!(":{line}:{col}")
}

/// Assert file name, location, field and message fragments.
fn check(e: &InputError, file: &str, location: &str, field: &str, fragments: &[&str]) {
    assert!(
        e.file.ends_with(file),
        "file {} should end with {file} ({e})",
        e.file
    );
    assert_eq!(e.location, location, "{e}");
    assert_eq!(e.field, field, "{e}");
    for f in fragments {
        assert!(
            e.message.contains(f),
            "message `{}` should contain `{f}`",
            e.message
        );
    }
}

#[test]
fn base_case_is_valid() {
    let m = Case::new(MISSION, &generic()).load(&[]).unwrap();
    assert_eq!(m.name, "test");
}

#[test]
fn unknown_key_in_mission_and_vehicle() {
    let e = mission_err(&edit(MISSION, "eccentricity = 0.0", "eccentricty = 0.0"));
    check(
        &e,
        "mission.toml",
        ":7:1",
        "target.eccentricty",
        &["unknown field `eccentricty`", "`eccentricity`"],
    );
    let v = edit(
        &generic(),
        "min_throttle = 0.4",
        "min_throttle = 0.4\nmax_throttle = 1.0",
    );
    let e = vehicle_err(&v);
    check(
        &e,
        "vehicle.toml",
        &at(&v, "max_throttle", "m"),
        "limits.max_throttle",
        &["unknown field `max_throttle`"],
    );
    let e = mission_err(&format!("{MISSION}\n[endo]\nsolver = \"fpi\"\nnodez = 3\n"));
    check(
        &e,
        "mission.toml",
        ":12:1",
        "endo.nodez",
        &["unknown field"],
    );
}

#[test]
fn wrong_type_and_missing_field() {
    let e = mission_err(&edit(
        MISSION,
        "eccentricity = 0.0",
        "eccentricity = \"zero\"",
    ));
    check(
        &e,
        "mission.toml",
        ":7:16",
        "target.eccentricity",
        &["expected a number, got"],
    );
    let e = mission_err(&edit(MISSION, "kind = \"four\"\n", ""));
    check(
        &e,
        "mission.toml",
        ":4:1",
        "target.kind",
        &["missing field `kind`"],
    );
    let e = mission_err(&edit(MISSION, "kind = \"four\"", "kind = \"six\""));
    check(
        &e,
        "mission.toml",
        ":5:8",
        "target.kind",
        &["expected one of `four`, `five`, `elements`"],
    );
    let e = mission_err(&format!("{MISSION}\n[endo]\nnodes = 10.5\n"));
    check(
        &e,
        "mission.toml",
        ":11:9",
        "endo.nodes",
        &["expected a whole number >= 0"],
    );
}

#[test]
fn toml_syntax_error_has_line_and_column() {
    let e = mission_err(&edit(MISSION, "[target]", "[target"));
    check(&e, "mission.toml", ":4:8", "", &["expected `]`"]);
}

#[test]
fn thrust_mass_flow_and_propellant_must_be_positive() {
    let v = edit(
        &generic(),
        "vacuum_thrust_n = 2303000.0",
        "vacuum_thrust_n = -2303000.0",
    );
    let e = vehicle_err(&v);
    check(
        &e,
        "vehicle.toml",
        &at(&v, "= -2303000.0", "-"),
        "segments[0].vacuum_thrust_n",
        &["(0, 1e8] N", "got -2303000"],
    );
    let v = edit(
        &generic(),
        "mass_flow_kg_s = 183.33",
        "mass_flow_kg_s = 0.0",
    );
    let e = vehicle_err(&v);
    check(
        &e,
        "vehicle.toml",
        &at(&v, "mass_flow_kg_s = 0.0", "0.0"),
        "segments[1].mass_flow_kg_s",
        &["(0, 100000] kg/s", "got 0"],
    );
    let v = edit(
        &generic(),
        "propellant_kg = 6000.0",
        "propellant_kg = -6000.0",
    );
    let e = vehicle_err(&v);
    check(
        &e,
        "vehicle.toml",
        &at(&v, "= -6000.0", "-"),
        "segments[2].propellant_kg",
        &["(0, 1e7] kg", "got -6000"],
    );
    let v = edit(
        &generic(),
        "liftoff_mass_kg = 122176.39",
        "liftoff_mass_kg = 80000.0",
    );
    let e = vehicle_err(&v);
    check(
        &e,
        "vehicle.toml",
        &at(&v, "= 80000.0", "8"),
        "liftoff_mass_kg",
        &["must exceed the total propellant", "87176.39"],
    );
}

#[test]
fn propellant_or_duration_exactly_one() {
    let v = edit(
        &generic(),
        "propellant_kg = 43008.0",
        "propellant_kg = 43008.0\nduration_s = 156.39",
    );
    let e = vehicle_err(&v);
    check(
        &e,
        "vehicle.toml",
        &at(&v, "duration_s = 156.39", "156"),
        "segments[0].duration_s",
        &["exactly one of propellant_kg and duration_s"],
    );
    let v = edit(&generic(), "propellant_kg = 43008.0\n", "");
    let e = vehicle_err(&v);
    check(
        &e,
        "vehicle.toml",
        &at(&v, "[[segments]]\nname = \"stage1\"", "["),
        "segments[0]",
        &["exactly one of propellant_kg"],
    );
}

#[test]
fn eccentricity_outside_zero_one() {
    for bad in ["1.0", "-0.1", "nan"] {
        let e = mission_err(&edit(
            MISSION,
            "eccentricity = 0.0",
            &format!("eccentricity = {bad}"),
        ));
        check(
            &e,
            "mission.toml",
            ":7:16",
            "target.eccentricity",
            &["[0, 0.99]"],
        );
    }
}

#[test]
fn unreachable_inclination_is_rejected_and_latitude_itself_is_accepted() {
    let e = mission_err(&edit(
        MISSION,
        "inclination_deg = 51.6",
        "inclination_deg = 20.0",
    ));
    check(
        &e,
        "mission.toml",
        ":8:19",
        "target.inclination_deg",
        &["[28.5, 151.5] deg", "20"],
    );
    let e = mission_err(&edit(
        MISSION,
        "inclination_deg = 51.6",
        "inclination_deg = 151.6",
    ));
    check(
        &e,
        "mission.toml",
        ":8:19",
        "target.inclination_deg",
        &["[28.5, 151.5] deg"],
    );
    let m = Case::new(
        &edit(MISSION, "inclination_deg = 51.6", "inclination_deg = 28.5"),
        &generic(),
    )
    .load(&[])
    .unwrap();
    assert_eq!(m.target.inclination_deg, 28.5);
    // From another site the bound moves with the latitude.
    let e = mission_err(&format!(
        "{}\n[site]\nlatitude_deg = 45.0\n",
        edit(MISSION, "inclination_deg = 51.6", "inclination_deg = 40.0")
    ));
    check(
        &e,
        "mission.toml",
        ":8:19",
        "target.inclination_deg",
        &["[45, 135] deg"],
    );
}

#[test]
fn insertion_altitude_below_80_km() {
    let e = mission_err(&edit(
        MISSION,
        "insertion_altitude_km = 185.2",
        "insertion_altitude_km = 79.9",
    ));
    check(
        &e,
        "mission.toml",
        ":6:25",
        "target.insertion_altitude_km",
        &["[80, 40000] km", "79.9"],
    );
    let ok = edit(
        MISSION,
        "insertion_altitude_km = 185.2",
        "insertion_altitude_km = 80.0",
    );
    assert!(Case::new(&ok, &generic()).load(&[]).is_ok());
}

#[test]
fn missing_vehicle_file_is_reported_on_the_vehicle_key() {
    let e = mission_err(&edit(MISSION, "vehicle.toml", "no-such-vehicle.toml"));
    check(
        &e,
        "mission.toml",
        ":2:11",
        "vehicle",
        &["cannot read vehicle file", "no-such-vehicle.toml"],
    );
}

#[test]
fn mismatched_table_lengths() {
    let bp = "atmospheric = true\nback_pressure = { altitude_m = [0.0, 1.0e4], delta_thrust_n = [-1.0e5] }";
    let v = edit(&generic(), "atmospheric = true", bp);
    let e = vehicle_err(&v);
    check(
        &e,
        "vehicle.toml",
        &at(&v, "delta_thrust_n = [-1.0e5]", "["),
        "segments[0].back_pressure.delta_thrust_n",
        &["expected 2 entries"],
    );
    let v = edit(
        &generic(),
        "num_powers = [0, 1, 2, 3]\n",
        "num_powers = [0, 1, 2]\n",
    );
    let e = vehicle_err(&v);
    check(
        &e,
        "vehicle.toml",
        &at(&v, "num = [0.01926187139583902", "["),
        "aero.ca1.num",
        &["expected 3 coefficients", "got 4"],
    );
    let wind =
        "\n[truth.wind]\naltitude_m = [0.0, 1000.0]\neast_mps = [1.0, 2.0]\nnorth_mps = [0.0]\n";
    let e = mission_err(&format!("{MISSION}{wind}"));
    check(
        &e,
        "mission.toml",
        ":13:13",
        "truth.wind.north_mps",
        &["expected 2 entries", "got 1"],
    );
}

#[test]
fn non_increasing_wind_altitudes() {
    let wind = "\n[truth.wind]\naltitude_m = [0.0, 1000.0, 1000.0]\neast_mps = [1.0, 2.0, 3.0]\nnorth_mps = [0.0, 0.0, 0.0]\n";
    let e = mission_err(&format!("{MISSION}{wind}"));
    check(
        &e,
        "mission.toml",
        ":11:28",
        "truth.wind.altitude_m[2]",
        &["strictly increasing"],
    );
}

#[test]
fn unknown_segment_names() {
    let start = "\n[start]\ntime_s = 156.39\nposition_m = [1050585.542, -5525164.727, 3131540.353]\n\
                 velocity_mps = [1612.9474, 606.5787, 1310.2094]\nmass_kg = 79168.39\nsegment = \"stage9\"\n";
    let e = mission_err(&format!("{MISSION}{start}"));
    check(
        &e,
        "mission.toml",
        ":15:11",
        "start.segment",
        &[
            "no segment \"stage9\"",
            "\"stage1\", \"stage2\", \"stage3\"",
        ],
    );
    let e = mission_err(&format!("{MISSION}\n[propellant_kg]\nstage_2 = 37168.39\n"));
    check(
        &e,
        "mission.toml",
        ":11:11",
        "propellant_kg.stage_2",
        &["no segment \"stage_2\""],
    );
}

#[test]
fn propellant_override_must_leave_mass() {
    let e = mission_err(&format!("{MISSION}\n[propellant_kg]\nstage2 = 90000.0\n"));
    check(
        &e,
        "mission.toml",
        ":10:1",
        "propellant_kg",
        &["must exceed the total propellant"],
    );
    let e = mission_err(&format!("{MISSION}\n[propellant_kg]\nstage2 = -1.0\n"));
    check(
        &e,
        "mission.toml",
        ":11:10",
        "propellant_kg.stage2",
        &["(0, 1e7] kg"],
    );
}

#[test]
fn start_state_checks() {
    let start = |mass: &str, used: &str| {
        format!(
            "{MISSION}\n[start]\ntime_s = 156.39\nposition_m = [1050585.542, -5525164.727, 3131540.353]\n\
             velocity_mps = [1612.9474, 606.5787, 1310.2094]\nmass_kg = {mass}\nsegment = \"stage2\"\n\
             propellant_used_kg = {used}\n"
        )
    };
    let e = mission_err(&start("40000.0", "0.0"));
    check(
        &e,
        "mission.toml",
        ":14:11",
        "start.mass_kg",
        &["(44168.39, 122176.39] kg"],
    );
    let e = mission_err(&start("79168.39", "38168.39"));
    check(
        &e,
        "mission.toml",
        ":16:22",
        "start.propellant_used_kg",
        &["[0, 38168.39) kg"],
    );
    let low = start("79168.39", "0.0").replace(
        "[1050585.542, -5525164.727, 3131540.353]",
        "[6000000.0, 0.0, 0.0]",
    );
    let e = mission_err(&low);
    check(
        &e,
        "mission.toml",
        ":12:14",
        "start.position_m",
        &["|r| in [6378137, 46378137] m"],
    );
}

#[test]
fn raan_rules_for_four_and_five() {
    let e = mission_err(&edit(MISSION, "kind = \"four\"", "kind = \"five\""));
    check(
        &e,
        "mission.toml",
        ":4:1",
        "target.raan_deg",
        &["kind = \"five\" needs raan_deg"],
    );
    let e = mission_err(&format!("{MISSION}raan_deg = -104.0\n"));
    check(
        &e,
        "mission.toml",
        ":9:12",
        "target.raan_deg",
        &["kind = \"four\" leaves the node free"],
    );
}

#[test]
fn model_specific_keys() {
    let e = mission_err(&format!(
        "{MISSION}\n[atmosphere]\nmodel = \"exponential\"\nrho0_kg_m3 = 1.2\n"
    ));
    check(
        &e,
        "mission.toml",
        ":10:1",
        "atmosphere.scale_height_m",
        &["needs scale_height_m (m)"],
    );
    let e = mission_err(&format!(
        "{MISSION}\n[atmosphere]\nscale_height_m = 7000.0\n"
    ));
    check(
        &e,
        "mission.toml",
        ":11:18",
        "atmosphere.scale_height_m",
        &["belongs to model = \"exponential\""],
    );
    let v = edit(
        &generic(),
        "mach_clamp = 10.0",
        "mach_clamp = 10.0\ncd = 0.3",
    );
    let e = vehicle_err(&v);
    check(
        &e,
        "vehicle.toml",
        &at(&v, "cd = 0.3", "0"),
        "aero.cd",
        &["belongs to model = \"drag_only\""],
    );
    let e = mission_err(&format!("{MISSION}\n[vacuum]\nseries_terms = 8\n"));
    check(
        &e,
        "mission.toml",
        ":11:16",
        "vacuum.series_terms",
        &["only to coast_method = \"series\""],
    );
}

#[test]
fn segment_structure() {
    let v = generic();
    let w = edit(
        &v,
        "burn = \"depletion\"\natmospheric = false",
        "burn = \"free\"\natmospheric = false",
    );
    let e = vehicle_err(&w);
    check(
        &e,
        "vehicle.toml",
        &at(&w, "burn = \"free\"\natmospheric = false\n\n#", "\""),
        "segments[1].burn",
        &["only the last segment may have burn = \"free\""],
    );
    let w = edit(
        &v,
        "burn = \"free\"\natmospheric = false",
        "burn = \"free\"\natmospheric = true",
    );
    let e = vehicle_err(&w);
    check(
        &e,
        "vehicle.toml",
        &at(&w, "burn = \"free\"\natmospheric = true", "true"),
        "segments[2].atmospheric",
        &["must all come before"],
    );
    let w = edit(&v, "name = \"stage3\"", "name = \"stage2\"");
    let e = vehicle_err(&w);
    check(
        &e,
        "vehicle.toml",
        &at(&w, "name = \"stage2\"\nvacuum_thrust_n = 115150.0", "\""),
        "segments[2].name",
        &["already used by segments[1]"],
    );
}

#[test]
fn denominator_pole_is_rejected() {
    // Flipping the sign of the constant term puts a pole at Ma = 0.
    let v = edit(
        &generic(),
        "den = [1.0, -1.809629011543758",
        "den = [-1.0, -1.809629011543758",
    );
    let e = vehicle_err(&v);
    check(
        &e,
        "vehicle.toml",
        &at(&v, "den = [-1.0", "["),
        "aero.ca0.den",
        &["must stay positive on [0, 10]"],
    );
}

#[test]
fn errors_from_set_name_the_override() {
    let case = Case::new(MISSION, &generic());
    let e = case.load(&["target.eccentricity=1.5"]).unwrap_err();
    check(
        &e,
        "mission.toml",
        "",
        "target.eccentricity",
        &["[0, 0.99]", "(from --set target.eccentricity=1.5)"],
    );
    let e = case.load(&["target.inclination=51.6"]).unwrap_err();
    check(
        &e,
        "mission.toml",
        "",
        "target.inclination",
        &[
            "unknown field `inclination`",
            "--set target.inclination=51.6",
        ],
    );
    let e = case.load(&["planets.mu_m3_s2=1"]).unwrap_err();
    check(
        &e,
        "mission.toml",
        "",
        "planets",
        &["unknown field `planets`"],
    );
    let e = case.load(&["vehicle.segments[0].thrust_n=1"]).unwrap_err();
    check(
        &e,
        "vehicle.toml",
        "",
        "segments[0].thrust_n",
        &["unknown field `thrust_n`"],
    );
    let e = case.load(&["name.first=1"]).unwrap_err();
    check(
        &e,
        "--set",
        "",
        "name.first",
        &["`name` is a string, not a table"],
    );
    let e = case.load(&["target.kind"]).unwrap_err();
    check(&e, "--set", "", "target.kind", &["expected KEY=VALUE"]);
    let e = case.load(&["target..kind=four"]).unwrap_err();
    check(&e, "--set", "", "target..kind", &["dotted key path"]);
    let e = case.load(&["endo.solver=newton"]).unwrap_err();
    check(
        &e,
        "mission.toml",
        "",
        "endo.solver",
        &["unknown variant `newton`, expected `fpi` or `fd`"],
    );
}

#[test]
fn display_names_file_location_field_and_range() {
    let e = mission_err(&edit(MISSION, "eccentricity = 0.0", "eccentricity = 1.0"));
    let text = e.to_string();
    assert!(
        text.ends_with(
            "mission.toml:7:16: target.eccentricity: expected an eccentricity in [0, 0.99], got 1"
        ),
        "{text}"
    );
}
