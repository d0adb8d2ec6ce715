//! The inner loops of the FPI method (Sec. 5.2.2): the nodal fixed points of Eq. 5.6,
//! x_i = zeta_i(x_i) (Eqs. 5.9, 5.12), swept forward, and of Eq. 5.7,
//! p_{i-1} = eta_i(p_{i-1}) (Eqs. 5.10, 5.11), swept backward. Eq. 5.10 prints
//! p_i = eta_i(p_i); Eq. 5.7 shows that interval i determines p_{i-1} from p_i.
//!
//! One nodal iteration is z^{l+1} = Theta g(z^l) + (I - Theta) z^l (Eq. 5.52), Theta from
//! [`Relaxation`]. It stops at the first l with |g(z^l) - z^l|_inf <= tol max(1, |g|_inf) (a residual
//! test, independent of Theta) and returns g(z^l); K, the iteration count, is the number of
//! evaluations of g.
//!
//! Full-matrix fallback (an option, on by default; not in the dissertation). A scalar or
//! diagonal Theta cannot make the iteration contract when G = dg/dz has eigenvalues on both
//! sides of 1 (Eqs. 5.49-5.50 then give disjoint intervals, and Eq. 5.63 fails). The
//! atmospheric model produces such nodes: where p_V is nearly parallel to V_r
//! (Phi = angle(p_V, V_r) below the optimal angle of attack at Phi = 0, about 0.01 rad,
//! which is not 0 because C_A'(0) + C_N(0) != 0) the optimal 1_b is offset from V_r towards
//! the direction of the part of p_V normal to V_r, which turns at a rate 1/Phi with V_r; G
//! then has a real eigenvalue well above 1 next to eigenvalues below 1 (ch6-m4: 4.13 and
//! -0.165 at Phi = 6.6e-4). When the configured iteration stalls there (no new least
//! residual in [`STALL_WINDOW`] iterations), exhausts its iterations or meets a non-finite
//! residual, the node is solved again with the full matrix Theta = (I - G)^{-1}: the Theta
//! of Eq. 5.52 that makes M of Eq. 5.57 vanish, i.e. Newton's method on z - g(z) = 0, with
//! step halving on |g(z) - z|_inf, started from the least-residual iterate of the failed
//! attempt, then from the nodal start, then from the neighbouring node (its basin can be
//! small: the sensitivity grows like 1/Phi). The fixed point, the residual test and the
//! tolerance are the same; a node where all of this fails is still an error. K then counts
//! the evaluations of all attempts.

use super::bvp::{join, split, Boundary, Half, Jac, Rhs, Y};
use super::grid::tau_mid;
use super::relax::{
    direct_proportion_theta, matrix_norm_theta, spectral_radius_theta, Mat6, Relaxation,
};

/// Iterations without a new least residual after which a nodal iteration counts as stalled
/// and the full-matrix fallback takes over (only with the fallback on). A contracting
/// iteration lowers its residual every step or two; 30 is far beyond that.
pub const STALL_WINDOW: usize = 30;

/// Most step halvings of one full-matrix (Newton) step.
const MAX_HALVINGS: usize = 30;

/// When Theta of SpectralRadius / MatrixNorm is recomputed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ThetaUpdate {
    /// From G at every iterate (Sec. 5.2.5: "at each step of the iteration").
    EveryIteration,
    /// From G at the starting iterate of each node only (one Jacobian per node).
    FirstIteration,
    /// Not in the dissertation: G is kept per node from one sweep to the next (and within
    /// a node's iterations) and taken afresh only where an iteration lowers the residual
    /// by less than [`REUSE_RATIO`] (and at a node's first solve). Between outer
    /// iterations a node moves little, so its G stays good and most nodes need none.
    Reuse,
}

/// Under [`ThetaUpdate::Reuse`], G is taken afresh when |g(z) - z|_inf falls by less than
/// this factor in one iteration. With the full-matrix Theta a stored G makes the
/// iteration contract at a rate |(I - G_stored)^{-1} (G - G_stored)|; 0.25 still reaches
/// 1e-13 from 1e-5 in about 12 cheap iterations, while one Jacobian of the heads-up model
/// (central differences, 24 right-hand sides) costs about as much as 24.
pub const REUSE_RATIO: f64 = 0.25;

/// Settings of one nodal iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NodeSettings {
    pub relax: Relaxation,
    pub update: ThetaUpdate,
    pub tol: f64,
    pub max_iter: usize,
    /// Re-solve a failing node with the full-matrix Theta = (I - G)^{-1} (module docs).
    pub newton_fallback: bool,
}

/// Counters of a sweep.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct SweepCount {
    pub iterations: usize,
    /// Updates where SpectralRadius had no admissible theta, plus rows where Eq. 5.63
    /// failed under MatrixNorm.
    pub fallbacks: usize,
    /// Nodes solved by the full-matrix fallback (module docs).
    pub newton_nodes: usize,
}

/// A node that did not converge: node index, K so far, last residual.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NodeFailure {
    pub node: usize,
    pub iterations: usize,
    pub residual: f64,
}

/// f at (tau, y) and, when `need`, df/dy there (reusing what f found, [`Rhs::rhs_memo`]).
fn rhs_and_jacobian<R: Rhs + ?Sized>(rhs: &R, tau: f64, y: &Y, need: bool) -> (Y, Option<Jac>) {
    if need {
        let (f, memo) = rhs.rhs_memo(tau, y);
        (f, Some(rhs.jacobian_memo(tau, y, &memo)))
    } else {
        (rhs.rhs(tau, y), None)
    }
}

/// The nodal map of Eq. 5.6, zeta_i(z) = x_{i-1} + h f1(tau, (z + x_{i-1})/2, pm) with
/// pm = (p_i + p_{i-1})/2, and, when `need`, G = (h/2) df1/dx (Eq. 5.15).
fn zeta<R: Rhs + ?Sized>(
    rhs: &R,
    tau: f64,
    h: f64,
    x_prev: &Half,
    pm: &Half,
    z: &Half,
    need: bool,
) -> (Half, Mat6) {
    let y = join(&((z + x_prev) * 0.5), pm);
    let (f, jac) = rhs_and_jacobian(rhs, tau, &y, need);
    let (f1, _) = split(&f);
    let jac = match jac {
        Some(j) => j.fixed_view::<6, 6>(0, 0) * (0.5 * h),
        None => Mat6::zeros(),
    };
    (x_prev + f1 * h, jac)
}

/// The nodal map of Eq. 5.7, eta_i(z) = p_i - h f2(tau, xm, (p_i + z)/2) with
/// xm = (x_i + x_{i-1})/2, and, when `need`, G = -(h/2) df2/dp.
fn eta<R: Rhs + ?Sized>(
    rhs: &R,
    tau: f64,
    h: f64,
    xm: &Half,
    p_next: &Half,
    z: &Half,
    need: bool,
) -> (Half, Mat6) {
    let y = join(xm, &((z + p_next) * 0.5));
    let (f, jac) = rhs_and_jacobian(rhs, tau, &y, need);
    let (_, f2) = split(&f);
    let jac = match jac {
        Some(j) => j.fixed_view::<6, 6>(6, 6) * (-0.5 * h),
        None => Mat6::zeros(),
    };
    (p_next - f2 * h, jac)
}

/// The nodal convergence test: |g(z) - z|_inf <= tol max(1, |g(z)|_inf), relative to the
/// size of the node's values so that rounding in large costates cannot stall the iteration.
fn converged(gz: &Half, residual: f64, tol: f64) -> bool {
    residual <= tol * gz.amax().max(1.0)
}

/// A failed nodal attempt: evaluations of g, the last residual, the iterate with the least
/// residual.
struct Failed {
    evals: usize,
    residual: f64,
    best: Half,
}

/// Solve z = g(z) from z0. `g(z, need_jacobian)` returns g(z) and, when asked, G = dg/dz.
/// `slot` is the node's stored G ([`ThetaUpdate::Reuse`]; untouched otherwise). With the
/// fallback on, a failed relaxed iteration is followed by the full-matrix one from the
/// least-residual iterate, then from z0, then from `alt` (the neighbouring node's value).
pub(crate) fn iterate(
    mut g: impl FnMut(&Half, bool) -> (Half, Mat6),
    z0: Half,
    alt: Half,
    s: &NodeSettings,
    slot: &mut Option<Mat6>,
    count: &mut SweepCount,
) -> Result<(Half, usize), (usize, f64)> {
    let fail = match relaxed(&mut g, z0, s, slot, count) {
        Ok(done) => return Ok(done),
        Err(f) => f,
    };
    if !s.newton_fallback {
        return Err((fail.evals, fail.residual));
    }
    count.newton_nodes += 1;
    let (mut k, mut residual) = (fail.evals, fail.residual);
    let mut tried: Vec<Half> = Vec::with_capacity(3);
    for start in [fail.best, z0, alt] {
        if tried.contains(&start) {
            continue;
        }
        tried.push(start);
        match full_matrix(&mut g, start, s, slot) {
            Ok((z, kn)) => return Ok((z, k + kn)),
            Err((kn, r)) => {
                k += kn;
                residual = r;
            }
        }
    }
    Err((k, residual))
}

/// Theta of Eq. 5.52: diagonal (scalar and diagonal rules) or full ([`Relaxation::FullMatrix`]).
/// A short-lived value, one per nodal iteration: the size difference does not matter.
#[allow(clippy::large_enum_variant)]
enum Theta {
    Diag(Half),
    Full(Mat6),
}

impl Theta {
    /// Theta of the Jacobian rules from G; fallbacks counted into `count`.
    fn from_jacobian(relax: Relaxation, jac: &Mat6, count: &mut SweepCount) -> Self {
        match relax {
            Relaxation::SpectralRadius => match spectral_radius_theta(jac) {
                Some(t) => Theta::Diag(Half::repeat(t)),
                None => {
                    count.fallbacks += 1;
                    Theta::Diag(Half::repeat(1.0))
                }
            },
            Relaxation::MatrixNorm => {
                let (t, failed) = matrix_norm_theta(jac);
                count.fallbacks += failed;
                Theta::Diag(t)
            }
            Relaxation::FullMatrix => match (Mat6::identity() - jac).try_inverse() {
                Some(inv) if inv.iter().all(|v| v.is_finite()) => Theta::Full(inv),
                _ => {
                    count.fallbacks += 1;
                    Theta::Diag(Half::repeat(1.0))
                }
            },
            Relaxation::None
            | Relaxation::Constant { .. }
            | Relaxation::DirectProportion { .. } => Theta::Diag(Half::repeat(1.0)),
        }
    }

    fn apply(&self, r: &Half) -> Half {
        match self {
            Theta::Diag(t) => t.component_mul(r),
            Theta::Full(m) => m * r,
        }
    }
}

/// Eq. 5.52 with the Theta of `s.relax`, G taken as `s.update` says. With the fallback on
/// it also gives up when the iteration stalls ([`STALL_WINDOW`]).
fn relaxed(
    g: &mut impl FnMut(&Half, bool) -> (Half, Mat6),
    z0: Half,
    s: &NodeSettings,
    slot: &mut Option<Mat6>,
    count: &mut SweepCount,
) -> Result<(Half, usize), Failed> {
    let mut z = z0;
    let mut theta = Theta::Diag(Half::repeat(1.0));
    let mut last_step = 0.0;
    let (mut residual, mut previous) = (f64::INFINITY, f64::INFINITY);
    let (mut least, mut since_least, mut best) = (f64::INFINITY, 0usize, z0);
    let failed = |evals, residual, best| Failed {
        evals,
        residual,
        best,
    };
    let jacobian_rule = s.relax.needs_jacobian();
    let reuse = jacobian_rule && s.update == ThetaUpdate::Reuse;
    let mut evals = 0;
    let mut last = (z0, Half::zeros());
    for l in 0..s.max_iter {
        let need = jacobian_rule
            && match s.update {
                ThetaUpdate::EveryIteration => true,
                ThetaUpdate::FirstIteration => l == 0,
                ThetaUpdate::Reuse => slot.is_none(),
            };
        let (gz, mut jac) = g(&z, need);
        evals += 1;
        let mut r = gz - z;
        residual = r.amax();
        if !residual.is_finite() && !reuse {
            return Err(failed(evals, residual, best));
        }
        if converged(&gz, residual, s.tol) {
            return Ok((gz, evals));
        }
        if residual < least {
            (least, since_least, best) = (residual, 0, z);
        } else {
            since_least += 1;
            if s.newton_fallback && since_least >= STALL_WINDOW {
                return Err(failed(evals, residual, best));
            }
        }
        // Reuse: a stored G that no longer contracts by REUSE_RATIO is taken afresh, at the
        // previous iterate when the step made things worse.
        let mut fresh = need;
        let (contracted, improved) = (residual <= REUSE_RATIO * previous, residual < previous);
        if reuse && !need && l > 0 && !contracted {
            if !improved {
                (z, r, residual) = (last.0, last.1, previous);
            }
            jac = g(&z, true).1;
            evals += 1;
            fresh = true;
        }
        if !residual.is_finite() {
            return Err(failed(evals, residual, best));
        }
        last = (z, r);
        previous = residual;
        if fresh {
            theta = Theta::from_jacobian(s.relax, &jac, count);
            if reuse {
                *slot = Some(jac);
            }
        } else if reuse && l == 0 {
            if let Some(stored) = slot.as_ref() {
                theta = Theta::from_jacobian(s.relax, stored, count);
            }
        }
        match s.relax {
            Relaxation::None => theta = Theta::Diag(Half::repeat(1.0)),
            Relaxation::Constant { theta: t } => theta = Theta::Diag(Half::repeat(t)),
            Relaxation::DirectProportion { c } => {
                let t = direct_proportion_theta(c, l, last_step, r.norm());
                theta = Theta::Diag(Half::repeat(t));
            }
            Relaxation::SpectralRadius | Relaxation::MatrixNorm | Relaxation::FullMatrix => {}
        }
        let step = theta.apply(&r);
        last_step = step.norm();
        z += step;
    }
    Err(failed(evals, residual, best))
}

/// The full-matrix fallback: z^{l+1} = z^l + lambda (I - G)^{-1} (g(z^l) - z^l) (Eq. 5.52
/// with Theta = (I - G)^{-1}, so M = 0 in Eq. 5.57), lambda = 1, 1/2, ... (at most
/// [`MAX_HALVINGS`] halvings) until |g(z) - z|_inf falls. Fails on a singular I - G, a
/// non-finite residual, or after `s.max_iter` evaluations of g. Under
/// [`ThetaUpdate::Reuse`] the last G is stored in `slot`.
fn full_matrix(
    g: &mut impl FnMut(&Half, bool) -> (Half, Mat6),
    z0: Half,
    s: &NodeSettings,
    slot: &mut Option<Mat6>,
) -> Result<(Half, usize), (usize, f64)> {
    let mut z = z0;
    let mut evals = 0;
    let mut residual = f64::INFINITY;
    while evals < s.max_iter {
        let (gz, jac) = g(&z, true);
        evals += 1;
        residual = (gz - z).amax();
        if !residual.is_finite() {
            return Err((evals, residual));
        }
        if s.update == ThetaUpdate::Reuse {
            *slot = Some(jac);
        }
        if converged(&gz, residual, s.tol) {
            return Ok((gz, evals));
        }
        let Some(step) = (Mat6::identity() - jac).lu().solve(&(gz - z)) else {
            return Err((evals, residual));
        };
        let mut lambda = 1.0;
        for _ in 0..MAX_HALVINGS {
            let (gt, _) = g(&(z + step * lambda), false);
            evals += 1;
            if (gt - z - step * lambda).amax() < residual {
                break;
            }
            lambda *= 0.5;
        }
        z += step * lambda;
    }
    Err((evals, residual))
}

/// Forward sweep (Eq. 5.12): x[0] = x0, then x[i] = zeta_i(x[i]) for i = 1..N with p
/// given. On entry x[i] is the nodal start when `warm`, else x[i-1] is (the dissertation's
/// choice). `cache` holds the stored G per node ([`ThetaUpdate::Reuse`]). `k` receives K
/// per node i (index i - 1) when given.
#[allow(clippy::too_many_arguments)]
pub(crate) fn state_sweep<R: Rhs + ?Sized>(
    rhs: &R,
    bc: &Boundary,
    p: &[Half],
    x: &mut [Half],
    warm: bool,
    s: &NodeSettings,
    cache: &mut [Option<Mat6>],
    mut k: Option<&mut [usize]>,
) -> Result<SweepCount, NodeFailure> {
    let mut count = SweepCount::default();
    x[0] = bc.x0;
    for i in 1..=bc.n {
        let (tau, xa, pm) = (tau_mid(bc, i), x[i - 1], (p[i] + p[i - 1]) * 0.5);
        let h = bc.step(i);
        let g = |z: &Half, need: bool| zeta(rhs, tau, h, &xa, &pm, z, need);
        let z0 = if warm { x[i] } else { xa };
        let (z, its) = iterate(g, z0, xa, s, &mut cache[i], &mut count).map_err(
            |(iterations, residual)| NodeFailure {
                node: i,
                iterations,
                residual,
            },
        )?;
        x[i] = z;
        count.iterations += its;
        if let Some(k) = k.as_deref_mut() {
            k[i - 1] = its;
        }
    }
    Ok(count)
}

/// Backward sweep (Eq. 5.11): p[N] = p1, then p[i-1] = eta_i(p[i-1]) for i = N..1 with x
/// given. Warm start as in [`state_sweep`] (cold: p[i]). `k` receives K per node i - 1
/// (index i - 1) when given.
#[allow(clippy::too_many_arguments)]
pub(crate) fn costate_sweep<R: Rhs + ?Sized>(
    rhs: &R,
    bc: &Boundary,
    x: &[Half],
    p: &mut [Half],
    warm: bool,
    s: &NodeSettings,
    cache: &mut [Option<Mat6>],
    mut k: Option<&mut [usize]>,
) -> Result<SweepCount, NodeFailure> {
    let mut count = SweepCount::default();
    p[bc.n] = bc.p1;
    for i in (1..=bc.n).rev() {
        let (tau, pb, xm) = (tau_mid(bc, i), p[i], (x[i] + x[i - 1]) * 0.5);
        let h = bc.step(i);
        let g = |z: &Half, need: bool| eta(rhs, tau, h, &xm, &pb, z, need);
        let z0 = if warm { p[i - 1] } else { pb };
        let (z, its) = iterate(g, z0, pb, s, &mut cache[i - 1], &mut count).map_err(
            |(iterations, residual)| NodeFailure {
                node: i - 1,
                iterations,
                residual,
            },
        )?;
        p[i - 1] = z;
        count.iterations += its;
        if let Some(k) = k.as_deref_mut() {
            k[i - 1] = its;
        }
    }
    Ok(count)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::endo::tests::models::Burn;

    /// G of zeta and eta against central differences of the maps (step 1e-6; the maps are
    /// smooth with second derivatives O(h), so truncation and round-off stay below 1e-9).
    #[test]
    fn nodal_jacobians_match_central_differences() {
        let burn = Burn::standard();
        let h = 0.05;
        let a = Half::from([1.0, 0.1, -0.05, 0.02, 1.1, 0.2]);
        let b = Half::from([0.3, -0.2, 0.1, 0.4, 0.9, 0.25]);
        let z = Half::from([0.95, 0.12, -0.03, 0.05, 1.05, 0.18]);
        for map in [zeta::<Burn>, eta::<Burn>] {
            let (_, g) = map(&burn, 0.07, h, &a, &b, &z, true);
            for k in 0..6 {
                let (mut zp, mut zm) = (z, z);
                zp[k] += 1e-6;
                zm[k] -= 1e-6;
                let col = (map(&burn, 0.07, h, &a, &b, &zp, false).0
                    - map(&burn, 0.07, h, &a, &b, &zm, false).0)
                    / 2e-6;
                assert!((col - g.column(k)).amax() < 1e-9, "column {k}");
            }
        }
    }

    /// G of the state node that stalled on ch6-m4 (node 30, outer iteration 2 of the first
    /// junction iteration), measured at its fixed point (Phi = 6.6e-4): eigenvalues 4.13,
    /// -0.165, -0.079, 0.007, 0, 0.
    fn ch6_m4_node_30() -> Mat6 {
        Mat6::from_row_slice(&[
            0.0, 0.0, 0.0, 9.692e-4, 0.0, 0.0, //
            0.0, 0.0, 0.0, 0.0, 9.692e-4, 0.0, //
            0.0, 0.0, 0.0, 0.0, 0.0, 9.692e-4, //
            -6.2745e-2, -2.0270e-1, 1.9040e-1, 2.4310, 2.0484, -2.7058e-1, //
            -1.6159e-1, 5.2416e-1, -2.2282e-1, 2.0487, 1.5783, -2.6250e-1, //
            4.1999e-2, -1.7106e-1, 8.4555e-2, -2.6817e-1, -2.6545e-1, -1.1624e-1,
        ])
    }

    fn settings(relax: Relaxation, newton_fallback: bool) -> NodeSettings {
        NodeSettings {
            relax,
            update: ThetaUpdate::EveryIteration,
            tol: 1e-13,
            max_iter: 300,
            newton_fallback,
        }
    }

    /// On the linear map g(z) = z* + G (z - z*) with the measured G no rule of Sec. 5.2.4
    /// contracts: rho(G) = 4.13, Eq. 5.63 fails on rows 3 and 4 and the Matrix Norm Theta
    /// leaves rho(M) = 1.27, the eigenvalues straddle 1 so Eqs. 5.49-5.50 have no common
    /// theta. The full-matrix fallback solves it (one Newton step on a linear map, then the
    /// confirming evaluation). Counts pinned.
    #[test]
    fn full_matrix_fallback_solves_a_node_no_scalar_or_diagonal_theta_can() {
        let gm = ch6_m4_node_30();
        let star = Half::from([1.02, -0.3, 0.5, 0.04, 0.9, -0.2]);
        let z0 = star + Half::from([1e-3, -2e-3, 5e-4, 3e-3, -1e-3, 2e-3]);
        let map = |z: &Half, _need: bool| (star + gm * (z - star), gm);
        assert!(spectral_radius_theta(&gm).is_none());
        let (theta, failed) = matrix_norm_theta(&gm);
        assert_eq!(failed, 2);
        let m = Mat6::identity() - Mat6::from_diagonal(&theta) + Mat6::from_diagonal(&theta) * gm;
        let rho = |a: &Mat6| {
            a.complex_eigenvalues()
                .iter()
                .map(|l| l.norm())
                .fold(0.0, f64::max)
        };
        assert!((rho(&gm) - 4.13).abs() < 0.01 && (rho(&m) - 1.27).abs() < 0.01);
        let mut ks = Vec::new();
        for relax in [
            Relaxation::None,
            Relaxation::MatrixNorm,
            Relaxation::SpectralRadius,
        ] {
            let mut count = SweepCount::default();
            let r = iterate(map, z0, z0, &settings(relax, false), &mut None, &mut count);
            assert!(
                matches!(r, Err((_, res)) if res.is_nan() || res >= 1e-13),
                "{relax:?}: {r:?}"
            );
            let mut count = SweepCount::default();
            let (z, k) =
                iterate(map, z0, z0, &settings(relax, true), &mut None, &mut count).unwrap();
            assert!((z - star).amax() < 1e-13, "{relax:?}");
            assert_eq!(count.newton_nodes, 1);
            println!("{relax:?}: K = {k}");
            ks.push(k);
        }
        // The relaxed attempt stops STALL_WINDOW iterations after its least residual (the
        // first for None and SpectralRadius, which fall back to theta = 1; the third for
        // MatrixNorm), then Newton: one evaluation with G, one trial, one confirmation.
        assert_eq!(
            ks,
            vec![STALL_WINDOW + 4, STALL_WINDOW + 6, STALL_WINDOW + 4]
        );
    }

    /// A node whose map has no fixed point still fails with the fallback on, with the
    /// evaluations of all attempts counted.
    #[test]
    fn a_node_without_fixed_point_is_still_an_error() {
        // g(z) = z + c: no fixed point; I - G = 0 is singular for Newton.
        let c = Half::repeat(1e-3);
        let map = |z: &Half, _need: bool| (z + c, Mat6::identity());
        let mut count = SweepCount::default();
        let r = iterate(
            map,
            Half::zeros(),
            Half::repeat(1.0),
            &settings(Relaxation::MatrixNorm, true),
            &mut None,
            &mut count,
        );
        let (k, res) = r.unwrap_err();
        assert!((res - 1e-3).abs() < 1e-12);
        assert_eq!(count.newton_nodes, 1);
        // Relaxed: stall after STALL_WINDOW + 1; three Newton starts (least-residual
        // iterate = z0, so two distinct), one evaluation each before the singular solve.
        assert_eq!(k, STALL_WINDOW + 1 + 2);
    }
}
