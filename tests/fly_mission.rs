//! The `[guidance]` table of a mission file: defaults, and each mistake reported with the
//! file, line and column, the dotted key and the valid range (as tests/mission_errors.rs).

use ascent::error::InputError;
use ascent::mission::{load_mission, CutoffRule, FirstStageGuidance, Mission};
use std::path::{Path, PathBuf};

const MISSION: &str = r#"name = "test"
vehicle = "vehicle.toml"

[target]
kind = "four"
insertion_altitude_km = 185.2
eccentricity = 0.0
inclination_deg = 51.6
"#;

/// Write `mission.toml` (with `[guidance]` body `guidance`) and the generic vehicle into
/// a fresh directory and load it.
fn load(tag: &str, guidance: &str) -> Result<Mission, InputError> {
    let dir = std::env::temp_dir().join(format!("ascent-fly-mission-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let vehicle = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/vehicles/generic.toml");
    std::fs::copy(vehicle, dir.join("vehicle.toml")).unwrap();
    let text = format!("{MISSION}\n[guidance]\n{guidance}");
    std::fs::write(dir.join("mission.toml"), text).unwrap();
    let r = load_mission(&PathBuf::from(&dir).join("mission.toml"), &[]);
    let _ = std::fs::remove_dir_all(&dir);
    r
}

/// Line 11 holds the first key of `[guidance]` in the file `load` writes.
fn check(e: &InputError, location: &str, field: &str, fragment: &str) {
    assert!(e.file.ends_with("mission.toml"), "{e}");
    assert_eq!(
        (e.location.as_str(), e.field.as_str()),
        (location, field),
        "{e}"
    );
    assert!(
        e.message.contains(fragment),
        "`{}` lacks `{fragment}`",
        e.message
    );
}

#[test]
fn defaults() {
    let m = load("defaults", "").unwrap();
    let g = &m.guidance;
    assert_eq!((g.cycle_s, g.endgame_s), (1.0, 2.0));
    assert_eq!(g.cutoff, CutoffRule::Energy);
    assert_eq!(g.first_stage, FirstStageGuidance::ClosedLoop);
    let m = load(
        "set",
        "cycle_s = 0.5\nendgame_s = 0\ncutoff = \"time\"\nfirst_stage = \"open_loop\"\n",
    )
    .unwrap();
    assert_eq!((m.guidance.cycle_s, m.guidance.endgame_s), (0.5, 0.0));
    assert_eq!(m.guidance.cutoff, CutoffRule::Time);
}

#[test]
fn bad_values_name_key_and_range() {
    let e = load("cycle", "cycle_s = 0.0\n").unwrap_err();
    check(
        &e,
        ":11:11",
        "guidance.cycle_s",
        "expected a value in [0.01, 60] s, got 0",
    );
    let e = load("endgame", "endgame_s = -0.5\n").unwrap_err();
    check(
        &e,
        ":11:13",
        "guidance.endgame_s",
        "expected a value in [0, 60] s, got -0.5",
    );
    let e = load("cutoff", "cutoff = \"apogee\"\n").unwrap_err();
    check(
        &e,
        ":11:10",
        "guidance.cutoff",
        "unknown variant `apogee`, expected `energy` or `time`",
    );
    let e = load("first", "first_stage = \"closed\"\n").unwrap_err();
    check(
        &e,
        ":11:15",
        "guidance.first_stage",
        "expected `closed_loop` or `open_loop`",
    );
    let e = load("unknown", "cycle = 1.0\n").unwrap_err();
    check(&e, ":11:1", "guidance.cycle", "unknown field `cycle`");
}
