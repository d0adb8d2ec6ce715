//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod cli;

use ascent::app::plan::{plan, PlanOutput};
use ascent::mission::{load_mission, Mission};
use std::path::PathBuf;

pub fn mission_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("missions")
        .join(format!("{name}.toml"))
}

/// Load a shipped mission with `--set`-style overrides.
pub fn mission(name: &str, overrides: &[&str]) -> Mission {
    let ov: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    load_mission(&mission_path(name), &ov).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Plan a shipped mission at one insertion altitude.
pub fn plan_at(name: &str, altitude_km: f64, extra: &[&str]) -> PlanOutput {
    let alt = format!("target.insertion_altitude_km={altitude_km}");
    let mut ov = vec![alt.as_str()];
    ov.extend_from_slice(extra);
    let m = mission(name, &ov);
    plan(&m).unwrap_or_else(|e| panic!("{name} at {altitude_km} km: {e}"))
}

/// Relative difference a/b - 1.
pub fn rel(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

/// Issue 5 item 3: the insertion at least as precise as Table 6.12 (|dr| < 10 m,
/// |dV| < 0.5 m/s, |dgamma| < 0.01 deg, |di| < 1e-3 deg, |de| < 1e-4).
pub fn assert_table_6_12_precision(e: &ascent::output::flight::InsertionPrecision, tag: &str) {
    assert!(
        e.delta_r_m.abs() < 10.0
            && e.delta_v_mps.abs() < 0.5
            && e.delta_gamma_deg.abs() < 0.01
            && e.delta_i_deg.abs() < 1e-3
            && e.delta_e.abs() < 1e-4,
        "{tag}: {e:?}"
    );
}

/// The shipped JSON Schema docs/schemas/NAME.schema.json (NAME e.g. `plan-summary`).
pub fn shipped_schema(name: &str) -> serde_json::Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("docs/schemas")
        .join(format!("{name}.schema.json"));
    serde_json::from_slice(
        &std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
    )
    .unwrap()
}

/// The shipped JSON Schema of a summary.json: `"plan"`, `"fly"` or `"campaign"`.
pub fn summary_schema(kind: &str) -> serde_json::Value {
    shipped_schema(&format!("{kind}-summary"))
}

/// Assert that `instance` (read from `what`) validates against the shipped schema NAME.
pub fn assert_valid(instance: &serde_json::Value, name: &str, what: &str) {
    let validator = jsonschema::validator_for(&shipped_schema(name)).unwrap();
    let errors: Vec<String> = validator
        .iter_errors(instance)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect();
    assert!(
        errors.is_empty(),
        "{what}: not valid against the {name} schema: {errors:#?}"
    );
}

/// Assert that the summary.json at `path` validates against the shipped schema of `kind`.
pub fn assert_summary_valid(path: &std::path::Path, kind: &str) {
    let instance: serde_json::Value =
        serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    assert_valid(
        &instance,
        &format!("{kind}-summary"),
        &path.display().to_string(),
    );
}

/// Assert that a campaign directory's JSON outputs validate against the shipped schemas:
/// campaign.json, every line of rows.jsonl, and summary.json when the campaign finished.
/// Returns the number of rows checked.
pub fn assert_campaign_valid(dir: &std::path::Path) -> usize {
    let read = |name: &str| std::fs::read(dir.join(name)).unwrap();
    let manifest: serde_json::Value = serde_json::from_slice(&read("campaign.json")).unwrap();
    assert_valid(
        &manifest,
        "campaign-manifest",
        &format!("{}/campaign.json", dir.display()),
    );
    let rows = String::from_utf8(read("rows.jsonl")).unwrap();
    for (k, line) in rows.lines().enumerate() {
        let row: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_valid(
            &row,
            "campaign-row",
            &format!("{}/rows.jsonl line {}", dir.display(), k + 1),
        );
    }
    if dir.join("summary.json").exists() {
        assert_summary_valid(&dir.join("summary.json"), "campaign");
    }
    rows.lines().count()
}
