//! General terminal conditions: any subset of the orbital elements (a, e, i, Omega,
//! argument of perigee, and flight-path angle 0), with the transversality conditions of
//! Eqs. 4.13-4.14 kept in multiplier form (phi = 0, so p_f = (dPsi/dx_f)^T nu) and the
//! multipliers nu as unknowns of the Newton system.
//!
//! Rows: Psi_j(x_f) = 0 (k rows, Eq. 4.11), p_f - sum_j nu_j grad Psi_j = 0 (6 rows,
//! Eqs. 4.13-4.14), H(tau_f) = 0 (1 row, Eq. 4.9). The gradients and Hessians of the Psi_j
//! come from forward-mode automatic differentiation (num-dual's second-order duals) of
//! the smooth forms below, which is exact to rounding; a test checks every entry against
//! central differences.
//!
//! Smooth forms (mu = 1, h = r x V, e = (V^2 - 1/r) r - (r.V) V, n = z x h):
//! - a: 1/2 V^2 - 1/r + 1/(2 a*)
//! - e: |e|^2 - e*^2 (needs e* > 0: at e* = 0 the gradient vanishes; use "four"/"five")
//! - i: h.z - |h| cos i*
//! - Omega: h_x cos Omega* + h_y sin Omega* (the node line; the guess picks the branch)
//! - argp: sin(w*) (e.n) |h| - cos(w*) e.(h x n)  (= |e||n||h| sin(w* - w))
//! - fpa: r.V (flight-path angle 0 at insertion)

use super::costate::{self, Costate};
use nalgebra::{DMatrix, DVector, SVector, Vector6};
use num_dual::{hessian, Dual2SVec64, DualNum};
use serde::Serialize;

/// One constrained element with its target value (radians, units of R0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ElementConstraint {
    SemiMajorAxis(f64),
    Eccentricity(f64),
    Inclination(f64),
    Raan(f64),
    ArgPerigee(f64),
    FlightPathZero,
    /// |r| = r* (used by the lift-off guess of Sec. 7.3).
    Radius(f64),
    /// |V| = V*.
    Speed(f64),
    /// Flight-path angle gamma*: r.V = |r||V| sin(gamma*).
    FlightPathAngle(f64),
}

type D = Dual2SVec64<6>;

fn cross(a: &[D; 3], b: &[D; 3]) -> [D; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: &[D; 3], b: &[D; 3]) -> D {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn psi(c: ElementConstraint, x: &SVector<D, 6>) -> D {
    let r = [x[0], x[1], x[2]];
    let v = [x[3], x[4], x[5]];
    let rn = dot(&r, &r).sqrt();
    let h = cross(&r, &v);
    let hn = dot(&h, &h).sqrt();
    let ecc = || {
        let k = dot(&v, &v) - rn.recip();
        let rv = dot(&r, &v);
        [
            r[0] * k - v[0] * rv,
            r[1] * k - v[1] * rv,
            r[2] * k - v[2] * rv,
        ]
    };
    match c {
        ElementConstraint::SemiMajorAxis(a) => dot(&v, &v) * 0.5 - rn.recip() + 0.5 / a,
        ElementConstraint::Eccentricity(e) => {
            let ev = ecc();
            dot(&ev, &ev) - e * e
        }
        ElementConstraint::Inclination(i) => h[2] - hn * i.cos(),
        ElementConstraint::Raan(o) => h[0] * o.cos() + h[1] * o.sin(),
        ElementConstraint::ArgPerigee(w) => {
            let ev = ecc();
            let n = [-h[1], h[0], D::from(0.0)];
            let hxn = cross(&h, &n);
            dot(&ev, &n) * hn * w.sin() - dot(&ev, &hxn) * w.cos()
        }
        ElementConstraint::FlightPathZero => dot(&r, &v),
        ElementConstraint::Radius(rs) => (dot(&r, &r) - rs * rs) * 0.5,
        ElementConstraint::Speed(vs) => (dot(&v, &v) - vs * vs) * 0.5,
        ElementConstraint::FlightPathAngle(g) => dot(&r, &v) - rn * dot(&v, &v).sqrt() * g.sin(),
    }
}

/// Value, gradient and Hessian of one constraint at x.
pub fn constraint(
    c: ElementConstraint,
    x: &Vector6<f64>,
) -> (f64, Vector6<f64>, nalgebra::Matrix6<f64>) {
    hessian(|xd: SVector<D, 6>| psi(c, &xd), x)
}

/// Terminal residuals in multiplier form and their partials; `nu` has one entry per
/// constraint. Returns (s, ds/dx, ds/dp, ds/dnu, ds/dA_T, ds/dL).
#[allow(clippy::type_complexity)]
pub fn evaluate(
    set: &[ElementConstraint],
    omega: f64,
    x: &Vector6<f64>,
    p: &Costate,
    nu: &[f64],
    accel: f64,
    cost: f64,
) -> (
    DVector<f64>,
    DMatrix<f64>,
    DMatrix<f64>,
    DMatrix<f64>,
    DVector<f64>,
    DVector<f64>,
) {
    let k = set.len();
    let n = k + 7;
    let mut s = DVector::zeros(n);
    let mut ds_dx = DMatrix::zeros(n, 6);
    let mut ds_dp = DMatrix::zeros(n, 6);
    let mut ds_dnu = DMatrix::zeros(n, k);
    let mut transv = *p;
    for (j, &c) in set.iter().enumerate() {
        let (val, grad, hess) = constraint(c, x);
        s[j] = val;
        ds_dx.row_mut(j).copy_from(&grad.transpose());
        transv -= grad * nu[j];
        for a in 0..6 {
            ds_dnu[(k + a, j)] = -grad[a];
            for b in 0..6 {
                ds_dx[(k + a, b)] -= nu[j] * hess[(a, b)];
            }
        }
    }
    for a in 0..6 {
        s[k + a] = transv[a];
        ds_dp[(k + a, a)] = 1.0;
    }
    // H(tau_f) = 0 (Eq. 4.9), as in the four/five forms.
    let (r, v) = (x.fixed_rows::<3>(0), x.fixed_rows::<3>(3));
    let (pr, pv) = (costate::p_r(p), costate::p_v(p));
    let w2 = omega * omega;
    let npv = pv.norm();
    s[n - 1] = pr.dot(&v) - w2 * pv.dot(&r) + accel * npv - cost;
    for a in 0..3 {
        ds_dx[(n - 1, a)] = -w2 * pv[a];
        ds_dx[(n - 1, a + 3)] = pr[a];
        ds_dp[(n - 1, a)] = v[a];
        ds_dp[(n - 1, a + 3)] = -w2 * r[a] + accel * pv[a] / npv;
    }
    let mut ds_daccel = DVector::zeros(n);
    ds_daccel[n - 1] = npv;
    let mut ds_dcost = DVector::zeros(n);
    ds_dcost[n - 1] = -1.0;
    (s, ds_dx, ds_dp, ds_dnu, ds_daccel, ds_dcost)
}

/// Least-squares multipliers for a given (x_f, p_f): argmin |p_f - J^T nu| (used to
/// initialise nu from a guess).
pub fn least_squares_multipliers(
    set: &[ElementConstraint],
    x: &Vector6<f64>,
    p: &Costate,
) -> Vec<f64> {
    let k = set.len();
    if k == 0 {
        return Vec::new();
    }
    let mut jt = DMatrix::zeros(6, k);
    for (j, &c) in set.iter().enumerate() {
        jt.set_column(j, &constraint(c, x).1);
    }
    let rhs = DVector::from_column_slice(p.as_slice());
    jt.svd(true, true)
        .solve(&rhs, 1e-12)
        .map(|v| v.iter().copied().collect())
        .unwrap_or_else(|_| vec![0.0; k])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all() -> Vec<ElementConstraint> {
        use ElementConstraint::*;
        vec![
            SemiMajorAxis(1.05),
            Eccentricity(0.02),
            Inclination(0.9),
            Raan(-1.8),
            ArgPerigee(0.7),
            FlightPathZero,
        ]
    }

    #[test]
    fn gradients_and_hessians_match_central_differences() {
        let x = Vector6::new(0.3, -0.8, 0.55, 0.7, 0.35, 0.4);
        for c in all() {
            let (v0, g, hs) = constraint(c, &x);
            let h = 1e-5;
            for j in 0..6 {
                let (mut a, mut b) = (x, x);
                a[j] += h;
                b[j] -= h;
                let (va, ga, _) = constraint(c, &a);
                let (vb, gb, _) = constraint(c, &b);
                assert!(
                    ((va - vb) / (2.0 * h) - g[j]).abs() < 1e-8 * (1.0 + g[j].abs()),
                    "{c:?} grad {j}"
                );
                let dg = (ga - gb) / (2.0 * h);
                assert!(
                    (dg - hs.column(j)).norm() < 1e-7 * (1.0 + dg.norm()),
                    "{c:?} hess {j}"
                );
            }
            assert!(v0.is_finite());
        }
    }

    #[test]
    fn residual_partials_match_central_differences() {
        let set = all();
        let x = Vector6::new(0.3, -0.8, 0.55, 0.7, 0.35, 0.4);
        let p = Costate::new(0.2, -0.4, 0.3, 0.9, 0.1, -0.3);
        let nu = vec![0.3, -0.2, 0.5, 0.1, -0.4, 0.25, 0.2, -0.1, 0.3];
        let (_, dx, dp, dnu, _, _) = evaluate(&set, 0.97, &x, &p, &nu, 0.4, 1.0);
        let h = 1e-6;
        let f =
            |x: &Vector6<f64>, p: &Costate, nu: &[f64]| evaluate(&set, 0.97, x, p, nu, 0.4, 1.0).0;
        for j in 0..6 {
            let (mut a, mut b) = (x, x);
            a[j] += h;
            b[j] -= h;
            assert!(
                ((f(&a, &p, &nu) - f(&b, &p, &nu)) / (2.0 * h) - dx.column(j)).norm() < 1e-7,
                "dx {j}"
            );
            let (mut a, mut b) = (p, p);
            a[j] += h;
            b[j] -= h;
            assert!(
                ((f(&x, &a, &nu) - f(&x, &b, &nu)) / (2.0 * h) - dp.column(j)).norm() < 1e-7,
                "dp {j}"
            );
            let (mut a, mut b) = (nu.clone(), nu.clone());
            a[j] += h;
            b[j] -= h;
            assert!(
                ((f(&x, &p, &a) - f(&x, &p, &b)) / (2.0 * h) - dnu.column(j)).norm() < 1e-7,
                "dnu {j}"
            );
        }
    }

    #[test]
    fn elements_vanish_on_their_orbit() {
        // A state on a = 1.05, e = 0.02, i = 0.9, Omega = -1.8, w = 0.7 at perigee.
        let el = crate::model::elements::Elements {
            semi_major_axis_m: 1.05,
            eccentricity: 0.02,
            inclination_rad: 0.9,
            raan_rad: -1.8,
            arg_perigee_rad: 0.7,
            true_anomaly_rad: 0.0,
        };
        let (r, v) = crate::model::elements::to_rv(&el, 1.0);
        let x = Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z);
        for c in all() {
            assert!(
                constraint(c, &x).0.abs() < 1e-12,
                "{c:?}: {}",
                constraint(c, &x).0
            );
        }
    }
}
