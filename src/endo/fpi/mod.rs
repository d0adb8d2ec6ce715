//! The Fixed-Point Iteration (FPI) method of Sec. 5.2.2: Algorithms F1 (outer loop on
//! {x}, Eqs. 5.13-5.14, 5.23) and F2 (outer loop on {p}, Eq. 5.28) around the nodal sweeps
//! of [`crate::endo::nodal`], with the relaxations of Sec. 5.2.4 ([`Relaxation`]).
//!
//! F1, outer iteration j = 1, 2, ...: p^(j-1) = costate sweep with x^(j-1) (Step 2);
//! x-hat = state sweep with p^(j-1) (Step 4); stop when
//! sum_{i=1..N} |x-hat_i - x_i^(j-1)|_2 <= outer_tol (Eq. 5.13), else
//! x^(j) = kappa x-hat + (1 - kappa) x^(j-1) (Eq. 5.14). Returns (x-hat, p^(j-1)).
//! F2 swaps the roles: x = state sweep with p^(j-1), p-hat = costate sweep with x, test
//! sum_{i=0..N-1} |p-hat_i - p_i^(j-1)|_2, relax by Eq. 5.28; on convergence the state is
//! recomputed from p-hat by one more state sweep (Sec. 5.2.2) and (x, p-hat) returned.
//! kappa follows `outer`: None (1), Constant, or DirectProportion on these sums (Eq. 5.36).
//! SpectralRadius and MatrixNorm are inner-only: they need the Jacobian of the outer map,
//! D_x of Eq. 5.22, a dense 6N x 6N product of inverses, which is what FPI avoids.
//!
//! The options beyond the dissertation are listed in [`options`]
//! ([`FpiOptions::dissertation`] turns them all off). When an extrapolated (Anderson)
//! iterate makes a sweep fail, the iteration goes back to the plain Eq. 5.14 step from the
//! previous iterate, forgets its history and repeats the sweeps once. A sequence of
//! neighbouring problems (the junction iterations of Sec. 5.1) can pass an
//! [`FpiWorkspace`] from one solve to the next ([`solve_fpi_with`]).

pub use error::{FpiError, Sweep};
pub use options::{Algorithm, FpiOptions, INEXACT_CAP};

mod error;
mod options;
#[cfg(test)]
mod tests;

use crate::endo::anderson::Anderson;
use crate::endo::bvp::{join, split, Boundary, Half, Rhs, Y};
use crate::endo::grid::{self, Counted};
use crate::endo::nodal::{costate_sweep, state_sweep, NodeFailure, NodeSettings, SweepCount};
use crate::endo::relax::{direct_proportion_theta, Mat6, Relaxation};
use crate::solver::{Reported, SolveReport, Termination};
use std::time::Instant;

/// Per-node iteration counts K of one sweep and their statistics (Tables 6.6-6.8).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepStats {
    /// K of node i at index i (costate sweep: nodes 0..N-1; state sweep: nodes 1..N at
    /// index i - 1).
    pub per_node: Vec<usize>,
    pub k_max: usize,
    pub k_min: usize,
    pub k_avg: f64,
}

impl SweepStats {
    fn new(per_node: Vec<usize>) -> Self {
        let k_max = per_node.iter().copied().max().unwrap_or(0);
        let k_min = per_node.iter().copied().min().unwrap_or(0);
        let k_avg = per_node.iter().sum::<usize>() as f64 / per_node.len().max(1) as f64;
        Self {
            per_node,
            k_max,
            k_min,
            k_avg,
        }
    }
}

/// Statistics of a converged FPI solve.
#[derive(Debug, Clone, PartialEq)]
pub struct FpiReport {
    pub algorithm: Algorithm,
    /// Outer iterations j (each one costate and one state sweep).
    pub outer_iterations: usize,
    /// The sum of Eq. 5.13 (F1) or its costate analogue (F2) at the last iteration.
    pub outer_residual: f64,
    /// The first costate sweep, as in Tables 6.6-6.8.
    pub first_costate_sweep: SweepStats,
    /// Nodal iterations summed over all state sweeps, and over all costate sweeps.
    pub inner_state_iterations: usize,
    pub inner_costate_iterations: usize,
    pub state_sweeps: usize,
    pub costate_sweeps: usize,
    /// Relaxation fallbacks (see [`Relaxation::SpectralRadius`], [`Relaxation::MatrixNorm`]).
    pub fallbacks: usize,
    /// Nodes solved by the full-matrix fallback ([`FpiOptions::newton_fallback`]), over all
    /// sweeps.
    pub newton_nodes: usize,
    /// Returns from an Anderson iterate to the plain Eq. 5.14 step after a failed sweep.
    pub anderson_restarts: usize,
    pub rhs_evaluations: usize,
    pub jacobian_evaluations: usize,
    pub wall_ms: f64,
}

impl Reported for FpiReport {
    /// The outer loop's work in the common shape (the residual is Eq. 5.13's sum).
    fn solve_report(&self) -> SolveReport {
        SolveReport {
            solver: "fpi",
            termination: Termination::Converged,
            iterations: self.outer_iterations,
            residual: self.outer_residual,
            rhs_evaluations: self.rhs_evaluations,
            jacobian_evaluations: self.jacobian_evaluations,
            wall_ms: self.wall_ms,
            history: Vec::new(),
        }
    }
}

/// What one FPI solve leaves for the next on the same grid, for a sequence of nearby
/// problems (the junction iterations of Sec. 5.1): the nodal G stored under
/// [`crate::endo::nodal::ThetaUpdate::Reuse`] (state nodes, costate nodes) and the differences of the outer
/// Anderson mixing ([`Anderson::new_problem`]). A workspace of another grid size is
/// cleared.
#[derive(Debug, Clone, Default)]
pub struct FpiWorkspace {
    state: Vec<Option<Mat6>>,
    costate: Vec<Option<Mat6>>,
    accel: Anderson,
}

impl FpiWorkspace {
    /// Forget the outer Anderson differences (keep the nodal G).
    pub fn forget_outer(&mut self) {
        self.accel.reset();
    }

    fn fit(&mut self, n: usize, depth: usize) {
        if self.state.len() != n + 1 {
            self.state = vec![None; n + 1];
            self.costate = vec![None; n + 1];
            self.accel = Anderson::new(depth);
        }
        if self.accel.depth() != depth {
            self.accel = Anderson::new(depth);
        }
        self.accel.new_problem();
    }
}

/// Solve Eqs. 5.6-5.7 on the grid of `bc` by Algorithm F1 or F2. F1 starts from the x
/// part of `guess` (N + 1 nodes), F2 from its p part; x_0 and p_N are set from `bc`.
/// Returns y_0..y_N.
pub fn solve_fpi<R: Rhs + ?Sized>(
    rhs: &R,
    bc: &Boundary,
    guess: &[Y],
    opts: &FpiOptions,
) -> Result<(Vec<Y>, FpiReport), FpiError> {
    solve_fpi_with(rhs, bc, guess, opts, &mut FpiWorkspace::default())
}

/// [`solve_fpi`] starting from (and updating) what `work` holds from an earlier solve.
pub fn solve_fpi_with<R: Rhs + ?Sized>(
    rhs: &R,
    bc: &Boundary,
    guess: &[Y],
    opts: &FpiOptions,
    work: &mut FpiWorkspace,
) -> Result<(Vec<Y>, FpiReport), FpiError> {
    let start = Instant::now();
    opts.validate()?;
    grid::check(bc, guess)?;
    let rhs = Counted::new(rhs);
    let n = bc.n;
    let mut settings = NodeSettings {
        relax: opts.inner,
        update: opts.theta_update,
        tol: opts.inner_tol,
        max_iter: opts.max_inner,
        newton_fallback: opts.newton_fallback,
    };
    let (mut x, mut p): (Vec<Half>, Vec<Half>) = guess.iter().map(split).unzip();
    x[0] = bc.x0;
    p[n] = bc.p1;
    // The iterate of the outer loop (x for F1, p for F2) and the sweep result.
    let (outer_is_x, mut hat) = match opts.algorithm {
        Algorithm::F1 => (true, x.clone()),
        Algorithm::F2 => (false, p.clone()),
    };
    let mut first = vec![0usize; n];
    let mut totals = (SweepCount::default(), SweepCount::default());
    let (mut sweeps_x, mut sweeps_p) = (0usize, 0usize);
    let (mut last_step, mut residual) = (0.0, f64::INFINITY);
    let mut stop_at = opts.outer_tol;
    // The plain Eq. 5.14 step, kept while the current iterate is an Anderson extrapolation.
    let mut retreat: Option<Vec<Half>> = None;
    let mut restarts = 0usize;
    work.fit(n, opts.outer_anderson);
    let FpiWorkspace {
        state,
        costate,
        accel,
    } = work;
    for j in 1..=opts.max_outer {
        if opts.inner_forcing > 0.0 {
            let last = if j == 1 { opts.outer_tol } else { residual };
            let loose = (opts.inner_forcing * last / n as f64).min(INEXACT_CAP);
            settings.tol = opts.inner_tol.max(loose);
        }
        let warm = (
            opts.warm_start && (sweeps_x > 0 || opts.guess_start),
            opts.warm_start && (sweeps_p > 0 || opts.guess_start),
        );
        let k = (sweeps_p == 0).then_some(first.as_mut_slice());
        let mut ends = Ends {
            x: &mut x,
            p: &mut p,
            hat: &mut hat,
        };
        let mut attempt = ends.sweep(&rhs, bc, outer_is_x, warm, &settings, (state, costate), k);
        if attempt.is_err() {
            if let Some(plain) = retreat.take() {
                ends.outer(outer_is_x).copy_from_slice(&plain);
                accel.reset();
                restarts += 1;
                attempt = ends.sweep(
                    &rhs,
                    bc,
                    outer_is_x,
                    warm,
                    &settings,
                    (state, costate),
                    None,
                );
            }
        }
        let (s, c) = attempt.map_err(|failed| {
            let report = rhs.report(
                "fpi",
                Termination::InnerFailed,
                (j - 1, residual),
                start,
                vec![],
            );
            node_error(failed, j, report)
        })?;
        add(&mut totals, s, c);
        sweeps_x += 1;
        sweeps_p += 1;
        let z = if outer_is_x { &mut x } else { &mut p };
        residual = z.iter().zip(&hat).map(|(a, b)| (b - a).norm()).sum();
        if !residual.is_finite() {
            let report = rhs.report("fpi", Termination::NonFinite, (j, residual), start, vec![]);
            return Err(FpiError::OuterNotConverged {
                report: Box::new(report),
            });
        }
        if j == 1 {
            stop_at = stop_at.max(opts.outer_reduction * residual);
        }
        if residual <= stop_at {
            if outer_is_x {
                x = hat;
            } else {
                p = hat;
                let s = state_sweep(
                    &rhs,
                    bc,
                    &p,
                    &mut x,
                    opts.warm_start,
                    &settings,
                    state,
                    None,
                )
                .map_err(|f| {
                    let report = rhs.report(
                        "fpi",
                        Termination::InnerFailed,
                        (j, residual),
                        start,
                        vec![],
                    );
                    node_error((Sweep::State, f), j, report)
                })?;
                add(&mut totals, s, SweepCount::default());
                sweeps_x += 1;
            }
            let report = FpiReport {
                algorithm: opts.algorithm,
                outer_iterations: j,
                outer_residual: residual,
                first_costate_sweep: SweepStats::new(first),
                inner_state_iterations: totals.0.iterations,
                inner_costate_iterations: totals.1.iterations,
                state_sweeps: sweeps_x,
                costate_sweeps: sweeps_p,
                fallbacks: totals.0.fallbacks + totals.1.fallbacks,
                newton_nodes: totals.0.newton_nodes + totals.1.newton_nodes,
                anderson_restarts: restarts,
                rhs_evaluations: rhs.rhs_calls.get(),
                jacobian_evaluations: rhs.jacobian_calls.get(),
                wall_ms: start.elapsed().as_secs_f64() * 1e3,
            };
            let y = x.iter().zip(&p).map(|(a, b)| join(a, b)).collect();
            return Ok((y, report));
        }
        let kappa = match opts.outer {
            Relaxation::Constant { theta } => theta,
            Relaxation::DirectProportion { c } if opts.outer_anderson == 0 => {
                direct_proportion_theta(c, j - 1, last_step, residual)
            }
            _ => 1.0,
        };
        // Eq. 5.14 (F1) / Eq. 5.28 (F2); the boundary node is fixed.
        let plain: Vec<Half> = z
            .iter()
            .zip(&hat)
            .map(|(a, b)| a + (b - a) * kappa)
            .collect();
        let next = accel.next(z, &hat, kappa);
        retreat = (next != plain).then_some(plain);
        z.copy_from_slice(&next);
        last_step = kappa.abs() * residual;
    }
    let done = (opts.max_outer, residual);
    let report = rhs.report("fpi", Termination::MaxIterations, done, start, vec![]);
    Err(FpiError::OuterNotConverged {
        report: Box::new(report),
    })
}

/// The [`FpiError`] of a node of `sweep` failed in outer iteration `j`, with the report of
/// the outer iterations done.
fn node_error((sweep, f): (Sweep, NodeFailure), j: usize, report: SolveReport) -> FpiError {
    FpiError::NodeNotConverged {
        sweep,
        node: f.node,
        outer_iteration: j,
        iterations: f.iterations,
        residual: f.residual,
        report: Box::new(report),
    }
}

/// The profiles one outer iteration works on.
struct Ends<'a> {
    x: &'a mut [Half],
    p: &'a mut [Half],
    hat: &'a mut [Half],
}

impl Ends<'_> {
    /// The outer iterate: x for F1, p for F2.
    fn outer(&mut self, outer_is_x: bool) -> &mut [Half] {
        if outer_is_x {
            self.x
        } else {
            self.p
        }
    }

    /// The two sweeps of outer iteration `j`: F1 costate (in place in p: warm start from the
    /// previous sweep, Step 2) then state (into hat, Step 4); F2 state (in place in x) then
    /// costate (into hat). `k` receives K of the costate sweep.
    #[allow(clippy::too_many_arguments)]
    fn sweep<R: Rhs + ?Sized>(
        &mut self,
        rhs: &R,
        bc: &Boundary,
        outer_is_x: bool,
        (warm_x, warm_p): (bool, bool),
        settings: &NodeSettings,
        (cache_x, cache_p): (&mut [Option<Mat6>], &mut [Option<Mat6>]),
        k: Option<&mut [usize]>,
    ) -> Result<(SweepCount, SweepCount), (Sweep, NodeFailure)> {
        let state = |f| (Sweep::State, f);
        let costate = |f| (Sweep::Costate, f);
        if outer_is_x {
            let c = costate_sweep(rhs, bc, self.x, self.p, warm_p, settings, cache_p, k)
                .map_err(costate)?;
            self.hat.copy_from_slice(self.x);
            let s = state_sweep(rhs, bc, self.p, self.hat, warm_x, settings, cache_x, None)
                .map_err(state)?;
            Ok((s, c))
        } else {
            let s = state_sweep(rhs, bc, self.p, self.x, warm_x, settings, cache_x, None)
                .map_err(state)?;
            self.hat.copy_from_slice(self.p);
            let c = costate_sweep(rhs, bc, self.x, self.hat, warm_p, settings, cache_p, k)
                .map_err(costate)?;
            Ok((s, c))
        }
    }
}

fn add(t: &mut (SweepCount, SweepCount), s: SweepCount, c: SweepCount) {
    t.0.iterations += s.iterations;
    t.0.fallbacks += s.fallbacks;
    t.0.newton_nodes += s.newton_nodes;
    t.1.iterations += c.iterations;
    t.1.fallbacks += c.fallbacks;
    t.1.newton_nodes += c.newton_nodes;
}
