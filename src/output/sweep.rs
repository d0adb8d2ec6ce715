//! Rows of `ascent sweep` (Tables 6.2-6.3, 6.9-6.11 columns) as CSV or JSON lines.

use crate::error::Error;
use serde::Serialize;

/// One row of the sweep table (Tables 6.2-6.3, 6.9-6.11 columns).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRow {
    pub key: String,
    pub value: f64,
    pub converged: bool,
    pub tau1_s: Option<f64>,
    pub meco_minus_tau1_s: Option<f64>,
    pub coast_s: Option<f64>,
    pub stage3_burn_s: Option<f64>,
    pub final_s: Option<f64>,
    pub final_mass_kg: Option<f64>,
    pub solve_ms: Option<f64>,
    pub error: Option<String>,
}

/// One row rendered as CSV (with the header line first when `header`) or a JSON line:
/// the rows of [`render`] one at a time, for streaming.
pub fn render_row(row: &SweepRow, jsonl: bool, header: bool) -> Result<Vec<u8>, Error> {
    if jsonl {
        let mut out = serde_json::to_vec(row).map_err(|e| Error::Output(e.to_string()))?;
        out.push(b'\n');
        return Ok(out);
    }
    let mut w = csv::WriterBuilder::new()
        .has_headers(header)
        .from_writer(Vec::new());
    w.serialize(row).map_err(|e| Error::Output(e.to_string()))?;
    w.into_inner().map_err(|e| Error::Output(e.to_string()))
}

/// Render rows as CSV or JSON lines.
pub fn render(rows: &[SweepRow], jsonl: bool) -> Result<Vec<u8>, Error> {
    if jsonl {
        let mut out = Vec::new();
        for r in rows {
            serde_json::to_writer(&mut out, r).map_err(|e| Error::Output(e.to_string()))?;
            out.push(b'\n');
        }
        return Ok(out);
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| Error::Output(e.to_string()))?;
    }
    w.into_inner().map_err(|e| Error::Output(e.to_string()))
}
