//! `ascent export` end to end: OEMs (KVN and XML) of a plan and of a closed-loop flight, read by an
//! independent reader (the `oem` Python package) and compared state by state with
//! profile.csv after the documented rotation, computed independently with ERFA
//! (tests/val_oem.py). Skipped, with a message, only where python3 lacks `oem`, `erfa` or
//! `astropy` (.ci/run installs them).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

const EPOCH: &str = "epoch_utc=\"2026-06-01T12:00:00Z\"";

fn ascent(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_ascent"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(args: &[&str]) {
    let out = ascent(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ascent-test-export-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn python_reader_available() -> bool {
    let found = Command::new("python3")
        .args(["-c", "import oem, erfa, astropy"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        println!(
            "SKIP: the independent OEM check needs python3 with `oem`, `erfa` and `astropy` \
             (pip install oem astropy); .ci/run installs them"
        );
    }
    found
}

/// Export DIR in each frame, as KVN and as XML, and check each OEM with tests/val_oem.py.
fn export_and_check(dir: &Path, frames: &[&str]) {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/val_oem.py");
    let check = python_reader_available();
    for frame in frames {
        let file = dir.join(format!("{frame}.oem"));
        ok(&[
            "export",
            dir.to_str().unwrap(),
            "--frame",
            frame,
            "-o",
            file.to_str().unwrap(),
        ]);
        let text = std::fs::read_to_string(&file).unwrap();
        assert!(text.starts_with("CCSDS_OEM_VERS = 2.0\n"), "{text:.200}");
        // The same message in NDM/XML.
        let xml = dir.join(format!("{frame}.oem.xml"));
        ok(&[
            "export",
            dir.to_str().unwrap(),
            "--frame",
            frame,
            "--encoding",
            "xml",
            "-o",
            xml.to_str().unwrap(),
        ]);
        let text = std::fs::read_to_string(&xml).unwrap();
        assert!(text.starts_with("<?xml"), "{text:.200}");
        if check {
            for f in [&file, &xml] {
                let out = Command::new("python3")
                    .args([script, f.to_str().unwrap(), dir.to_str().unwrap(), frame])
                    .output()
                    .unwrap();
                let msg = format!(
                    "{}{}",
                    String::from_utf8_lossy(&out.stdout),
                    String::from_utf8_lossy(&out.stderr)
                );
                println!("{}: {msg}", f.display());
                assert!(out.status.success(), "{frame} {}: {msg}", f.display());
            }
        }
    }
}

#[test]
fn oem_of_a_plan_is_read_back_in_every_frame() {
    // Mission 3 from lift-off (FD), every frame; Delta III below.
    let dir = tmp("plan");
    let m = common::mission_path("ch6-m3");
    ok(&[
        "plan",
        m.to_str().unwrap(),
        "--set",
        EPOCH,
        "--set",
        "endo.solver=fd",
        "-o",
        dir.to_str().unwrap(),
    ]);
    common::assert_summary_valid(&dir.join("summary.json"), "plan");
    export_and_check(&dir, &["GCRF", "EME2000", "ECEF"]);
    // The OPM is the last state of the OEM.
    let opm =
        String::from_utf8(ascent(&["export", dir.to_str().unwrap(), "--format", "opm"]).stdout)
            .unwrap();
    let oem = std::fs::read_to_string(dir.join("GCRF.oem")).unwrap();
    let last: Vec<&str> = oem.lines().last().unwrap().split(' ').collect();
    assert!(opm.contains(&format!("EPOCH = {}\n", last[0])), "{opm}");
    assert!(opm.contains(&format!("X = {} [km]\n", last[1])), "{opm}");
    assert!(
        opm.contains(&format!("Z_DOT = {} [km/s]\n", last[6])),
        "{opm}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn oem_of_the_ch6_m7_flight_is_read_back() {
    let dir = tmp("fly");
    let m = common::mission_path("ch6-m7");
    ok(&[
        "fly",
        m.to_str().unwrap(),
        "--set",
        EPOCH,
        "--set",
        "endo.solver=fd",
        "-q",
        "-o",
        dir.to_str().unwrap(),
    ]);
    common::assert_summary_valid(&dir.join("summary.json"), "fly");
    export_and_check(&dir, &["GCRF", "ECEF"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn without_an_epoch_no_frame_is_written() {
    let dir = tmp("noepoch");
    let m = common::mission_path("ch6-m1");
    ok(&["plan", m.to_str().unwrap(), "-o", dir.to_str().unwrap()]);
    for frame in ["GCRF", "EME2000", "ECEF"] {
        let out = ascent(&[
            "export",
            dir.to_str().unwrap(),
            "--frame",
            frame,
            "-o",
            dir.join("x.oem").to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{frame}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("summary.json: frame.epoch_utc: no lift-off epoch"),
            "{err}"
        );
        assert!(!dir.join("x.oem").exists());
    }
    // --epoch supplies it.
    ok(&[
        "export",
        dir.to_str().unwrap(),
        "--epoch",
        "2026-06-01T12:00:00Z",
        "--ut1-minus-utc",
        "-0.2",
        "-o",
        dir.join("x.oem").to_str().unwrap(),
    ]);
    let bad = ascent(&[
        "export",
        dir.to_str().unwrap(),
        "--epoch",
        "2026-06-01 12:00",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&bad.stderr).contains("expected a UTC date and time in ISO 8601")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_mission_epoch_is_bad_input() {
    let m = common::mission_path("ch6-m1");
    let out = ascent(&[
        "check",
        m.to_str().unwrap(),
        "--set",
        "epoch_utc=\"2026-06-01T12:00:00\"",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("epoch_utc: expected a UTC date and time in ISO 8601"),
        "{err}"
    );
    let out = ascent(&["check", m.to_str().unwrap(), "--set", "ut1_minus_utc_s=0.1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr)
        .contains("ut1_minus_utc_s: UT1 - UTC is only used with a lift-off epoch"));
    // A TOML date-time without quotes is accepted.
    ok(&[
        "check",
        m.to_str().unwrap(),
        "--set",
        "epoch_utc=2026-06-01T12:00:00Z",
    ]);
}

#[test]
fn oem_of_the_delta_iii_plan_is_read_back() {
    // The benchmark of missions/delta3.toml: boosters and stage 1 drop inside the
    // atmosphere, so the OEM has a segment per staging (the acceleration jumps there).
    let dir = tmp("delta3");
    let m = common::mission_path("delta3");
    ok(&[
        "plan",
        m.to_str().unwrap(),
        "--set",
        EPOCH,
        "-o",
        dir.to_str().unwrap(),
    ]);
    common::assert_summary_valid(&dir.join("summary.json"), "plan");
    export_and_check(&dir, &["GCRF", "EME2000", "ECEF"]);
    let oem = std::fs::read_to_string(dir.join("GCRF.oem")).unwrap();
    assert!(
        oem.matches("META_START").count() >= 3,
        "one segment per arc between the stagings:\n{}",
        &oem[..oem.len().min(2000)]
    );
    let _ = std::fs::remove_dir_all(&dir);
}
