//! Parts dropped at a flight condition (a fairing at an altitude, or when the dynamic
//! pressure has fallen below a value): the planner places the drop where its own flight
//! meets the condition (`ascent::app::drops`), and the plan is then the plan of a vehicle
//! that drops the part at that time.

mod common;

use ascent::app::plan::{plan, PlanOutput};
use ascent::mission::{load_mission, Mission};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Delta III (missions/delta3.toml) with a 900 kg fairing dropped by `drop` (TOML), in a
/// fresh directory: the mission file's path.
fn delta3_with_fairing(dir: &Path, drop: &str) -> PathBuf {
    let vehicle = std::fs::read_to_string(root().join("missions/vehicles/delta3.toml")).unwrap();
    let fairing =
        format!("[[parts]]\nname = \"fairing\"\ndry_mass_kg = 900.0\ndrop = {drop}\n\n[aero]");
    std::fs::write(
        dir.join("vehicle.toml"),
        vehicle.replacen("[aero]", &fairing, 1),
    )
    .unwrap();
    let mission = std::fs::read_to_string(root().join("missions/delta3.toml")).unwrap();
    let path = dir.join("mission.toml");
    std::fs::write(
        &path,
        mission.replacen("vehicles/delta3.toml", "vehicle.toml", 1),
    )
    .unwrap();
    path
}

fn tempdir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ascent-drops-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn load(path: &Path, set: &[&str]) -> Mission {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    load_mission(path, &set).unwrap()
}

/// The FD plan of a mission file.
fn plan_fd(path: &Path) -> PlanOutput {
    plan(&load(path, &["endo.solver=\"fd\""])).unwrap()
}

#[test]
fn an_altitude_drop_is_the_time_drop_at_the_time_it_finds() {
    let dir = tempdir("alt");
    let cond = plan_fd(&delta3_with_fairing(&dir, "{ altitude_m = 110000.0 }"));
    let drops = &cond.summary.events.condition_drops;
    assert_eq!(drops.len(), 1);
    let d = &drops[0];
    // Placed within 1 ms of the crossing, at ~600 m/s of climb: within 1 m of 110 km.
    assert!((d.altitude_m - 110_000.0).abs() < 1.0, "{d:?}");
    let fixed_point = cond.summary.solvers.last().unwrap();
    assert_eq!(fixed_point.name, "condition drops");
    assert!(fixed_point.residual_norm <= ascent::app::drops::DROP_TIME_TOL_S);
    // Delta III flies at full throttle, so the flown time is the full-throttle timeline's:
    // the same fairing given { time_s = t } is the same plan.
    let timed = plan_fd(&delta3_with_fairing(
        &dir,
        &format!("{{ time_s = {:.9} }}", d.t_s),
    ));
    assert!(timed.summary.events.condition_drops.is_empty());
    assert!(
        (cond.summary.final_mass_kg - timed.summary.final_mass_kg).abs() < 1e-3,
        "{} vs {}",
        cond.summary.final_mass_kg,
        timed.summary.final_mass_kg
    );
    // The fairing costs mass, more the longer it is carried.
    let higher = plan_fd(&delta3_with_fairing(&dir, "{ altitude_m = 140000.0 }"));
    let bare = plan_fd(&root().join("missions/delta3.toml"));
    let (m110, m140) = (cond.summary.final_mass_kg, higher.summary.final_mass_kg);
    assert!(
        m140 < m110 && m110 < bare.summary.final_mass_kg,
        "{m140} {m110}"
    );
    assert!(higher.summary.events.condition_drops[0].t_s > d.t_s);
    // The truth flight of the plan drops it at the same place and lands on the orbit.
    assert!(cond.summary.truth_check.as_ref().unwrap().within_tolerance);
}

#[test]
fn a_dynamic_pressure_drop_comes_after_max_q() {
    let dir = tempdir("q");
    let out = plan_fd(&delta3_with_fairing(
        &dir,
        "{ dynamic_pressure_pa = 1000.0 }",
    ));
    let d = &out.summary.events.condition_drops[0];
    assert!((d.q_pa - 1000.0).abs() < 1.0, "{d:?}");
    let peak = out
        .rows
        .iter()
        .max_by(|a, b| a.q_pa.total_cmp(&b.q_pa))
        .unwrap();
    assert!(peak.q_pa > 1000.0 && d.t_s > peak.t_s, "{d:?} {}", peak.t_s);
}

#[test]
fn the_shipped_fairing_mission_drops_in_a_throttled_flight_with_both_solvers() {
    // ch6-m3-fairing: q-limited first stage (the flown timeline runs behind the
    // full-throttle one), drop in the second-stage burn, then the coast and stage 3.
    let path = common::mission_path("ch6-m3-fairing");
    let mut masses = Vec::new();
    for solver in ["fd", "fpi"] {
        let set = format!("endo.solver=\"{solver}\"");
        let out = plan(&load(&path, &[&set])).unwrap();
        let d = &out.summary.events.condition_drops[0];
        assert!((d.altitude_m - 90_000.0).abs() < 1.0, "{solver}: {d:?}");
        // In the vacuum phase, inside stage 2 (which burns alone from tau_1).
        let tau1 = out.summary.events.tau1_s.unwrap();
        let meco = out.summary.events.meco_s.unwrap();
        assert!(tau1 < d.t_s && d.t_s < meco, "{tau1} {} {meco}", d.t_s);
        assert!(out.summary.coast_s > 0.0);
        masses.push(out.summary.final_mass_kg);
    }
    assert!((masses[0] - masses[1]).abs() < 0.01, "{masses:?}");
}

#[test]
fn condition_drops_that_cannot_be_placed_are_named_errors() {
    let exe = env!("CARGO_BIN_EXE_ascent");
    let dir = tempdir("bad");
    // Never met: exit 1 with what the flight reached.
    let never = delta3_with_fairing(&dir, "{ dynamic_pressure_pa = 1e6 }");
    let out = Command::new(exe)
        .args(["plan", never.to_str().unwrap(), "-o"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("never meets") && err.contains("peaks at"),
        "{err}"
    );
    assert!(!dir.join("out/summary.json").exists());
    // Input errors: exit 2, naming the field.
    let cases = [
        (
            "vehicle.parts[2].drop={ altitude_m = 1e5 }",
            "parts[2].drop",
            "without propellant",
        ),
        (
            "vehicle.parts[4].drop={ altitude_m = 1e5, time_s = 3.0 }",
            "parts[4].drop",
            "exactly one of",
        ),
        (
            "vehicle.parts[4].drop={ altitude_m = -5.0 }",
            "parts[4].drop.altitude_m",
            "m",
        ),
        (
            "vehicle.parts[4].drop={ altitude_m = \"high\" }",
            "parts[4].drop.altitude_m",
            "expected a number, got the string \"high\"",
        ),
        (
            "vehicle.parts[4].drop={ altitude = 5.0 }",
            "parts[4].drop.altitude",
            "unknown field `altitude`",
        ),
        (
            "vehicle.parts[4].drop=5.0",
            "parts[4].drop",
            "expected \"liftoff\", \"burnout\", \"never\" or a table",
        ),
    ];
    let good = delta3_with_fairing(&dir, "{ altitude_m = 110000.0 }");
    for (set, field, words) in cases {
        let out = Command::new(exe)
            .args(["check", good.to_str().unwrap(), "--set", set])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {err}");
        assert!(err.contains(field) && err.contains(words), "{set}: {err}");
    }
    // From a [start] state the planner cannot find the time.
    let ch6 = root().join("missions/ch6-m1.toml");
    let text =
        std::fs::read_to_string(&ch6)
            .unwrap()
            .replacen("vehicles/generic.toml", "vehicle.toml", 1);
    let vehicle =
        std::fs::read_to_string(root().join("missions/vehicles/generic-fairing.toml")).unwrap();
    std::fs::write(dir.join("vehicle.toml"), vehicle).unwrap();
    std::fs::write(dir.join("start.toml"), text).unwrap();
    let out = Command::new(exe)
        .args(["check", dir.join("start.toml").to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("start") && err.contains("fairing"), "{err}");
}

#[test]
fn a_closed_loop_flight_drops_the_fairing_and_reaches_the_orbit() {
    let out = ascent::app::fly::fly(&common::mission("ch6-m3-fairing", &[])).unwrap();
    assert!(out.summary.outcome.orbit_reached);
    let d = &out.summary.events.condition_drops;
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0].part, "fairing");
    // Where the pad plan placed it (its share of stage 2's propellant): the closed-loop
    // first stage flies a little differently, so the altitude is near, not on, 90 km.
    assert!((d[0].altitude_m - 90_000.0).abs() < 500.0, "{d:?}");
}

#[test]
fn a_drop_inside_the_q_limited_first_stage_with_both_solvers() {
    // ch6-m3-fairing with the fairing at 40 km: inside the throttled first stage, where
    // the grid's staging time and the truth's differ (the flown junction state maps the
    // grid's end-of-segment row onto the truth's).
    let path = common::mission_path("ch6-m3-fairing");
    let mut masses = Vec::new();
    for solver in ["fd", "fpi"] {
        let set = format!("endo.solver=\"{solver}\"");
        let out = plan(&load(
            &path,
            &[&set, "vehicle.parts[3].drop={ altitude_m = 40000.0 }"],
        ))
        .unwrap_or_else(|e| panic!("{solver}: {e}"));
        let d = &out.summary.events.condition_drops[0];
        assert!((d.altitude_m - 40_000.0).abs() < 1.0, "{solver}: {d:?}");
        assert!(d.t_s < out.summary.events.tau1_s.unwrap());
        assert!(out.summary.truth_check.as_ref().unwrap().within_tolerance);
        masses.push(out.summary.final_mass_kg);
    }
    assert!((masses[0] - masses[1]).abs() < 0.01, "{masses:?}");
}
