//! What a closed-loop flight records: one row per re-plan (cycles.csv), the flight events
//! and the cycle statistics of summary.json.

use serde::Serialize;

/// One guidance cycle that re-planned: a row of cycles.csv.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleRecord {
    /// Cycle index k: the cycle starts at t_start + k cycle_s.
    pub cycle: usize,
    pub time_s: f64,
    /// Vehicle segment burning (its name) or "coast".
    pub phase: String,
    pub solver: String,
    pub iterations: usize,
    pub residual: f64,
    pub solve_ms: f64,
    pub converged: bool,
    /// Atmospheric solver iterations of a first-stage re-plan (FD Newton, FPI outer,
    /// summed over its junction iterations); 0 for a vacuum re-plan.
    pub endo_iterations: usize,
    /// AMS Newton iterations (a first-stage re-plan: summed over its junction iterations).
    pub ams_iterations: usize,
    /// Planned time to go tau_f - t of the plan flown after this cycle (s).
    pub t_go_s: f64,
}

/// Why the last burn ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CutoffReason {
    /// The energy condition ([`super::cutoff::EnergyCutoff`]), located exactly.
    Energy,
    /// The planned final time of the newest plan.
    Time,
    /// The last segment ran out of propellant first.
    Depletion,
}

/// Kinds of flight events.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum FlightEventKind {
    /// The segment's propellant is gone (located exactly).
    Burnout {
        segment: usize,
    },
    Jettison {
        segment: usize,
        mass_kg: f64,
    },
    /// The coast before `segment` begins.
    CoastStart {
        segment: usize,
    },
    /// The segment ignites (after a coast, at its planned end).
    Ignition {
        segment: usize,
    },
    /// Re-planning stopped: the last plan is flown to cut-off.
    EndGame,
    /// Engine cut-off of the last burn.
    Cutoff {
        segment: usize,
        reason: CutoffReason,
    },
}

/// A flight event.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct FlightEvent {
    pub t_s: f64,
    #[serde(flatten)]
    pub kind: FlightEventKind,
}

/// Statistics over the re-planning cycles.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct CycleStats {
    /// Re-plans attempted.
    pub count: usize,
    /// Re-plans that failed (the last good plan was flown on).
    pub failures: usize,
    /// Indices of the failed cycles.
    pub failed_cycles: Vec<usize>,
    pub worst_solve_ms: f64,
    pub median_solve_ms: f64,
    pub total_solve_ms: f64,
    /// Time re-planning stopped (s); None if the flight ended first.
    pub endgame_t_s: Option<f64>,
}

impl CycleStats {
    pub fn from_records(records: &[CycleRecord], endgame_t_s: Option<f64>) -> Self {
        let mut ms: Vec<f64> = records.iter().map(|r| r.solve_ms).collect();
        ms.sort_by(f64::total_cmp);
        let n = ms.len();
        let median = match n {
            0 => 0.0,
            _ if n % 2 == 1 => ms[n / 2],
            _ => 0.5 * (ms[n / 2 - 1] + ms[n / 2]),
        };
        let failed: Vec<usize> = records
            .iter()
            .filter(|r| !r.converged)
            .map(|r| r.cycle)
            .collect();
        Self {
            count: n,
            failures: failed.len(),
            failed_cycles: failed,
            worst_solve_ms: ms.last().copied().unwrap_or(0.0),
            median_solve_ms: median,
            total_solve_ms: ms.iter().sum(),
            endgame_t_s,
        }
    }
}

/// Render cycle records as CSV with a header.
pub fn cycles_csv(records: &[CycleRecord]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in records {
        w.serialize(r)?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(cycle: usize, ms: f64, converged: bool) -> CycleRecord {
        CycleRecord {
            cycle,
            time_s: cycle as f64,
            phase: "stage2".into(),
            solver: "ams".into(),
            iterations: 3,
            residual: 1e-12,
            solve_ms: ms,
            converged,
            endo_iterations: 0,
            ams_iterations: 3,
            t_go_s: 100.0,
        }
    }

    #[test]
    fn statistics_count_failures_and_take_the_median() {
        let r = [rec(0, 3.0, true), rec(1, 1.0, false), rec(2, 2.0, true)];
        let s = CycleStats::from_records(&r, Some(5.0));
        assert_eq!((s.count, s.failures), (3, 1));
        assert_eq!(s.failed_cycles, vec![1]);
        assert_eq!((s.worst_solve_ms, s.median_solve_ms), (3.0, 2.0));
        let s = CycleStats::from_records(&r[..2], None);
        assert_eq!(s.median_solve_ms, 2.0);
        assert_eq!(CycleStats::from_records(&[], None).median_solve_ms, 0.0);
    }

    #[test]
    fn csv_has_the_documented_header() {
        let text = String::from_utf8(cycles_csv(&[rec(0, 1.0, true)]).unwrap()).unwrap();
        assert_eq!(
            text.lines().next().unwrap(),
            "cycle,time_s,phase,solver,iterations,residual,solve_ms,converged,endo_iterations,\
             ams_iterations,t_go_s"
        );
    }
}
