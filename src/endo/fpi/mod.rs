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

use crate::endo::bvp::{join, split, Boundary, Half, Rhs, Y};
use crate::endo::grid::{self, Counted};
use crate::endo::nodal::{costate_sweep, state_sweep, NodeFailure, NodeSettings, SweepCount};
use crate::endo::relax::{direct_proportion_theta, Mat6, Relaxation};
use crate::numerics::anderson::{self, Mixer};
use crate::solver::{Reported, SolveReport, Termination};
use nalgebra::DVector;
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
/// Anderson mixing ([`Mixer::new_problem`]). A workspace of another grid size is
/// cleared.
#[derive(Debug, Clone)]
pub struct FpiWorkspace {
    state: Vec<Option<Mat6>>,
    costate: Vec<Option<Mat6>>,
    accel: Mixer,
}

impl Default for FpiWorkspace {
    fn default() -> Self {
        Self {
            state: Vec::new(),
            costate: Vec::new(),
            accel: Mixer::new(0, anderson::FPI),
        }
    }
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
            self.accel = Mixer::new(depth, anderson::FPI);
        }
        if self.accel.depth() != depth {
            self.accel = Mixer::new(depth, anderson::FPI);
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
///
/// Outer iteration j: the inner tolerance ([`inner_tolerance`]), the two sweeps
/// ([`Ends::sweep`]; after a failure from an Anderson iterate once more from the plain
/// step, [`OuterStep::retreat`]), the outer residual of Eq. 5.13 ([`outer_residual`]), the
/// stopping test, and the relaxed step of Eq. 5.14 / 5.28 ([`OuterStep::take`]).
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
    let mut tally = Tally::new(n);
    let (mut last_step, mut residual) = (0.0, f64::INFINITY);
    let mut stop_at = opts.outer_tol;
    work.fit(n, opts.outer_anderson);
    let FpiWorkspace {
        state,
        costate,
        accel,
    } = work;
    let mut step = OuterStep {
        accel,
        retreat: None,
        restarts: 0,
    };
    let failed = |termination, done| Box::new(rhs.report("fpi", termination, done, start, vec![]));
    for j in 1..=opts.max_outer {
        if opts.inner_forcing > 0.0 {
            settings.tol = inner_tolerance(opts, j, residual, n);
        }
        let warm = (
            opts.warm_start && (tally.sweeps_x > 0 || opts.guess_start),
            opts.warm_start && (tally.sweeps_p > 0 || opts.guess_start),
        );
        let k = (tally.sweeps_p == 0).then_some(tally.first.as_mut_slice());
        let mut ends = Ends {
            x: &mut x,
            p: &mut p,
            hat: &mut hat,
        };
        let caches = (&mut state[..], &mut costate[..]);
        let mut attempt = ends.sweep(&rhs, bc, outer_is_x, warm, &settings, caches, k);
        if attempt.is_err() && step.retreat(ends.outer(outer_is_x)) {
            let caches = (&mut state[..], &mut costate[..]);
            attempt = ends.sweep(&rhs, bc, outer_is_x, warm, &settings, caches, None);
        }
        let (s, c) = attempt.map_err(|node| {
            node_error(
                node,
                j,
                *failed(Termination::InnerFailed, (j - 1, residual)),
            )
        })?;
        tally.add(s, c);
        let z = if outer_is_x { &mut x } else { &mut p };
        residual = outer_residual(z, &hat);
        if !residual.is_finite() {
            return Err(FpiError::OuterNotConverged {
                report: failed(Termination::NonFinite, (j, residual)),
            });
        }
        if j == 1 {
            stop_at = stop_at.max(opts.outer_reduction * residual);
        }
        if residual <= stop_at {
            if outer_is_x {
                x = hat;
            } else {
                // F2: the state of the converged costates (Sec. 5.2.2).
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
                .map_err(|node| {
                    let report = *failed(Termination::InnerFailed, (j, residual));
                    node_error((Sweep::State, node), j, report)
                })?;
                tally.add_state(s);
            }
            let report = tally.report(opts.algorithm, (j, residual), step.restarts, &rhs, start);
            let y = x.iter().zip(&p).map(|(a, b)| join(a, b)).collect();
            return Ok((y, report));
        }
        let kappa = outer_kappa(opts, j, last_step, residual);
        step.take(z, &hat, kappa);
        last_step = kappa.abs() * residual;
    }
    Err(FpiError::OuterNotConverged {
        report: failed(Termination::MaxIterations, (opts.max_outer, residual)),
    })
}

/// The tolerance of the nodal fixed points in outer iteration j under inexact inner solves
/// ([`FpiOptions::inner_forcing`]): the forcing times the last outer residual (the outer
/// tolerance before the first) per node, at most [`INEXACT_CAP`], at least `inner_tol`.
fn inner_tolerance(opts: &FpiOptions, j: usize, residual: f64, n: usize) -> f64 {
    let last = if j == 1 { opts.outer_tol } else { residual };
    let loose = (opts.inner_forcing * last / n as f64).min(INEXACT_CAP);
    opts.inner_tol.max(loose)
}

/// The outer residual of Eq. 5.13, sum_i |z-hat_i - z_i|_2 over the nodes (F1: z = x;
/// F2: z = p, its costate analogue).
fn outer_residual(z: &[Half], hat: &[Half]) -> f64 {
    z.iter().zip(hat).map(|(a, b)| (b - a).norm()).sum()
}

/// kappa of the outer step in iteration j: constant, Eq. 5.36 on the outer residuals
/// (only without Anderson mixing), else 1.
fn outer_kappa(opts: &FpiOptions, j: usize, last_step: f64, residual: f64) -> f64 {
    match opts.outer {
        Relaxation::Constant { theta } => theta,
        Relaxation::DirectProportion { c } if opts.outer_anderson == 0 => {
            direct_proportion_theta(c, j - 1, last_step, residual)
        }
        _ => 1.0,
    }
}

/// The outer step: Eq. 5.14 (F1) / Eq. 5.28 (F2) through the Anderson mixer, and the way
/// back to the plain step when an extrapolated iterate makes a sweep fail.
///
/// Why mix: the outer loop of F1 is the fixed-point iteration x = xi(theta(x)) of
/// Eq. 5.21, and a scalar kappa contracts only if every eigenvalue lambda of D_x
/// (Eq. 5.22) gives |1 + kappa (lambda - 1)| < 1, at the rate of the worst mode. The
/// atmospheric problem has modes near lambda = 1 (on ch6-m4 the lift-off yaw of the primer
/// creeps by about 5e-4 rad per iteration) next to modes with lambda < -1 (kappa = 1 then
/// cycles), so no kappa is fast; the multisecant step needs no derivative. The mixer works
/// on the profile of nodes as one vector (6 numbers per node, the boundary node's
/// difference zero); with no history (or depth 0) its step is Eq. 5.14 exactly.
struct OuterStep<'a> {
    accel: &'a mut Mixer,
    /// The plain Eq. 5.14 step, kept while the current iterate is an Anderson extrapolation.
    retreat: Option<Vec<Half>>,
    restarts: usize,
}

impl OuterStep<'_> {
    /// Move the outer iterate `z` to the next one from the sweep result `hat` with
    /// relaxation `kappa`; the boundary node is fixed (its difference is zero).
    fn take(&mut self, z: &mut [Half], hat: &[Half], kappa: f64) {
        let plain: Vec<Half> = z
            .iter()
            .zip(hat)
            .map(|(a, b)| a + (b - a) * kappa)
            .collect();
        let next = self.accel.next(&flat(z), &flat(hat), kappa);
        let next: Vec<Half> = next
            .as_slice()
            .chunks(6)
            .map(Half::from_column_slice)
            .collect();
        self.retreat = (next != plain).then_some(plain);
        z.copy_from_slice(&next);
    }

    /// If the current iterate is an Anderson extrapolation, replace it by the plain step
    /// and forget the mixer's history (true); else false.
    fn retreat(&mut self, z: &mut [Half]) -> bool {
        let Some(plain) = self.retreat.take() else {
            return false;
        };
        z.copy_from_slice(&plain);
        self.accel.reset();
        self.restarts += 1;
        true
    }
}

/// A profile of nodes as one vector, node after node.
fn flat(v: &[Half]) -> DVector<f64> {
    DVector::from_iterator(6 * v.len(), v.iter().flat_map(|h| h.iter().copied()))
}

/// The sweep counts of one solve.
struct Tally {
    /// K of the first costate sweep (Tables 6.6-6.8).
    first: Vec<usize>,
    /// Nodal work summed over the state sweeps and over the costate sweeps.
    totals: (SweepCount, SweepCount),
    sweeps_x: usize,
    sweeps_p: usize,
}

impl Tally {
    fn new(n: usize) -> Self {
        Self {
            first: vec![0; n],
            totals: Default::default(),
            sweeps_x: 0,
            sweeps_p: 0,
        }
    }

    /// One state sweep and one costate sweep.
    fn add(&mut self, s: SweepCount, c: SweepCount) {
        add(&mut self.totals, s, c);
        self.sweeps_x += 1;
        self.sweeps_p += 1;
    }

    /// One state sweep alone.
    fn add_state(&mut self, s: SweepCount) {
        add(&mut self.totals, s, SweepCount::default());
        self.sweeps_x += 1;
    }

    fn report<R: Rhs + ?Sized>(
        self,
        algorithm: Algorithm,
        (outer_iterations, outer_residual): (usize, f64),
        anderson_restarts: usize,
        rhs: &Counted<R>,
        start: Instant,
    ) -> FpiReport {
        let totals = self.totals;
        FpiReport {
            algorithm,
            outer_iterations,
            outer_residual,
            first_costate_sweep: SweepStats::new(self.first),
            inner_state_iterations: totals.0.iterations,
            inner_costate_iterations: totals.1.iterations,
            state_sweeps: self.sweeps_x,
            costate_sweeps: self.sweeps_p,
            fallbacks: totals.0.fallbacks + totals.1.fallbacks,
            newton_nodes: totals.0.newton_nodes + totals.1.newton_nodes,
            anderson_restarts,
            rhs_evaluations: rhs.rhs_calls.get(),
            jacobian_evaluations: rhs.jacobian_calls.get(),
            wall_ms: start.elapsed().as_secs_f64() * 1e3,
        }
    }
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
