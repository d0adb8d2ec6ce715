//! The Finite Difference (FD) method of Sec. 5.2.1: the box scheme of Eq. 5.5 on the
//! uniform grid, solved by Newton's method with the block elimination of [`super::block`].
//!
//! Unknowns y_0..y_N; equations, all in units of y:
//! - E_0 = x_0 - x0 (Eq. 5.3),
//! - E_i = y_i - y_{i-1} - h f(tau_{i-1/2}, (y_i + y_{i-1})/2), i = 1..N (Eq. 5.5 times h),
//! - E_{N+1} = p_N - p1 (Eq. 5.4).
//!
//! Step control (damped Newton): the Newton correction dy solves J dy = -E; the step
//! y + lambda dy takes lambda = 1, 1/2, 1/4, ... (at most `max_halvings` halvings), the
//! first for which the sum of squares phi = |E|_2^2 satisfies the Armijo test
//! phi(y + lambda dy) <= (1 - 2e-4 lambda) phi(y). Convergence: |E|_inf <= residual_tol
//! and |dy|_inf <= step_tol at the same iterate (the final correction is applied).
//! Chord iterations (not in the dissertation): after an accepted correction of at most
//! [`CHORD_STEP`] the next iteration reuses the Jacobian blocks and their factorisation in
//! the block elimination ([`Staircase::resolve`]; the Jacobian then moves by
//! O(|dy|), the convergence stays superlinear in practice); on the lift-off plans this saves
//! 6-14 % of the work at the cost of an occasional extra iteration. The blocks also carry
//! over to the next solve of the same model on the same grid ([`solve_fd_carried`]: the
//! next junction iteration, whose first iteration is then a chord iteration).
//! Stall: an iteration whose accepted lambda is below [`STALL_LAMBDA`] is stalled; after
//! `max_stalled_iterations` stalled iterations in a row the solve gives up
//! ([`FdError::Stalled`]; off by default).

use super::block::{Block, SingularBlock, Staircase};
use super::bvp::{split, Boundary, Half, Rhs, Y};
use super::grid::{self, Counted, SetupError};
use crate::solver::{Reported, SolveReport, Termination};
use std::time::Instant;
use thiserror::Error;

/// Settings of the FD Newton iteration (nondimensional units of Sec. 3.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FdOptions {
    /// Largest |E|_inf at convergence; range (0, inf). Default 1e-11.
    pub residual_tol: f64,
    /// Largest Newton correction |dy|_inf at convergence; range (0, inf). Default 1e-9
    /// (quadratic convergence leaves an error of order its square).
    pub step_tol: f64,
    /// Most Newton iterations; range [1, 10000]. Default 50.
    pub max_iterations: usize,
    /// Most step halvings per iteration; range [0, 60]. Default 30.
    pub max_halvings: usize,
    /// Most consecutive stalled iterations (accepted lambda < [`STALL_LAMBDA`]) before the
    /// solve gives up; range [1, 10000]. Default 10000 (never before `max_iterations`).
    pub max_stalled_iterations: usize,
}

/// Chord iterations: after an accepted correction with |dy|_inf at most this, the next
/// iteration keeps the Jacobian blocks of the last (its error changes J by O(|dy|)).
pub const CHORD_STEP: f64 = 1e-3;

/// An accepted step length below this (6 or more halvings) counts as a stalled iteration.
pub const STALL_LAMBDA: f64 = 1.0 / 32.0;
/// Sufficient decrease of the line search: phi(y + lambda dy) <= (1 - c lambda) phi(y) with
/// c = 2e-4 (half of the 1e-4 of the Armijo rule on |E|^2, Dennis and Schnabel's value, in
/// the form the module docs give).
pub const ARMIJO_C: f64 = 2e-4;

impl Default for FdOptions {
    fn default() -> Self {
        Self {
            residual_tol: 1e-11,
            step_tol: 1e-9,
            max_iterations: 50,
            max_halvings: 30,
            max_stalled_iterations: 10_000,
        }
    }
}

impl FdOptions {
    /// Check every field against its documented range.
    pub fn validate(&self) -> Result<(), FdError> {
        let bad = |name, value, expected| {
            Err(FdError::InvalidOption {
                name,
                value,
                expected,
            })
        };
        if !(self.residual_tol > 0.0 && self.residual_tol.is_finite()) {
            return bad("residual_tol", self.residual_tol, "range (0, inf)");
        }
        if !(self.step_tol > 0.0 && self.step_tol.is_finite()) {
            return bad("step_tol", self.step_tol, "range (0, inf)");
        }
        if !(1..=10_000).contains(&self.max_iterations) {
            return bad(
                "max_iterations",
                self.max_iterations as f64,
                "range [1, 10000]",
            );
        }
        if self.max_halvings > 60 {
            return bad("max_halvings", self.max_halvings as f64, "range [0, 60]");
        }
        if !(1..=10_000).contains(&self.max_stalled_iterations) {
            return bad(
                "max_stalled_iterations",
                self.max_stalled_iterations as f64,
                "range [1, 10000]",
            );
        }
        Ok(())
    }
}

/// Statistics of a converged FD solve.
#[derive(Debug, Clone, PartialEq)]
pub struct FdReport {
    /// Newton iterations (linear solves applied).
    pub iterations: usize,
    /// |E|_inf at the returned profile.
    pub residual_norm: f64,
    /// |lambda dy|_inf of the last iteration.
    pub step_norm: f64,
    /// Step halvings over all iterations.
    pub halvings: usize,
    pub rhs_evaluations: usize,
    pub jacobian_evaluations: usize,
    pub wall_ms: f64,
    /// |E|_inf of the initial profile and after each iteration.
    pub history: Vec<f64>,
}

impl Reported for FdReport {
    /// The Newton iteration's work in the common shape (the residual is |E|_inf).
    fn solve_report(&self) -> SolveReport {
        SolveReport {
            solver: "fd",
            termination: Termination::Converged,
            iterations: self.iterations,
            residual: self.residual_norm,
            rhs_evaluations: self.rhs_evaluations,
            jacobian_evaluations: self.jacobian_evaluations,
            wall_ms: self.wall_ms,
            history: self.history.clone(),
        }
    }
}

/// Why an FD solve failed. Every failure of the Newton iteration carries the report of
/// the iterations done ([`FdError::report`]: iterations accepted, |E|_inf at the last
/// accepted profile, evaluations, the termination reason, the history).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FdError {
    #[error("FD option {name} = {value}: {expected}")]
    InvalidOption {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error("FD setup: {0}")]
    Setup(#[from] SetupError),
    #[error("FD did not converge in {} Newton iterations: residual {:e}, last step {step:e}", .report.iterations, .report.residual)]
    NotConverged { step: f64, report: Box<SolveReport> },
    #[error("FD step halving failed in Newton iteration {iteration}: residual {:e} not decreased", .report.residual)]
    LineSearchFailed {
        iteration: usize,
        report: Box<SolveReport>,
    },
    #[error("FD stalled: {stalled} Newton iterations in a row up to {} took steps below 1/32 (residual {:e})", .report.iterations, .report.residual)]
    Stalled {
        stalled: usize,
        report: Box<SolveReport>,
    },
    #[error("FD Jacobian block of interval {interval} singular in Newton iteration {iteration} (residual {:e})", .report.residual)]
    SingularBlock {
        interval: usize,
        iteration: usize,
        report: Box<SolveReport>,
    },
    #[error("FD residual not finite at the initial profile (interval {interval})")]
    NonFiniteResidual {
        interval: usize,
        report: Box<SolveReport>,
    },
}

impl FdError {
    /// The work done before the failure: `None` when the iteration did not start (an
    /// invalid option or setup).
    pub fn report(&self) -> Option<&SolveReport> {
        match self {
            FdError::InvalidOption { .. } | FdError::Setup(_) => None,
            FdError::NotConverged { report, .. }
            | FdError::LineSearchFailed { report, .. }
            | FdError::Stalled { report, .. }
            | FdError::SingularBlock { report, .. }
            | FdError::NonFiniteResidual { report, .. } => Some(report),
        }
    }
}

/// Residuals E (N + 2 blocks: E_0 in rows 0..6 of e[0], E_1..E_N, E_{N+1} in rows 6..12
/// of e[N+1]) and phi = |E|_2^2; returns (phi, |E|_inf) or the first non-finite interval.
/// `memo[i - 1]` keeps what the right-hand side at the midpoint of interval i found, for
/// the Jacobian there in the next Newton iteration ([`Rhs::jacobian_memo`]).
fn residual<R: Rhs + ?Sized>(
    rhs: &R,
    bc: &Boundary,
    y: &[Y],
    e: &mut [Y],
    memo: &mut [R::Memo],
) -> Result<(f64, f64), usize> {
    let n = bc.n;
    let (x_first, _) = split(&y[0]);
    let (_, p_last) = split(&y[n]);
    e[0] = super::bvp::join(&(x_first - bc.x0), &Half::zeros());
    e[n + 1] = super::bvp::join(&Half::zeros(), &(p_last - bc.p1));
    for i in 1..=n {
        let mid = (y[i] + y[i - 1]) * 0.5;
        let (f, m) = rhs.rhs_memo(grid::tau_mid(bc, i), &mid);
        memo[i - 1] = m;
        e[i] = y[i] - y[i - 1] - f * bc.step(i);
        if !e[i].iter().all(|v| v.is_finite()) {
            return Err(i);
        }
    }
    let phi = e.iter().map(|v| v.norm_squared()).sum();
    let inf = e.iter().map(|v| v.amax()).fold(0.0, f64::max);
    Ok((phi, inf))
}

/// Solve Eqs. 5.3-5.5 on the grid of `bc` from the initial profile `guess` (N + 1 nodes;
/// its x_0 and p_N need not match the boundary values). Returns y_0..y_N.
///
/// Each iteration: the Newton correction of the linearised Eq. 5.5 ([`newton_correction`],
/// a chord iteration after a small step), the damped step along it ([`damped_step`]), the
/// convergence and stall tests of the module docs.
pub fn solve_fd<R: Rhs + ?Sized>(
    rhs: &R,
    bc: &Boundary,
    guess: &[Y],
    opts: &FdOptions,
) -> Result<(Vec<Y>, FdReport), FdError> {
    solve_fd_carried(rhs, bc, guess, opts, &mut None)
}

/// The factored Jacobian blocks of an FD solve's last Newton correction, carried to the
/// next solve of the same right-hand side on the same grid ([`solve_fd_carried`]).
#[derive(Debug, Clone)]
pub struct FdCarry {
    ws: Staircase,
    grid: (f64, f64, usize, Vec<f64>),
}

fn grid_key(bc: &Boundary) -> (f64, f64, usize, Vec<f64>) {
    (bc.tau0, bc.tau1, bc.n, bc.events.clone())
}

/// [`solve_fd`] with the factorisation of the last solve of the same right-hand side
/// (`carry`, the caller keeps it to one model): the Jacobian of Eqs. 5.3-5.5 does not
/// depend on the boundary values x0 and p1 (constants in E_0 and E_{N+1}), so a solve that
/// changes only them and starts from the last solve's profile (the next junction
/// iteration of Sec. 5.1, a new p(tau_1)) has that Jacobian at its start to O(|dy|) of the
/// last correction: its first iteration is a chord iteration on the carried blocks. On a
/// grid other than the carry's it starts afresh. On success `carry` holds this solve's
/// blocks, on failure nothing.
pub fn solve_fd_carried<R: Rhs + ?Sized>(
    rhs: &R,
    bc: &Boundary,
    guess: &[Y],
    opts: &FdOptions,
    carry: &mut Option<FdCarry>,
) -> Result<(Vec<Y>, FdReport), FdError> {
    let start = Instant::now();
    let carried = carry.take();
    opts.validate()?;
    grid::check(bc, guess)?;
    let rhs = Counted::new(rhs);
    let mut nw = Newton::new(guess, bc.n);
    let key = grid_key(bc);
    let mut chord_first = false;
    if let Some(c) = carried.filter(|c| c.grid == key) {
        nw.ws = c.ws;
        chord_first = true;
    }
    let (mut phi, mut res) =
        residual(&rhs, bc, &nw.y, &mut nw.e, &mut nw.memo).map_err(|interval| {
            let report = rhs.report("fd", Termination::NonFinite, (0, f64::NAN), start, vec![]);
            FdError::NonFiniteResidual {
                interval,
                report: Box::new(report),
            }
        })?;
    let mut history = vec![res];
    let (mut halvings, mut step, mut stalled) = (0, f64::INFINITY, 0);
    for iteration in 1..=opts.max_iterations {
        if let Err(SingularBlock { interval }) = newton_correction(
            &rhs,
            bc,
            &mut nw,
            step <= CHORD_STEP || (iteration == 1 && chord_first),
        ) {
            let done = (iteration - 1, res);
            let report = rhs.report("fd", Termination::SingularJacobian, done, start, history);
            return Err(FdError::SingularBlock {
                interval,
                iteration,
                report: Box::new(report),
            });
        }
        let full = nw.dy.iter().map(|v| v.amax()).fold(0.0, f64::max);
        let Some((lambda, halving)) =
            damped_step(&rhs, bc, &mut nw, (&mut phi, &mut res), full, opts)
        else {
            let done = (iteration - 1, res);
            let report = rhs.report("fd", Termination::LineSearchFailed, done, start, history);
            return Err(FdError::LineSearchFailed {
                iteration,
                report: Box::new(report),
            });
        };
        halvings += halving;
        step = full * lambda;
        history.push(res);
        stalled = if lambda < STALL_LAMBDA {
            stalled + 1
        } else {
            0
        };
        if res <= opts.residual_tol && step <= opts.step_tol {
            let report = FdReport {
                iterations: iteration,
                residual_norm: res,
                step_norm: step,
                halvings,
                rhs_evaluations: rhs.rhs_calls.get(),
                jacobian_evaluations: rhs.jacobian_calls.get(),
                wall_ms: start.elapsed().as_secs_f64() * 1e3,
                history,
            };
            *carry = Some(FdCarry {
                ws: nw.ws,
                grid: key,
            });
            return Ok((nw.y, report));
        }
        if stalled >= opts.max_stalled_iterations {
            let report = rhs.report("fd", Termination::Stalled, (iteration, res), start, history);
            return Err(FdError::Stalled {
                stalled,
                report: Box::new(report),
            });
        }
    }
    let done = (opts.max_iterations, res);
    Err(FdError::NotConverged {
        step,
        report: Box::new(rhs.report("fd", Termination::MaxIterations, done, start, history)),
    })
}

/// The profiles and work arrays of one FD solve.
struct Newton<M> {
    /// The current profile y_0..y_N and the trial profile of the line search.
    y: Vec<Y>,
    trial: Vec<Y>,
    /// The residuals E_0..E_{N+1} of the last profile evaluated (see [`residual`]).
    e: Vec<Y>,
    /// The Newton correction.
    dy: Vec<Y>,
    /// The block elimination, holding the factored blocks of the last Jacobian.
    ws: Staircase,
    /// The memos of the residual at y and at the trial profile (swapped with them).
    memo: Vec<M>,
    memo_trial: Vec<M>,
    /// The right sides of a chord iteration.
    r_chord: Vec<Y>,
}

impl<M: Clone + Default> Newton<M> {
    fn new(guess: &[Y], n: usize) -> Self {
        let memo = vec![M::default(); n];
        Self {
            y: guess.to_vec(),
            trial: guess.to_vec(),
            e: vec![Y::zeros(); n + 2],
            dy: vec![Y::zeros(); n + 1],
            ws: Staircase::new(n),
            memo_trial: memo.clone(),
            memo,
            r_chord: vec![Y::zeros(); n],
        }
    }
}

/// The Newton correction dy of Eqs. 5.3-5.5 at y: J dy = -E with the blocks
/// S_i = -I - (h/2) J_i, T_i = I - (h/2) J_i of interval i (J_i the Jacobian of the
/// right-hand side at the midpoint, Eq. 5.5 differentiated), by block elimination. A
/// `chord` iteration keeps the blocks, so the factorisation, of the last iteration and
/// solves only for the new right side.
fn newton_correction<R: Rhs + ?Sized>(
    rhs: &R,
    bc: &Boundary,
    nw: &mut Newton<R::Memo>,
    chord: bool,
) -> Result<(), SingularBlock> {
    let n = bc.n;
    let e = &nw.e;
    let (r0, rn) = (-e[0].fixed_rows::<6>(0), -e[n + 1].fixed_rows::<6>(6));
    if chord {
        for (r, ei) in nw.r_chord.iter_mut().zip(&e[1..=n]) {
            *r = -ei;
        }
        return nw.ws.resolve(&r0, &nw.r_chord, &rn, &mut nw.dy);
    }
    let eye = Block::identity();
    let y = &nw.y;
    nw.ws.start(&r0);
    for i in 1..=n {
        let mid = (y[i] + y[i - 1]) * 0.5;
        let jh =
            rhs.jacobian_memo(grid::tau_mid(bc, i), &mid, &nw.memo[i - 1]) * (0.5 * bc.step(i));
        nw.ws.push(&(-eye - jh), &(eye - jh), &(-e[i]))?;
    }
    nw.ws.finish(&rn, &mut nw.dy);
    Ok(())
}

/// The damped Newton step y + lambda dy, lambda = 1, 1/2, 1/4, ... (at most
/// `max_halvings` halvings), the first that passes the Armijo test
/// phi(y + lambda dy) <= (1 - [`ARMIJO_C`] lambda) phi(y), or any full step once y and dy
/// meet the tolerances (`full` = |dy|_inf). On success y and its residual (`phi`, `res` =
/// |E|_2^2, |E|_inf) move to the accepted profile; returns (lambda, halvings), or `None`
/// when no step was accepted.
fn damped_step<R: Rhs + ?Sized>(
    rhs: &R,
    bc: &Boundary,
    nw: &mut Newton<R::Memo>,
    (phi, res): (&mut f64, &mut f64),
    full: f64,
    opts: &FdOptions,
) -> Option<(f64, usize)> {
    let mut lambda = 1.0;
    for halving in 0..=opts.max_halvings {
        for (t, (a, d)) in nw.trial.iter_mut().zip(nw.y.iter().zip(&nw.dy)) {
            *t = a + d * lambda;
        }
        if let Ok((phi_t, res_t)) = residual(rhs, bc, &nw.trial, &mut nw.e, &mut nw.memo_trial) {
            let small = *res <= opts.residual_tol && full <= opts.step_tol;
            if small || phi_t <= (1.0 - ARMIJO_C * lambda) * *phi {
                (*phi, *res) = (phi_t, res_t);
                std::mem::swap(&mut nw.y, &mut nw.trial);
                std::mem::swap(&mut nw.memo, &mut nw.memo_trial);
                return Some((lambda, halving));
            }
        }
        lambda *= 0.5;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::endo::bvp::join;

    /// y' = 2 (y - atan(y)) / h on one interval: E_1 = 2 atan((y_0 + y_1)/2) - 2 y_0, so
    /// with x_0 = 0 the state part is Newton on atan(x/2) = 0, which from x = 1e4 overshoots
    /// (full step -1.6e8) and takes lambda ~ 8 / (pi x) < 1/64 while |x| > 160.
    struct Overshoot {
        h: f64,
    }

    impl Rhs for Overshoot {
        type Memo = ();
        fn rhs(&self, _tau: f64, y: &Y) -> Y {
            y.map(|v| 2.0 * (v - v.atan()) / self.h)
        }
    }

    /// The stall limit stops the damped Newton iteration after that many stalled
    /// iterations in a row (pinned: at iteration 2 with a limit of 2); without it the same
    /// start converges; the option's range is checked.
    #[test]
    fn fd_gives_up_after_consecutive_stalled_iterations() {
        let h = 0.5;
        let bc = Boundary::new(0.0, h, 1, Half::zeros(), Half::zeros(), &[]);
        let guess = vec![Y::zeros(), join(&Half::repeat(1e4), &Half::zeros())];
        let rhs = Overshoot { h };
        let (y, report) = solve_fd(&rhs, &bc, &guess, &FdOptions::default()).unwrap();
        assert!(y[1].amax() < 1e-9 && report.halvings >= 10, "{report:?}");
        let opts = FdOptions {
            max_stalled_iterations: 2,
            ..FdOptions::default()
        };
        match solve_fd(&rhs, &bc, &guess, &opts) {
            Err(FdError::Stalled { stalled: 2, report }) => {
                assert_eq!(report.iterations, 2);
                assert_eq!(report.termination, Termination::Stalled);
                assert!(report.residual > 1.0, "{report:?}");
            }
            other => panic!("{other:?}"),
        }
        let bad = FdOptions {
            max_stalled_iterations: 0,
            ..FdOptions::default()
        };
        assert!(matches!(
            bad.validate(),
            Err(FdError::InvalidOption {
                name: "max_stalled_iterations",
                ..
            })
        ));
    }
}
