//! Universal-variable solution of the Kepler coast (e.g. Vallado, "Fundamentals of
//! Astrodynamics and Applications", Algorithm 8; Battin 1999, Sec. 4.5).
//!
//! With the invariants r0 = |r0|, sigma0 = r0.v0/sqrt(mu), alpha = 2/r0 - v0^2/mu and
//! psi = alpha chi^2, the universal anomaly chi solves Kepler's equation
//!
//!   K(chi) = chi^3 c3 + sigma0 chi^2 c2 + r0 chi (1 - psi c3) = sqrt(mu) dt,
//!
//! whose chi-derivative is the end radius r = chi^2 c2 + sigma0 chi (1 - psi c3)
//! + r0 (1 - psi c2) > 0. Then (Eq. 5.72)
//!
//!   f = 1 - chi^2 c2/r0,  g = dt - chi^3 c3/sqrt(mu),
//!   fdot = sqrt(mu) chi (psi c3 - 1)/(r r0),  gdot = 1 - chi^2 c2/r.
//!
//! K is strictly increasing with K(0) = 0, so chi has the sign of dt. The solver brackets
//! the root between 0 and a doubled initial guess, then takes Newton steps, falling back to
//! bisection whenever a Newton step leaves the bracket: it cannot diverge, for ellipses
//! over many revolutions, parabolas, hyperbolas, and dt of either sign (dt < 0 propagates
//! backwards).

use super::stumpff::{stumpff, Stumpff};
use super::{validate, Invariants, KeplerError, KeplerSolution};
use nalgebra::Vector3;

/// Newton/bisection steps allowed (bisection alone halves the bracket to the 1e-16
/// relative level in about 60 steps; Newton needs 3-6 on the test coasts).
pub const MAX_ITERATIONS: usize = 100;

/// Bracket doublings allowed before giving up (2^200 times the initial guess).
const MAX_DOUBLINGS: usize = 200;

/// Kepler's equation at one chi.
#[derive(Debug, Clone, Copy)]
pub(super) struct KeplerEval {
    /// K(chi) - sqrt(mu) dt.
    pub residual: f64,
    /// Sum of the magnitudes of the terms of K (the rounding scale of the residual).
    pub scale: f64,
    /// End radius r = dK/dchi.
    pub r: f64,
    pub psi: f64,
    pub s: Stumpff,
}

fn eval(inv: &Invariants, chi: f64, target: f64) -> KeplerEval {
    let chi2 = chi * chi;
    let psi = inv.alpha * chi2;
    let s = stumpff(psi);
    let t1 = chi2 * chi * s.c3;
    let t2 = inv.sigma0 * chi2 * s.c2;
    let t3 = inv.r0 * chi * (1.0 - psi * s.c3);
    let r = chi2 * s.c2 + inv.sigma0 * chi * (1.0 - psi * s.c3) + inv.r0 * (1.0 - psi * s.c2);
    KeplerEval {
        residual: t1 + t2 + t3 - target,
        scale: t1.abs() + t2.abs() + t3.abs() + target.abs(),
        r,
        psi,
        s,
    }
}

/// Initial guess with the sign of dt (Vallado, Algorithm 8).
fn initial_guess(inv: &Invariants, dt: f64, mu: f64) -> f64 {
    let linear = inv.sqrt_mu * dt / inv.r0;
    let guess = if inv.alpha * inv.r0 > 1e-6 {
        inv.sqrt_mu * dt * inv.alpha
    } else if inv.alpha * inv.r0 < -1e-6 {
        let a = 1.0 / inv.alpha;
        let sign = dt.signum();
        let den = inv.sigma0 * inv.sqrt_mu + sign * (-mu * a).sqrt() * (1.0 - inv.r0 * inv.alpha);
        sign * (-a).sqrt() * (-2.0 * mu * inv.alpha * dt / den).ln()
    } else {
        linear
    };
    if guess.is_finite() && guess * dt > 0.0 {
        guess
    } else {
        linear
    }
}

/// Propagate (r0, v0) over `dt` on a two-body coast about `mu` (module docs).
/// Errors on invalid input (mu <= 0, r0 = 0, non-finite values) or when Kepler's equation
/// is not solved within [`MAX_ITERATIONS`] (the error carries the residual in time units).
pub fn propagate_universal(
    r0: &Vector3<f64>,
    v0: &Vector3<f64>,
    dt: f64,
    mu: f64,
) -> Result<KeplerSolution, KeplerError> {
    validate(r0, v0, dt, mu)?;
    let inv = Invariants::new(r0, v0, mu);
    let (chi, ev, iterations) = solve_chi(&inv, dt, mu)?;
    Ok(assemble(&inv, r0, v0, dt, chi, &ev, iterations))
}

/// Root chi of Kepler's equation, with the evaluation there and the steps taken.
pub(super) fn solve_chi(
    inv: &Invariants,
    dt: f64,
    mu: f64,
) -> Result<(f64, KeplerEval, usize), KeplerError> {
    let target = inv.sqrt_mu * dt;
    if dt == 0.0 {
        return Ok((0.0, eval(inv, 0.0, 0.0), 0));
    }
    let dir = dt.signum();
    // "Beyond" the root in the direction of dt; NaN/inf (hyperbolic overflow) count as
    // beyond, which shrinks the bracket towards chi = 0 where K is finite.
    let beyond = |e: &KeplerEval| e.residual.is_nan() || e.residual * dir >= 0.0;
    let mut chi = initial_guess(inv, dt, mu);
    let mut ev = eval(inv, chi, target);
    let (mut near, mut far) = (0.0, chi);
    let mut doublings = 0;
    while !beyond(&ev) {
        if doublings == MAX_DOUBLINGS {
            return Err(not_converged(inv, dt, &ev, 0, chi));
        }
        near = chi;
        chi *= 2.0;
        ev = eval(inv, chi, target);
        far = chi;
        doublings += 1;
    }
    for it in 0..=MAX_ITERATIONS {
        if converged(&ev) {
            return Ok((chi, ev, it));
        }
        if it == MAX_ITERATIONS {
            break;
        }
        let (lo, hi) = if near < far { (near, far) } else { (far, near) };
        let newton = chi - ev.residual / ev.r;
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - chi).abs() <= 4.0 * f64::EPSILON * chi.abs() || next == lo || next == hi {
            // The step is below the resolution of chi: accept the better end point.
            return Ok((chi, ev, it + 1));
        }
        chi = next;
        ev = eval(inv, chi, target);
        if beyond(&ev) {
            far = chi;
        } else {
            near = chi;
        }
    }
    Err(not_converged(inv, dt, &ev, MAX_ITERATIONS, chi))
}

fn converged(ev: &KeplerEval) -> bool {
    ev.residual.abs() <= 8.0 * f64::EPSILON * ev.scale
}

fn not_converged(
    inv: &Invariants,
    dt: f64,
    ev: &KeplerEval,
    iterations: usize,
    chi: f64,
) -> KeplerError {
    KeplerError::NotConverged {
        dt,
        residual_time: ev.residual / inv.sqrt_mu,
        iterations,
        chi,
    }
}

/// Lagrange coefficients and end state at the root chi.
pub(super) fn assemble(
    inv: &Invariants,
    r0: &Vector3<f64>,
    v0: &Vector3<f64>,
    dt: f64,
    chi: f64,
    ev: &KeplerEval,
    iterations: usize,
) -> KeplerSolution {
    let chi2 = chi * chi;
    let (c2, c3) = (ev.s.c2, ev.s.c3);
    let r = ev.r;
    let f = 1.0 - chi2 * c2 / inv.r0;
    let g = dt - chi2 * chi * c3 / inv.sqrt_mu;
    let fdot = inv.sqrt_mu * chi * (ev.psi * c3 - 1.0) / (r * inv.r0);
    let gdot = 1.0 - chi2 * c2 / r;
    KeplerSolution {
        r: f * r0 + g * v0,
        v: fdot * r0 + gdot * v0,
        f,
        g,
        fdot,
        gdot,
        chi,
        iterations,
    }
}
