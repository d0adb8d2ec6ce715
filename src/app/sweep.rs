//! `ascent sweep`: one plan per value of a mission key, in parallel over the cores; one
//! row per case with the dissertation's table columns. A failed case is a row that says
//! so; the sweep goes on.

use super::plan::plan;
use crate::error::Error;
use crate::mission::Mission;
pub use crate::output::sweep::{render, render_row, SweepRow};
use rayon::prelude::*;

/// Parse `KEY=START:STOP:STEP` into the key and its values (STOP included when the steps
/// land on it within 1e-9 of a step).
pub fn parse_over(spec: &str) -> Result<(String, Vec<f64>), String> {
    let (key, range) = spec
        .split_once('=')
        .ok_or_else(|| format!("--over '{spec}': expected KEY=START:STOP:STEP"))?;
    let parts: Vec<&str> = range.split(':').collect();
    let nums: Result<Vec<f64>, _> = parts.iter().map(|p| p.trim().parse::<f64>()).collect();
    let nums = match nums {
        Ok(v) if v.len() == 3 => v,
        _ => {
            return Err(format!(
                "--over '{spec}': expected three numbers START:STOP:STEP"
            ))
        }
    };
    let (a, b, h) = (nums[0], nums[1], nums[2]);
    if h.is_nan() || h <= 0.0 || b < a || !a.is_finite() || !b.is_finite() {
        return Err(format!("--over '{spec}': need STEP > 0 and STOP >= START"));
    }
    let n = ((b - a) / h + 1e-9).floor() as usize;
    if n > 100_000 {
        return Err(format!(
            "--over '{spec}': {n} cases is too many (at most 100000)"
        ));
    }
    Ok((
        key.trim().to_string(),
        (0..=n).map(|k| a + k as f64 * h).collect(),
    ))
}

/// The row of one case from its plan (or the error that stopped it).
pub fn case_row(key: &str, value: f64, result: Result<super::plan::PlanOutput, Error>) -> SweepRow {
    match result {
        Ok(out) => {
            let s = &out.summary;
            let tau1 = s.events.tau1_s;
            SweepRow {
                key: key.to_string(),
                value,
                converged: s.converged,
                tau1_s: tau1,
                meco_minus_tau1_s: s.events.meco_s.zip(tau1).map(|(m, t)| m - t),
                coast_s: Some(s.coast_s),
                stage3_burn_s: Some(s.stage3_burn_s),
                final_s: Some(s.events.final_s),
                final_mass_kg: Some(s.final_mass_kg),
                solve_ms: Some(s.solvers.iter().map(|x| x.wall_ms).sum()),
                error: None,
            }
        }
        Err(e) => SweepRow {
            key: key.to_string(),
            value,
            converged: false,
            tau1_s: None,
            meco_minus_tau1_s: None,
            coast_s: None,
            stage3_burn_s: None,
            final_s: None,
            final_mass_kg: None,
            solve_ms: None,
            error: Some(e.to_string()),
        },
    }
}

/// Run every case (already loaded and validated), in parallel, and hand each row to
/// `emit` in the order of `cases` as soon as it and every row before it are done.
/// `emit` returns false to stop: cases not yet started are skipped. Returns the rows
/// emitted.
pub fn sweep_streaming(
    key: &str,
    cases: &[(f64, Mission)],
    progress: &(dyn Fn() + Sync),
    mut emit: impl FnMut(&SweepRow) -> bool,
) -> Vec<SweepRow> {
    use std::sync::atomic::{AtomicBool, Ordering};
    let stop = AtomicBool::new(false);
    let (tx, rx) = std::sync::mpsc::channel::<(usize, SweepRow)>();
    let mut rows = Vec::with_capacity(cases.len());
    std::thread::scope(|scope| {
        let stop = &stop;
        scope.spawn(move || {
            cases
                .par_iter()
                .enumerate()
                .for_each_with(tx, |tx, (k, (value, mission))| {
                    if stop.load(Ordering::Relaxed) {
                        return;
                    }
                    let row = case_row(key, *value, plan(mission));
                    progress();
                    // The receiver is gone only when the sweep stopped.
                    let _ = tx.send((k, row));
                });
        });
        let mut pending: std::collections::BTreeMap<usize, SweepRow> = Default::default();
        for (k, row) in rx.iter() {
            pending.insert(k, row);
            while let Some(row) = pending.remove(&rows.len()) {
                let go_on = emit(&row);
                rows.push(row);
                if !go_on {
                    stop.store(true, Ordering::Relaxed);
                    return;
                }
            }
        }
    });
    rows
}

/// Run every case and return the rows in order (`load` builds the mission of a value).
pub fn sweep<F>(key: &str, values: &[f64], load: F, progress: &(dyn Fn() + Sync)) -> Vec<SweepRow>
where
    F: Fn(f64) -> Result<Mission, Error> + Sync,
{
    values
        .par_iter()
        .map(|&value| {
            let row = case_row(key, value, load(value).and_then(|m| plan(&m)));
            progress();
            row
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_render_one_by_one_as_the_whole_table() {
        let rows: Vec<SweepRow> = (0..3)
            .map(|k| case_row("x", k as f64, Err(Error::Other(format!("case {k}")))))
            .collect();
        for jsonl in [false, true] {
            let mut streamed = Vec::new();
            for (k, r) in rows.iter().enumerate() {
                streamed.extend(render_row(r, jsonl, k == 0).unwrap());
            }
            assert_eq!(streamed, render(&rows, jsonl).unwrap());
        }
    }

    #[test]
    fn parses_ranges() {
        let (k, v) = parse_over("target.insertion_altitude_km=185.2:485.2:100").unwrap();
        assert_eq!(k, "target.insertion_altitude_km");
        assert_eq!(v.len(), 4);
        assert!((v[3] - 485.2).abs() < 1e-9);
        assert!(parse_over("x=1:0:1").is_err());
        assert!(parse_over("x=1:2").is_err());
        assert!(parse_over("x=1:2:0").is_err());
    }
}
