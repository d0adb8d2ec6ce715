//! Continuations of the atmospheric solve, for where FD or FPI does not converge directly
//! from a profile (the cold start of Sec. 7.3 is a vacuum trajectory, far from the
//! solution with air):
//! - in the mesh ([`continue_in_mesh`]): the problem on [`COARSE_NODES`] intervals first,
//!   its solution interpolated onto the mission's grid as the start there (a coarse grid
//!   damps the nodal detail Newton must fix at once, and its solution lies within the
//!   O(h^2) discretisation error of the fine one);
//! - in the air ([`continue_in_air`]), below.
//!
//! Aerodynamic continuation of the atmospheric solve: where FD or FPI does not converge
//! from a profile (the cold start of Sec. 7.3 is a vacuum trajectory, far from the
//! solution of the problem with air), the same boundary-value problem is solved with the
//! aerodynamic forces scaled by s ([`EndoModel::with_aero_scale`]), from s = 0 (no air:
//! the vacuum guess is close to its solution) to s = 1, each solve started from the
//! previous one's nodes.
//!
//! Steps: s_1 = [`FIRST_STEP`]; after a success the step grows by [`GROWTH`], after a
//! failure it is halved and the solve repeated from the last converged s; below
//! [`MIN_STEP`] the continuation gives up and reports the last s reached.

use crate::endo::bvp::{Boundary, Y};
use crate::endo::problem::EndoModel;
use crate::endo::EndoError;
use crate::solver::SolveReport;

/// The first step in s.
pub const FIRST_STEP: f64 = 0.25;
/// Factor on the step after a converged solve.
pub const GROWTH: f64 = 2.0;
/// Smallest step before the continuation gives up.
pub const MIN_STEP: f64 = 1.0 / 256.0;

/// What a continuation did.
#[derive(Debug, Clone, PartialEq)]
pub struct Continuation {
    /// Solves attempted (converged or not).
    pub solves: usize,
    /// The scales s that converged, in order.
    pub path: Vec<f64>,
}

/// Intervals of the coarse grid of [`continue_in_mesh`] (at most half the fine one's).
pub const COARSE_NODES: usize = 40;

/// Solve on min([`COARSE_NODES`], n / 2) intervals from `guess` regridded, then on the
/// grid of `bc` from that solution regridded. Iterations and wall time are summed.
pub fn continue_in_mesh(
    model: &EndoModel,
    bc: &Boundary,
    guess: &[Y],
    mut solve: impl FnMut(&EndoModel, &Boundary, &[Y]) -> SolveResult,
) -> ContinuationResult {
    let coarse_n = COARSE_NODES.min(bc.n / 2);
    if coarse_n < 2 {
        return Err(ContinuationError::TooFewIntervals { intervals: bc.n });
    }
    let coarse = bc.with_n(coarse_n);
    let (nodes, mut report) =
        solve(model, &coarse, &regrid_onto(guess, bc, &coarse)).map_err(|source| {
            ContinuationError::Coarse {
                intervals: coarse_n,
                source,
            }
        })?;
    let (fine, fine_report) =
        solve(model, bc, &regrid_onto(&nodes, &coarse, bc)).map_err(|source| {
            ContinuationError::Fine {
                intervals: bc.n,
                source,
            }
        })?;
    report.absorb(&fine_report);
    Ok((fine, report))
}

/// Resample a nodal profile onto `n` intervals (linear in the node index).
pub fn regrid(nodes: &[Y], n: usize) -> Vec<Y> {
    let m = nodes.len() - 1;
    (0..=n)
        .map(|i| {
            let s = i as f64 / n as f64 * m as f64;
            let j = (s.floor() as usize).min(m.saturating_sub(1));
            let w = s - j as f64;
            if m == 0 {
                nodes[0]
            } else {
                nodes[j] * (1.0 - w) + nodes[j + 1] * w
            }
        })
        .collect()
}

/// Resample a nodal profile on the grid of `from` onto the grid of `to` (same span):
/// [`regrid`] by node index when both are uniform, else linear in time.
pub fn regrid_onto(nodes: &[Y], from: &Boundary, to: &Boundary) -> Vec<Y> {
    if from.is_uniform() && to.is_uniform() {
        return regrid(nodes, to.n);
    }
    (0..=to.n)
        .map(|i| {
            let (j, w) = from.locate(to.tau(i));
            nodes[j] * (1.0 - w) + nodes[j + 1] * w
        })
        .collect()
}

/// One atmospheric solve: the nodes and the report, or the solver's error.
pub type SolveResult = Result<(Vec<Y>, SolveReport), EndoError>;

/// Why a continuation did not reach the full problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContinuationError {
    #[error("mesh continuation needs at least 4 intervals, have {intervals}")]
    TooFewIntervals { intervals: usize },
    #[error("on the coarse grid of {intervals} intervals: {source}")]
    Coarse { intervals: usize, source: EndoError },
    #[error("on the grid of {intervals} intervals from the coarse solution: {source}")]
    Fine { intervals: usize, source: EndoError },
    #[error(
        "{source} (aerodynamic continuation stopped at scale {scale:.4} after {solves} solves)"
    )]
    Air {
        source: EndoError,
        scale: f64,
        solves: usize,
    },
}

/// A continuation's result: the nodes of the full problem with the summed work, or why not.
pub type ContinuationResult = Result<(Vec<Y>, SolveReport), ContinuationError>;

/// Continue in s from 0 to 1 from `guess`; `solve` runs the atmospheric solver on one
/// model. Returns the s = 1 result with the summed iterations and wall time, or the
/// failure message of the last attempt with the last s that converged.
pub fn continue_in_air(
    model: &EndoModel,
    bc: &Boundary,
    guess: &[Y],
    mut solve: impl FnMut(&EndoModel, &Boundary, &[Y]) -> SolveResult,
) -> (ContinuationResult, Continuation) {
    let mut record = Continuation {
        solves: 0,
        path: Vec::new(),
    };
    let mut work: Option<SolveReport> = None;
    let mut nodes = guess.to_vec();
    let mut s = 0.0;
    let mut step = FIRST_STEP;
    let mut target = 0.0;
    loop {
        record.solves += 1;
        match solve(&model.with_aero_scale(target), bc, &nodes) {
            Ok((y, report)) => {
                match &mut work {
                    Some(w) => w.absorb(&report),
                    None => work = Some(report),
                }
                nodes = y;
                s = target;
                record.path.push(s);
                if s >= 1.0 {
                    let work = work.expect("a solve converged");
                    return (Ok((nodes, work)), record);
                }
                step *= GROWTH;
            }
            Err(source) => {
                if record.path.is_empty() || step / 2.0 < MIN_STEP {
                    let e = ContinuationError::Air {
                        source,
                        scale: s,
                        solves: record.solves,
                    };
                    return (Err(e), record);
                }
                step /= 2.0;
            }
        }
        target = (s + step).min(1.0);
    }
}
