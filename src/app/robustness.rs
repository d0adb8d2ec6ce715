//! `ascent robustness`: the cold-start robustness test of Sec. 7.3 (Tables 7.2-7.4). The
//! mission is planned from lift-off once per initial guess (a vacuum solution to
//! (r_1, v_1, gamma_1, i), [`crate::vacuum::liftoff`]) and atmospheric solver, and each
//! case becomes one row of the work/fail matrix. A case that fails is a row that says why;
//! the matrix goes on.
//!
//! One case is: the cold plan from the guess ([`crate::junction::plan_from_liftoff`]: the
//! junction iteration of Sec. 5.1 with the guess's profile as the first atmospheric
//! profile), whose junction and solver iterations the row reports; then, when
//! `endo.q_limit` is on, the whole plan with the path constraints from that cold plan
//! ([`crate::junction::throttle::constrain_cold_plan`]) for m(tau_f). Without the q-limit the
//! cold plan is the plan.

use super::isolate::{run_capped, ChildOutcome};
use crate::error::Error;
use crate::junction::throttle::constrain_cold_plan;
use crate::junction::{plan_from_liftoff, AscentPlan, JunctionError, JunctionInput};
use crate::mission::{EndoSolver, Mission, RobustnessGuess};
use rayon::prelude::*;
use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

pub use super::robustness_row::{MatrixRow, Pass, Status, Verdict};
pub use super::robustness_table::{builtin_guesses, render, Format};

/// One case of the matrix: a guess and a solver.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub guess: RobustnessGuess,
    pub solver: EndoSolver,
}

/// Every (guess, solver) pair, guess by guess, the solvers in the order given.
pub fn cases(guesses: &[RobustnessGuess], solvers: &[EndoSolver]) -> Vec<Case> {
    guesses
        .iter()
        .flat_map(|g| {
            solvers.iter().map(|&solver| Case {
                guess: g.clone(),
                solver,
            })
        })
        .collect()
}

impl MatrixRow {
    /// A row for `case` with nothing measured yet.
    fn blank(mission: &str, case: &Case, status: Status, wall: Duration) -> Self {
        let g = &case.guess.guess;
        Self {
            mission: mission.to_string(),
            guess: case.guess.id,
            r1_km: g.r1_km,
            v1_mps: g.v1_mps,
            gamma1_deg: g.gamma1_deg,
            inclination_deg: g.inclination_deg,
            solver: case.solver.name().into(),
            table: case.guess.table_works.as_ref().map(|w| {
                if w.contains(&case.solver) {
                    Verdict::Works
                } else {
                    Verdict::Fails
                }
            }),
            status,
            junction_iterations: None,
            solver_iterations: None,
            throttle_updates: None,
            wall_ms: wall.as_secs_f64() * 1e3,
            final_mass_kg: None,
            tau1_s: None,
            final_s: None,
            pass: None,
            reason: None,
            detail: None,
        }
    }

    fn failed(mut self, status: Status, reason: String, detail: String) -> Self {
        self.status = status;
        self.reason = Some(reason);
        self.detail = Some(detail);
        self
    }
}

/// The failure of a plan in one short phrase (the full message goes to `detail`).
pub fn short_reason(e: &JunctionError) -> String {
    match e {
        JunctionError::Guess(_) => "lift-off guess did not converge".into(),
        JunctionError::Vacuum { iteration, .. } => {
            format!("AMS failed at junction iteration {iteration}")
        }
        JunctionError::VacuumWarm { iteration, .. } => {
            format!("AMS warm start failed at junction iteration {iteration}")
        }
        JunctionError::Endo {
            solver, iteration, ..
        }
        | JunctionError::Continuation {
            solver, iteration, ..
        } => format!(
            "{} failed at junction iteration {iteration}",
            solver.to_uppercase()
        ),
        JunctionError::Model(_)
        | JunctionError::ThrottleFlight(_)
        | JunctionError::Frame(_)
        | JunctionError::ReplanTime { .. }
        | JunctionError::NoFlownPlan
        | JunctionError::ThrottleUpdate { .. }
        | JunctionError::ThrottleNotSettled { .. } => {
            // The model's own message up to its first colon.
            let full = e.to_string();
            let m = full.strip_prefix("atmospheric model: ").unwrap_or(&full);
            m.split(": ").next().unwrap_or(m).to_string()
        }
        JunctionError::NotConverged { iterations, .. } => {
            format!("junction not converged in {iterations} iterations")
        }
        JunctionError::NodeContinuation { reached_deg, .. } => {
            format!("dog-leg continuation stopped at node {reached_deg:.2} deg")
        }
    }
}

/// Northbound or southbound at tau_1 (the velocity's component along local north).
fn pass_of(plan: &AscentPlan) -> Pass {
    let s = &plan.vacuum.setup.start;
    let up = s.position_m.normalize();
    let z = nalgebra::Vector3::z();
    let north = z - up * z.dot(&up);
    if s.velocity_mps.dot(&north) >= 0.0 {
        Pass::Ascending
    } else {
        Pass::Descending
    }
}

/// Plan one case in this process (no time cap; see [`run_case_in_child`]).
/// A vehicle with condition drops (a fairing at an altitude) has them placed by the
/// default plan first ([`crate::app::plan::placed`]); the case then plans the placed
/// vehicle from its own guess.
pub fn run_case(mission: &Mission, case: &Case) -> MatrixRow {
    let t0 = Instant::now();
    let mut m = match super::plan::placed(mission) {
        Ok(m) => m,
        Err(e) => {
            return MatrixRow::blank(&mission.name, case, Status::Failed, t0.elapsed()).failed(
                Status::Failed,
                "placing the condition drops".into(),
                e.to_string(),
            )
        }
    };
    m.guess = Some(case.guess.guess.clone());
    m.endo.solver = case.solver;
    let input = JunctionInput::from_mission(&m);
    let opts = input.options;
    let row = |status| MatrixRow::blank(&m.name, case, status, t0.elapsed());
    let failed = |reason, e: &JunctionError| {
        row(Status::Failed).failed(Status::Failed, reason, e.to_string())
    };
    let cold = match plan_from_liftoff(&input, &opts) {
        Ok(p) => p,
        Err(e) => return failed(short_reason(&e), &e),
    };
    let (junction, endo) = (cold.junction_work.iterations, cold.endo_work.iterations);
    let (plan, updates) = match constrain_cold_plan(&input, &opts, cold) {
        Ok(done) => done,
        Err(e) => {
            return MatrixRow {
                junction_iterations: Some(junction),
                solver_iterations: Some(endo),
                ..failed(format!("path-constraint re-plan: {}", short_reason(&e)), &e)
            }
        }
    };
    let (rows, _) = crate::vacuum::profile::sample(&plan.vacuum, &input.vacuum, 1e6);
    let tau1 = plan.vacuum.setup.start.time_s;
    MatrixRow {
        junction_iterations: Some(junction),
        solver_iterations: Some(endo),
        throttle_updates: Some(updates),
        final_mass_kg: rows.last().map(|r| r.mass_kg),
        tau1_s: Some(tau1),
        final_s: Some(tau1 + plan.vacuum.durations_s().iter().sum::<f64>()),
        pass: Some(pass_of(&plan)),
        ..row(Status::Converged)
    }
}

/// [`run_case`], with a panic turned into a `crashed` row.
pub fn run_case_guarded(mission: &Mission, case: &Case) -> MatrixRow {
    let t0 = Instant::now();
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_case(mission, case)))
        .unwrap_or_else(|p| {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "panic".into());
            MatrixRow::blank(&mission.name, case, Status::Crashed, t0.elapsed()).failed(
                Status::Crashed,
                "planner panicked".into(),
                msg,
            )
        })
}

/// How to run one case in a child process: `exe args... --guess ID --solver S` must print
/// that case's row as one JSON line (`ascent robustness ... --max-seconds 0 --format jsonl`).
#[derive(Debug, Clone, PartialEq)]
pub struct Worker {
    pub exe: PathBuf,
    pub args: Vec<String>,
    /// Wall-clock cap per case; `None` waits for ever.
    pub cap: Option<Duration>,
}

/// The cap in seconds as given (`60`, `0.05`).
fn cap_s(cap: Option<Duration>) -> String {
    cap.map_or_else(|| "no".into(), |c| format!("{}", c.as_secs_f64()))
}

/// Plan one case in a child process, killed at the cap (a `timeout` row).
pub fn run_case_in_child(worker: &Worker, mission: &str, case: &Case) -> MatrixRow {
    let mut cmd = Command::new(&worker.exe);
    cmd.args(&worker.args)
        .arg("--guess")
        .arg(case.guess.id.to_string())
        .arg("--solver")
        .arg(case.solver.name());
    let blank = |status, wall| MatrixRow::blank(mission, case, status, wall);
    match run_capped(cmd, worker.cap) {
        Err(e) => blank(Status::Crashed, Duration::ZERO).failed(
            Status::Crashed,
            "worker did not start".into(),
            e.to_string(),
        ),
        Ok(ChildOutcome::TimedOut { wall }) => blank(Status::Timeout, wall).failed(
            Status::Timeout,
            format!("stopped at the {} s cap", cap_s(worker.cap)),
            format!("no result within {:.3} s", wall.as_secs_f64()),
        ),
        Ok(ChildOutcome::Exited {
            status,
            stdout,
            stderr,
            wall,
        }) => {
            let text = String::from_utf8_lossy(&stdout);
            let parsed = text
                .lines()
                .rev()
                .find(|l| !l.trim().is_empty())
                .and_then(|l| serde_json::from_str::<MatrixRow>(l).ok());
            match parsed {
                Some(row) if status.success() => row,
                _ => {
                    let err = String::from_utf8_lossy(&stderr);
                    let last = err.lines().rev().find(|l| !l.trim().is_empty());
                    blank(Status::Crashed, wall).failed(
                        Status::Crashed,
                        format!("worker exited with {status}"),
                        last.unwrap_or("").trim().to_string(),
                    )
                }
            }
        }
    }
}

/// Run every case on a pool of `jobs` threads (rows in the order of `cases`), calling
/// `progress` after each.
pub fn run_matrix<F>(
    cases: &[Case],
    jobs: usize,
    run: F,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<MatrixRow>, Error>
where
    F: Fn(&Case) -> MatrixRow + Sync,
{
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| Error::Other(format!("thread pool of {jobs}: {e}")))?;
    Ok(pool.install(|| {
        cases
            .par_iter()
            .map(|c| {
                let row = run(c);
                progress();
                row
            })
            .collect()
    }))
}
