//! Issue 13 item 1: a flight that misses the orbit exits 3 with one line on stderr naming
//! the largest error; summary.json's `outcome` says whether the orbit was reached. The
//! truth check of `plan` records `within_tolerance` and warns (exit 0) when outside.

mod common;
use common::cli::{ascent, shipped as mission, tmpdir};

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[test]
fn a_flight_that_runs_dry_exits_3_with_the_largest_error() {
    let out = tmpdir("dry");
    let st = ascent()
        .args(["fly", "--set", "truth.thrust_scale=0.85", "-q", "-o"])
        .arg(&out)
        .arg(mission("ch6-m1.toml"))
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(3), "{st:?}");
    let err = String::from_utf8_lossy(&st.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("orbit not reached") && err.contains("largest error delta_r_m"),
        "{err}"
    );
    let s = json(&out.join("summary.json"));
    let o = &s["outcome"];
    assert_eq!(o["orbit_reached"], false);
    assert_eq!(o["cutoff_reason"], "depletion");
    assert!(o["failed_cycles"].as_u64().unwrap() > 0);
    assert_eq!(o["reserve_kg"].as_f64().unwrap(), 0.0);
    assert_eq!(o["tolerance"]["radius_m"].as_f64().unwrap(), 10.0);
    assert!(o["largest_error"]["error"].as_f64().unwrap() < -1e5);
}

#[test]
fn a_nominal_flight_reaches_the_orbit_and_exits_0() {
    let out = tmpdir("nominal");
    let st = ascent()
        .args(["fly", "-q", "-o"])
        .arg(&out)
        .arg(mission("ch6-m1.toml"))
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(0), "{st:?}");
    assert!(st.stderr.is_empty());
    let s = json(&out.join("summary.json"));
    let o = &s["outcome"];
    assert_eq!(o["orbit_reached"], true);
    assert_eq!(o["cutoff_reason"], "energy");
    assert_eq!(o["failed_cycles"], 0);
    // Stage 3 burns ~150 s of its 240 s of propellant.
    let reserve = o["reserve_kg"].as_f64().unwrap();
    assert!(reserve > 1000.0 && reserve < 10_000.0, "{reserve}");
    let checks = o["checks"].as_array().unwrap();
    assert_eq!(checks.len(), 5, "four constraints: dr dV dgamma di de");
    assert!(checks.iter().all(|c| c["within"] == true));
}

#[test]
fn a_tighter_tolerance_turns_the_same_flight_into_a_miss() {
    let out = tmpdir("tight");
    let st = ascent()
        .args([
            "fly",
            "-q",
            "--set",
            "guidance.insertion_tolerance.radius_m=1e-9",
            "-o",
        ])
        .arg(&out)
        .arg(mission("ch6-m1.toml"))
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(3), "{st:?}");
    let s = json(&out.join("summary.json"));
    assert_eq!(s["outcome"]["tolerance"]["radius_m"].as_f64(), Some(1e-9));
    assert_eq!(s["outcome"]["largest_error"]["name"], "delta_r_m");
}

#[test]
fn a_bad_tolerance_is_bad_input() {
    let st = ascent()
        .args([
            "check",
            "--set",
            "guidance.insertion_tolerance.speed_mps=-1",
        ])
        .arg(mission("ch6-m1.toml"))
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(2));
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(
        err.contains("guidance.insertion_tolerance.speed_mps"),
        "{err}"
    );
}

#[test]
fn the_plan_truth_check_records_and_warns_but_exits_0() {
    let out = tmpdir("plan");
    let st = ascent()
        .arg("plan")
        .arg(mission("ch6-m1.toml"))
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(0));
    assert!(
        st.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    assert_eq!(
        json(&out.join("summary.json"))["truth_check"]["within_tolerance"],
        true
    );
    // The open-loop check leaves the insertion 0.07 m low (the vacuum model's quadrature
    // and interpolation error; 0.7 km under per-arc linear gravity): outside a 1 cm
    // tolerance.
    let st = ascent()
        .arg("plan")
        .arg(mission("ch6-m1.toml"))
        .args(["--set", "truth.check_tolerance.radius_m=0.01", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(0));
    let err = String::from_utf8_lossy(&st.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("warning:") && err.contains("delta_r_m"),
        "{err}"
    );
    let s = json(&out.join("summary.json"));
    assert_eq!(s["truth_check"]["within_tolerance"], false);
    assert_eq!(s["truth_check"]["largest_error"]["name"], "delta_r_m");
}
