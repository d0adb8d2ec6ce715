//! One run of a campaign as recorded: a line of rows.jsonl and a row of rows.csv
//! (columns: docs/campaigns.md).

use serde::{Deserialize, Serialize};

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RunOutcome {
    /// Flown to cut-off, insertion within `[guidance.insertion_tolerance]`.
    OrbitReached,
    /// Flown to cut-off (or depletion), insertion outside the tolerances.
    Missed,
    /// No plan could be made (the first solve failed) or the guidance panicked.
    GuidanceFailure,
    /// The truth simulation stopped (e.g. the vehicle hit the ground) or ran out of cycles.
    FlightFailure,
    /// Still flying at the per-run wall-clock cap.
    TimeCap,
}

impl RunOutcome {
    pub fn success(self) -> bool {
        self == RunOutcome::OrbitReached
    }
}

/// One run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RunRow {
    pub run: u64,
    pub outcome: RunOutcome,
    /// Why a run failed (empty on success; the largest error of a miss).
    pub reason: String,
    /// The values drawn, in draw order (names: docs/mission-format.md).
    pub drawn: Vec<(String, f64)>,
    /// Table 6.12 errors (None where the run did not reach cut-off).
    pub delta_r_m: Option<f64>,
    pub delta_v_mps: Option<f64>,
    pub delta_gamma_deg: Option<f64>,
    pub delta_i_deg: Option<f64>,
    pub delta_e: Option<f64>,
    pub delta_omega_deg: Option<f64>,
    pub final_mass_kg: Option<f64>,
    /// Propellant left in the last segment (kg).
    pub reserve_kg: Option<f64>,
    pub peak_q_pa: Option<f64>,
    pub peak_axial_g: Option<f64>,
    pub cutoff: Option<String>,
    pub cutoff_t_s: Option<f64>,
    pub cycles: Option<usize>,
    pub failed_cycles: Option<usize>,
    /// Wall-clock time of the run (s); the only column that differs between repetitions.
    pub wall_s: f64,
}

impl RunRow {
    /// The row without its wall time (what must be identical across shards and repeats).
    pub fn without_wall(&self) -> RunRow {
        RunRow {
            wall_s: 0.0,
            ..self.clone()
        }
    }
}

/// The CSV header: fixed columns, then `drawn.NAME` for each drawn value.
pub fn csv_header(drawn_names: &[String]) -> Vec<String> {
    let mut h: Vec<String> = [
        "run",
        "outcome",
        "reason",
        "delta_r_m",
        "delta_v_mps",
        "delta_gamma_deg",
        "delta_i_deg",
        "delta_e",
        "delta_omega_deg",
        "final_mass_kg",
        "reserve_kg",
        "peak_q_pa",
        "peak_axial_g",
        "cutoff",
        "cutoff_t_s",
        "cycles",
        "failed_cycles",
        "wall_s",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    h.extend(drawn_names.iter().map(|n| format!("drawn.{n}")));
    h
}

fn opt<T: ToString>(v: &Option<T>) -> String {
    v.as_ref().map_or(String::new(), |x| x.to_string())
}

/// The CSV record of a row (numbers in Rust's shortest round-trip form).
pub fn csv_record(r: &RunRow) -> Vec<String> {
    let outcome = serde_json::to_value(r.outcome)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default();
    let mut rec = vec![
        r.run.to_string(),
        outcome,
        r.reason.clone(),
        opt(&r.delta_r_m),
        opt(&r.delta_v_mps),
        opt(&r.delta_gamma_deg),
        opt(&r.delta_i_deg),
        opt(&r.delta_e),
        opt(&r.delta_omega_deg),
        opt(&r.final_mass_kg),
        opt(&r.reserve_kg),
        opt(&r.peak_q_pa),
        opt(&r.peak_axial_g),
        opt(&r.cutoff),
        opt(&r.cutoff_t_s),
        opt(&r.cycles),
        opt(&r.failed_cycles),
        r.wall_s.to_string(),
    ];
    rec.extend(r.drawn.iter().map(|(_, v)| v.to_string()));
    rec
}
