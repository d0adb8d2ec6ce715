//! The JSON Schemas of the JSON outputs (docs/schemas/) are those the Rust types generate
//! (`UPDATE_SCHEMAS=1 cargo test --release --test cli_schemas` rewrites them), and the
//! summaries `plan` and `fly` write validate against them (the campaign outputs are
//! validated where tests/cli_montecarlo.rs and tests/cli_slurm.rs write them).

mod common;

use ascent::app::schema::{output_schema_text, OutputKind};
use std::path::PathBuf;
use std::process::Command;

#[test]
fn shipped_schemas_are_generated_from_the_types() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("docs/schemas");
    for kind in OutputKind::ALL {
        let path = dir.join(kind.file_name());
        let fresh = output_schema_text(kind);
        if std::env::var_os("UPDATE_SCHEMAS").is_some() {
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(&path, &fresh).unwrap();
        }
        let shipped = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            shipped == fresh,
            "{} is stale: regenerate with `UPDATE_SCHEMAS=1 cargo test --release --test cli_schemas`",
            path.display()
        );
    }
}

#[test]
fn the_schema_rejects_what_the_types_cannot_write() {
    // Not a test of jsonschema but of the schema: required keys and types are enforced.
    let schema = common::summary_schema("plan");
    let v = jsonschema::validator_for(&schema).unwrap();
    assert!(!v.is_valid(&serde_json::json!({"mission": "x"})));
    let fly = common::summary_schema("fly");
    let v = jsonschema::validator_for(&fly).unwrap();
    assert!(!v.is_valid(&serde_json::json!({"mission": 3})));
    let row = common::shipped_schema("campaign-row");
    let v = jsonschema::validator_for(&row).unwrap();
    assert!(!v.is_valid(&serde_json::json!({"run": 0, "outcome": "landed"})));
    let campaign = common::summary_schema("campaign");
    let v = jsonschema::validator_for(&campaign).unwrap();
    assert!(!v.is_valid(&serde_json::json!({"seed": -1})));
}

fn run(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_ascent"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn plan_and_fly_summaries_validate() {
    let base = std::env::temp_dir().join(format!("ascent-test-schemas-{}", std::process::id()));
    let m1 = common::mission_path("ch6-m1");
    let m1 = m1.to_str().unwrap();
    let (plan, fly, plan_e) = (base.join("plan"), base.join("fly"), base.join("plan-epoch"));
    run(&["plan", m1, "-o", plan.to_str().unwrap()]);
    run(&["fly", m1, "-q", "-o", fly.to_str().unwrap()]);
    run(&[
        "plan",
        m1,
        "--set",
        "epoch_utc=\"2026-06-01T12:00:00Z\"",
        "-o",
        plan_e.to_str().unwrap(),
    ]);
    common::assert_summary_valid(&plan.join("summary.json"), "plan");
    common::assert_summary_valid(&plan_e.join("summary.json"), "plan");
    common::assert_summary_valid(&fly.join("summary.json"), "fly");
    let _ = std::fs::remove_dir_all(&base);
}

/// The plan summary of every shipped mission, and the summary of a flight that misses
/// its orbit (exit 3, files written), validate against the shipped schemas.
#[test]
fn every_shipped_missions_plan_and_a_missed_flight_validate() {
    let base = std::env::temp_dir().join(format!("ascent-test-schemas-all-{}", std::process::id()));
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("missions");
    let mut missions: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    missions.sort();
    assert!(missions.len() >= 12, "{missions:?}");
    for m in &missions {
        let name = m.file_stem().unwrap().to_string_lossy().to_string();
        let out = base.join(&name);
        run(&["plan", m.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        common::assert_summary_valid(&out.join("summary.json"), "plan");
    }
    let missed = base.join("missed");
    let m1 = common::mission_path("ch6-m1");
    let o = Command::new(env!("CARGO_BIN_EXE_ascent"))
        .args([
            "fly",
            m1.to_str().unwrap(),
            "--set",
            "truth.thrust_scale=0.85",
            "-q",
            "-o",
            missed.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    common::assert_summary_valid(&missed.join("summary.json"), "fly");
    let _ = std::fs::remove_dir_all(&base);
}

/// `ascent schema KIND` prints the shipped file of each kind, byte for byte.
#[test]
fn the_schema_subcommand_prints_the_shipped_files() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("docs/schemas");
    for (kind, file) in [
        ("plan", "plan-summary"),
        ("fly", "fly-summary"),
        ("campaign", "campaign-summary"),
        ("campaign-row", "campaign-row"),
        ("campaign-manifest", "campaign-manifest"),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_ascent"))
            .args(["schema", kind])
            .output()
            .unwrap();
        assert!(out.status.success(), "{kind}: {out:?}");
        let shipped = std::fs::read(dir.join(format!("{file}.schema.json"))).unwrap();
        assert!(
            out.stdout == shipped,
            "ascent schema {kind} differs from {file}"
        );
    }
}
