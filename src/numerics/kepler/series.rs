//! The truncated Lagrange f and g series of Eq. 5.73 (the dissertation's coast, 8 terms).
//!
//! With the local invariants u = mu/r^3, p = r.v/r^2, q = v^2/r^2 - u, the n-th time
//! derivative of the position along a two-body arc is r^(n) = F_n r + G_n v, where F_n and
//! G_n are polynomials in (u, p, q). Differentiating r^(n) once more with r'' = -u r gives
//! the recursion
//!
//!   F_0 = 1, G_0 = 0,   F_{n+1} = dF_n/dt - u G_n,   G_{n+1} = F_n + dG_n/dt,
//!
//! where d/dt acts on the invariants through du/dt = -3 u p, dp/dt = q - 2 p^2,
//! dq/dt = -p (u + 2 q). The first terms are F_2 = -u, F_3 = 3 u p,
//! F_4 = u (u - 15 p^2 + 3 q), G_3 = -u, G_4 = 6 u p. This is the classical recursion of
//! the f and g series (e.g. Danby, "Fundamentals of Celestial Mechanics", 2nd ed.,
//! Sec. 6.9; Escobal, "Methods of Orbit Determination", 1965; Bate, Mueller & White,
//! "Fundamentals of Astrodynamics", 1971, Sec. 4.6; the dissertation's [47] is not listed
//! in the text available to this project, so the recursion is derived here in full).
//!
//! With `terms` = N, f = sum_{n<N} tau^n/n! F_n and g likewise (Eq. 5.73); fdot and gdot
//! are the tau-derivatives of those truncated sums (Sec. 5.3.2: "the differentiation of f
//! and g with respect to coast duration"), i.e. sums of F_n, G_n for 1 <= n < N.

use super::{Invariants, KeplerSolution};
use nalgebra::Vector3;
use std::collections::BTreeMap;

/// Polynomial in (u, p, q): exponents (a, b, c) of u^a p^b q^c -> coefficient.
type Poly = BTreeMap<(i32, i32, i32), f64>;

fn add(poly: &mut Poly, key: (i32, i32, i32), c: f64) {
    *poly.entry(key).or_insert(0.0) += c;
}

/// Time derivative of a polynomial in (u, p, q) along the two-body flow.
fn time_derivative(poly: &Poly) -> Poly {
    let mut out = Poly::new();
    for (&(a, b, c), &k) in poly {
        let (af, bf, cf) = (a as f64, b as f64, c as f64);
        // a u^(a-1) (-3 u p) + b p^(b-1) (q - 2 p^2) + c q^(c-1) (-p u - 2 p q)
        if a > 0 {
            add(&mut out, (a, b + 1, c), -3.0 * af * k);
        }
        if b > 0 {
            add(&mut out, (a, b - 1, c + 1), bf * k);
            add(&mut out, (a, b + 1, c), -2.0 * bf * k);
        }
        if c > 0 {
            add(&mut out, (a + 1, b + 1, c - 1), -cf * k);
            add(&mut out, (a, b + 1, c), -2.0 * cf * k);
        }
    }
    out.retain(|_, v| *v != 0.0);
    out
}

/// F_0..F_{n_max} and G_0..G_{n_max} of the recursion in the module docs.
fn coefficients(n_max: usize) -> (Vec<Poly>, Vec<Poly>) {
    let mut fs = vec![Poly::from([((0, 0, 0), 1.0)])];
    let mut gs = vec![Poly::new()];
    for n in 0..n_max {
        let mut f_next = time_derivative(&fs[n]);
        for (&(a, b, c), &k) in &gs[n] {
            add(&mut f_next, (a + 1, b, c), -k);
        }
        let mut g_next = time_derivative(&gs[n]);
        for (&key, &k) in &fs[n] {
            add(&mut g_next, key, k);
        }
        f_next.retain(|_, v| *v != 0.0);
        g_next.retain(|_, v| *v != 0.0);
        fs.push(f_next);
        gs.push(g_next);
    }
    (fs, gs)
}

fn evaluate(poly: &Poly, u: f64, p: f64, q: f64) -> f64 {
    poly.iter()
        .map(|(&(a, b, c), &k)| k * u.powi(a) * p.powi(b) * q.powi(c))
        .sum()
}

/// Coast of duration `dt` by the f and g series of Eq. 5.73 truncated after `terms` terms
/// (n = 0 .. terms-1; the dissertation uses 8). `terms` below 2 is raised to 2 (f = 1,
/// g = dt: the straight line), the least that keeps the velocity. No validation: mu and
/// r0 must be non-zero and finite, as for [`super::propagate_universal`]. Accurate for
/// short coasts only: the series converges for |dt| below a fraction of the orbital period
/// (tested up to 300 s in low orbit, see the kepler tests).
pub fn propagate_series(
    r0: &Vector3<f64>,
    v0: &Vector3<f64>,
    dt: f64,
    mu: f64,
    terms: usize,
) -> KeplerSolution {
    let n_terms = terms.max(2);
    let r2 = r0.norm_squared();
    let u = mu / (r2 * r2.sqrt());
    let p = r0.dot(v0) / r2;
    let q = v0.norm_squared() / r2 - u;
    let (fs, gs) = coefficients(n_terms - 1);
    let (mut f, mut g, mut fdot, mut gdot) = (0.0, 0.0, 0.0, 0.0);
    // tau^n/n! built incrementally; the derivative uses tau^(n-1)/(n-1)!.
    let mut w_prev = 1.0; // tau^(n-1)/(n-1)!
    for n in 0..n_terms {
        let w = if n == 0 { 1.0 } else { w_prev * dt / n as f64 };
        let (fn_, gn) = (evaluate(&fs[n], u, p, q), evaluate(&gs[n], u, p, q));
        f += w * fn_;
        g += w * gn;
        if n >= 1 {
            fdot += w_prev * fn_;
            gdot += w_prev * gn;
            w_prev = w;
        }
    }
    let r = f * r0 + g * v0;
    let v = fdot * r0 + gdot * v0;
    let inv = Invariants::new(r0, v0, mu);
    let chi = inv.alpha * inv.sqrt_mu * dt + r.dot(&v) / inv.sqrt_mu - inv.sigma0;
    KeplerSolution {
        r,
        v,
        f,
        g,
        fdot,
        gdot,
        chi,
        iterations: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The recursion reproduces the classical first terms (module docs).
    #[test]
    fn first_coefficients() {
        let (fs, gs) = coefficients(5);
        let (u, p, q) = (0.7, -0.3, 0.4);
        let ev = |x: &Poly| evaluate(x, u, p, q);
        let expect_f = [1.0, 0.0, -u, 3.0 * u * p, u * (u - 15.0 * p * p + 3.0 * q)];
        let expect_g = [0.0, 1.0, 0.0, -u, 6.0 * u * p];
        for n in 0..5 {
            assert!((ev(&fs[n]) - expect_f[n]).abs() < 1e-15, "F_{n}");
            assert!((ev(&gs[n]) - expect_g[n]).abs() < 1e-15, "G_{n}");
        }
        // Every monomial of F_n, G_n has time weight 2a + b + 2c = n (u, q ~ 1/t^2, p ~ 1/t).
        for n in 0..6 {
            for poly in [&fs[n], &gs[n]] {
                for &(a, b, c) in poly.keys() {
                    let w = 2 * a + b + 2 * c;
                    let expected = if std::ptr::eq(poly, &gs[n]) {
                        n as i32 - 1
                    } else {
                        n as i32
                    };
                    assert_eq!(w, expected, "F/G_{n}: u^{a} p^{b} q^{c}");
                }
            }
        }
    }
}
