//! Analytic state transition matrix of the Kepler coast, d(r, v)/d(r0, v0), in the
//! structure of Eqs. 8.18-8.20:
//!
//!   dr/dr0 = f I + r0 (df/dr0)^T + v0 (dg/dr0)^T,
//!   dr/dv0 = g I + r0 (df/dv0)^T + v0 (dg/dv0)^T,
//!   dv/dr0 = fdot I + r0 (dfdot/dr0)^T + v0 (dgdot/dr0)^T,
//!   dv/dv0 = gdot I + r0 (dfdot/dv0)^T + v0 (dgdot/dv0)^T
//!
//! (Eq. 8.20 prints `I fdot` in the last block; differentiating v = fdot r0 + gdot v0 in v0
//! gives `I gdot`, as here.) f, g, fdot, gdot depend on (r0, v0) only through
//! q = (|r0|, sigma0, alpha, chi) (see [`super::universal`]), with
//!
//!   d|r0| = r0^T dr0/|r0|,  dsigma0 = (v0^T dr0 + r0^T dv0)/sqrt(mu),
//!   dalpha = -2 r0^T dr0/|r0|^3 - 2 v0^T dv0/mu,
//!
//! and chi from Kepler's equation K(chi; |r0|, sigma0, alpha) = sqrt(mu) dt at fixed dt:
//! dK/dchi = r, so dchi = -(K_r0 d|r0| + K_sigma0 dsigma0 + K_alpha dalpha)/r.

use super::universal::{assemble, solve_chi};
use super::{validate, Invariants, KeplerError, KeplerSolution};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Partials of one scalar in q = (|r0|, sigma0, alpha, chi).
#[derive(Debug, Clone, Copy, Default)]
struct Partials {
    r0: f64,
    sigma0: f64,
    alpha: f64,
    chi: f64,
}

/// Universal-variable coast (as [`super::propagate_universal`]) with the state transition
/// matrix Phi = d(r, v)/d(r0, v0) (rows r then v, columns r0 then v0). The partial in the
/// coast duration is [`KeplerSolution::state_rate`].
pub fn propagate_with_partials(
    r0: &Vector3<f64>,
    v0: &Vector3<f64>,
    dt: f64,
    mu: f64,
) -> Result<(KeplerSolution, Matrix6<f64>), KeplerError> {
    validate(r0, v0, dt, mu)?;
    let inv = Invariants::new(r0, v0, mu);
    let (chi, ev, iterations) = solve_chi(&inv, dt, mu)?;
    let sol = assemble(&inv, r0, v0, dt, chi, &ev, iterations);

    let (rn0, sigma0, alpha, sqrt_mu) = (inv.r0, inv.sigma0, inv.alpha, inv.sqrt_mu);
    let (c2, c3, dc2, dc3) = (ev.s.c2, ev.s.c3, ev.s.dc2, ev.s.dc3);
    let (chi2, chi3) = (chi * chi, chi * chi * chi);
    let psi = ev.psi;
    let r = ev.r;
    // psi = alpha chi^2.
    let (psi_alpha, psi_chi) = (chi2, 2.0 * alpha * chi);

    // Kepler's equation K = chi^3 c3 + sigma0 chi^2 c2 + r0 chi (1 - psi c3).
    let k_psi = chi3 * dc3 + sigma0 * chi2 * dc2 - rn0 * chi * (c3 + psi * dc3);
    let k = Partials {
        r0: chi * (1.0 - psi * c3),
        sigma0: chi2 * c2,
        alpha: k_psi * psi_alpha,
        chi: r,
    };
    // End radius r = chi^2 c2 + sigma0 chi (1 - psi c3) + r0 (1 - psi c2).
    let r_psi = chi2 * dc2 - sigma0 * chi * (c3 + psi * dc3) - rn0 * (c2 + psi * dc2);
    let rp = Partials {
        r0: 1.0 - psi * c2,
        sigma0: chi * (1.0 - psi * c3),
        alpha: r_psi * psi_alpha,
        chi: 2.0 * chi * c2 + sigma0 * (1.0 - psi * c3) + r_psi * psi_chi,
    };
    // A = chi^2 c2 (in f and gdot), B = chi^3 c3 (in g), N = chi (psi c3 - 1) (in fdot):
    // their partials (none depends on r0 or sigma0 directly).
    let a = chi2 * c2;
    let a_p = Partials {
        alpha: chi2 * dc2 * psi_alpha,
        chi: 2.0 * chi * c2 + chi2 * dc2 * psi_chi,
        ..Default::default()
    };
    let b_p = Partials {
        alpha: chi3 * dc3 * psi_alpha,
        chi: 3.0 * chi2 * c3 + chi3 * dc3 * psi_chi,
        ..Default::default()
    };
    let n_p = Partials {
        alpha: chi * (c3 + psi * dc3) * psi_alpha,
        chi: (psi * c3 - 1.0) + chi * (c3 + psi * dc3) * psi_chi,
        ..Default::default()
    };

    // f = 1 - A/r0
    let f_p = Partials {
        r0: a / (rn0 * rn0),
        sigma0: 0.0,
        alpha: -a_p.alpha / rn0,
        chi: -a_p.chi / rn0,
    };
    // g = dt - B/sqrt(mu)
    let g_p = Partials {
        alpha: -b_p.alpha / sqrt_mu,
        chi: -b_p.chi / sqrt_mu,
        ..Default::default()
    };
    // fdot = sqrt(mu) N/(r r0)
    let fd = sol.fdot;
    let fdot_p = Partials {
        r0: fd * (-rp.r0 / r - 1.0 / rn0),
        sigma0: fd * (-rp.sigma0 / r),
        alpha: sqrt_mu * n_p.alpha / (r * rn0) - fd * rp.alpha / r,
        chi: sqrt_mu * n_p.chi / (r * rn0) - fd * rp.chi / r,
    };
    // gdot = 1 - A/r
    let gdot_p = Partials {
        r0: a * rp.r0 / (r * r),
        sigma0: a * rp.sigma0 / (r * r),
        alpha: -a_p.alpha / r + a * rp.alpha / (r * r),
        chi: -a_p.chi / r + a * rp.chi / (r * r),
    };

    // Gradients of q in (r0, v0), stacked as 6-vectors (r0 part, v0 part).
    let stack = |x: Vector3<f64>, y: Vector3<f64>| Vector6::new(x.x, x.y, x.z, y.x, y.y, y.z);
    let d_r0 = stack(r0 / rn0, Vector3::zeros());
    let d_sigma0 = stack(v0 / sqrt_mu, r0 / sqrt_mu);
    let d_alpha = stack(-2.0 * r0 / rn0.powi(3), -2.0 * v0 / mu);
    let d_chi = -(k.r0 * d_r0 + k.sigma0 * d_sigma0 + k.alpha * d_alpha) / k.chi;
    let grad = |p: &Partials| p.r0 * d_r0 + p.sigma0 * d_sigma0 + p.alpha * d_alpha + p.chi * d_chi;
    let (gf, gg, gfd, ggd) = (grad(&f_p), grad(&g_p), grad(&fdot_p), grad(&gdot_p));

    // Eqs. 8.19-8.20.
    let mut phi = Matrix6::zeros();
    let eye = Matrix3::identity();
    let top = r0 * gf.transpose() + v0 * gg.transpose();
    let bottom = r0 * gfd.transpose() + v0 * ggd.transpose();
    phi.fixed_view_mut::<3, 6>(0, 0).copy_from(&top);
    phi.fixed_view_mut::<3, 6>(3, 0).copy_from(&bottom);
    let mut add_block = |row: usize, col: usize, s: f64| {
        let mut v = phi.fixed_view_mut::<3, 3>(row, col);
        v += eye * s;
    };
    add_block(0, 0, sol.f);
    add_block(0, 3, sol.g);
    add_block(3, 0, sol.fdot);
    add_block(3, 3, sol.gdot);
    Ok((sol, phi))
}
