//! One row of the robustness matrix (Sec. 7.3, Tables 7.2-7.4): a guess, a solver and how
//! the cold plan from it ended.

use serde::{Deserialize, Serialize};

/// How a case ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Converged,
    /// A solver reported failure (`reason` says which, and where).
    Failed,
    /// No result within the time cap; the case was stopped.
    Timeout,
    /// The worker process died without a result (a panic or a signal).
    Crashed,
}

/// The pass of the launch: northbound (ascending node first, Eq. 3.9) or southbound
/// (Eq. 3.10) at tau_1. A free-node target admits both, with different optima.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Pass {
    Ascending,
    Descending,
}

/// What the dissertation's table reports for a guess and solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Works,
    Fails,
}

/// One row of the work/fail matrix (docs/output-format.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MatrixRow {
    pub mission: String,
    pub guess: u32,
    pub r1_km: f64,
    pub v1_mps: f64,
    pub gamma1_deg: f64,
    pub inclination_deg: f64,
    /// `fd` or `fpi`.
    pub solver: String,
    /// The source table's verdict for this guess and solver, when the guess gives one.
    pub table: Option<Verdict>,
    pub status: Status,
    /// Eq. 5.1 iterations of the cold plan.
    pub junction_iterations: Option<usize>,
    /// Atmospheric solver iterations of the cold plan, summed over its junction
    /// iterations (FD: Newton iterations; FPI: outer iterations).
    pub solver_iterations: Option<usize>,
    /// Re-plans with an updated throttle history (`endo.q_limit`; 0 without it).
    pub throttle_updates: Option<usize>,
    /// Wall time of the whole case (ms).
    pub wall_ms: f64,
    pub final_mass_kg: Option<f64>,
    pub tau1_s: Option<f64>,
    pub final_s: Option<f64>,
    pub pass: Option<Pass>,
    /// Why the case did not converge, in one short phrase.
    pub reason: Option<String>,
    /// The full error message.
    pub detail: Option<String>,
}
