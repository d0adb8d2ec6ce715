//! The optimal body axis (Eq. 3.28) in the heads-up convention ([`crate::frames`], "aero"):
//! 1_n = unit(Y_G x 1_b), alpha = atan2(-1_Vr.1_n, 1_Vr.1_b), sideslip
//! beta = asin(1_Vr.1_y) with the side force C_Y = -C_N,alpha(Ma, 0) beta along 1_y.
//!
//! H is not symmetric about the plane of p_V and V_r here (1_n is tied to Y_G, not to V_r),
//! so the maximiser leaves that plane, by an angle of the order of the asymmetric terms of
//! the fits (C_N(0), C_A,alpha(0), C_N,alpha2) times the tilt of that plane against the
//! launch plane; in launch-plane flight it stays in it and equals the zero-sideslip result.
//! The search therefore maximises H over the sphere of 1_b: the in-plane scan of
//! [`super::control`] seeds it, and each local maximum of the scan is refined by Newton's
//! method in two angles ([`HeadsUpH::refine`]).
//!
//! Coordinates: with y = unit Y_G, X0 the unit part of 1_Vr normal to y and Z0 = X0 x y
//! (so (X0, y, Z0) is right-handed like (X_G, Y_G, Z_G)), a body axis is
//!
//!   1_b(theta, psi) = cos(psi) b_theta + sin(psi) y,  b_theta = cos(theta) X0 + sin(theta) Z0,
//!   1_n(theta)      = sin(theta) X0 - cos(theta) Z0 = unit(y x 1_b)   (|psi| < pi/2),
//!   1_y             = 1_b x 1_n = cos(psi) y - sin(psi) b_theta,
//!
//! a pitch theta in the launch plane and a yaw psi towards Y_G at zero roll (Eq. 3.18).
//! With e = 1_Vr, p = p_V and the components e1 = e.b_theta, e2 = e.1_n, e3 = e.y
//! (d e1/d theta = -e2, d e2/d theta = e1; likewise for p):
//!
//!   a = e.1_b = cos(psi) e1 + sin(psi) e3,  c = -e.1_n = -e2,  alpha = atan2(c, a),
//!   s = e.1_y = cos(psi) e3 - sin(psi) e1,  beta = asin(s),
//!   Pb = cos(psi) p1 + sin(psi) p3,  Pn = p2,  Py = cos(psi) p3 - sin(psi) p1,
//!   H = Pb (T - A(alpha)) + Pn N(alpha) + Py Y(beta)   (up to terms free of 1_b),
//!
//! A = K v^2 C_A, N = K v^2 C_N, Y = -K v^2 C_N,alpha(Ma, 0) beta. The first and second
//! derivatives in (theta, psi) follow by the chain rule ([`HeadsUpH::eval`]; tested against
//! central differences).
//!
//! Refinement: Newton on grad H = 0; where the Hessian is not negative definite it is
//! shifted (Levenberg) to give an ascent direction; steps are capped at [`MAX_STEP_RAD`]
//! and halved until H does not fall. It stops when a step taken with a negative-definite
//! Hessian is below [`STEP_TOL_RAD`] (the next Newton step would be ~1e-24 rad: the result
//! is smooth in the state to rounding).

use super::aero_terms::AlphaSlice;
use nalgebra::{Matrix2, Vector2, Vector3};

/// Largest Newton step in (theta, psi) (rad).
pub const MAX_STEP_RAD: f64 = 0.1;
/// Newton stops after a step below this (rad) taken with a negative-definite Hessian.
pub const STEP_TOL_RAD: f64 = 1e-12;
/// Iteration cap of the refinement (it takes < 10 from the scan's seeds in the tests).
pub const MAX_ITERATIONS: usize = 60;
/// |psi| is kept below this (rad): 1_b = +-Y_G is the coordinates' pole (never flown).
const PSI_MAX_RAD: f64 = 1.5;

/// H (up to terms free of 1_b) and its derivatives in (theta, psi).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Terms {
    pub h: f64,
    pub grad: Vector2<f64>,
    pub hess: Matrix2<f64>,
}

/// The heads-up Hamiltonian as a function of the body axis at one state and costate.
pub(crate) struct HeadsUpH<'a> {
    thrust: f64,
    kv2: f64,
    slice: AlphaSlice<'a>,
    /// C_N,alpha at alpha = 0 (the side-force slope).
    cn_alpha0: f64,
    x0: Vector3<f64>,
    y: Vector3<f64>,
    z0: Vector3<f64>,
    /// (X0, Z0, y) components of e and p, and the vectors.
    e: [f64; 3],
    p: [f64; 3],
    e_vec: Vector3<f64>,
    p_vec: Vector3<f64>,
}

/// A function of (theta, psi) with its gradient and Hessian.
type Jet = (f64, [f64; 2], [[f64; 2]; 2]);

impl<'a> HeadsUpH<'a> {
    /// T, K v^2 and C_A, C_N against alpha; unit `e` = 1_Vr, primer `p`, unit `y` = Y_G.
    pub fn new(
        thrust: f64,
        kv2: f64,
        slice: AlphaSlice<'a>,
        e: &Vector3<f64>,
        p: &Vector3<f64>,
        y: &Vector3<f64>,
    ) -> Self {
        let normal_part = |v: &Vector3<f64>| {
            let n = v - y * v.dot(y);
            (n.norm() > 1e-9).then(|| n.normalize())
        };
        // X0 along the part of V_r normal to Y_G (or of p_V; V_r along Y_G is never flown).
        let x0 = normal_part(e)
            .or_else(|| normal_part(p))
            .unwrap_or_else(|| y.cross(&Vector3::x()).normalize());
        let z0 = x0.cross(y);
        let comp = |v: &Vector3<f64>| [v.dot(&x0), v.dot(&z0), v.dot(y)];
        Self {
            thrust,
            kv2,
            slice,
            cn_alpha0: slice.eval(0.0).1[1],
            x0,
            y: *y,
            z0,
            e: comp(e),
            p: comp(p),
            e_vec: *e,
            p_vec: *p,
        }
    }

    /// The coordinates' basis (X0, Z0, y) (module docs), unit vectors (ECI).
    pub fn basis(&self) -> [Vector3<f64>; 3] {
        [self.x0, self.z0, self.y]
    }

    /// (theta, psi) of a unit body axis.
    pub fn coords(&self, b: &Vector3<f64>) -> Vector2<f64> {
        let (bx, bz, by) = (b.dot(&self.x0), b.dot(&self.z0), b.dot(&self.y));
        Vector2::new(bz.atan2(bx), by.atan2(bx.hypot(bz)))
    }

    /// The unit body axis at (theta, psi).
    pub fn axis(&self, x: &Vector2<f64>) -> Vector3<f64> {
        let (st, ct) = x[0].sin_cos();
        let (sp, cp) = x[1].sin_cos();
        (self.x0 * ct + self.z0 * st) * cp + self.y * sp
    }

    /// H, dH/d(theta, psi) and the Hessian (module docs).
    pub fn eval(&self, x: &Vector2<f64>) -> Terms {
        let (st, ct) = x[0].sin_cos();
        let (sp, cp) = x[1].sin_cos();
        let rot = |v: &[f64; 3]| (ct * v[0] + st * v[1], st * v[0] - ct * v[1], v[2]);
        let (e1, e2, e3) = rot(&self.e);
        let (p1, p2, p3) = rot(&self.p);
        // a = e.1_b, c = -e.1_n, s = e.1_y and their derivatives ([theta, psi]).
        let a = cp * e1 + sp * e3;
        let c = -e2;
        let sy = cp * e3 - sp * e1;
        let a_: Jet = (
            a,
            [cp * c, -sp * e1 + cp * e3],
            [[-cp * e1, -sp * c], [-sp * c, -a]],
        );
        let c_: Jet = (c, [-e1, 0.0], [[-c, 0.0], [0.0, 0.0]]);
        let s_: Jet = (
            sy,
            [-sp * c, -sp * e3 - cp * e1],
            [[sp * e1, -cp * c], [-cp * c, -sy]],
        );
        let pb = cp * p1 + sp * p3;
        let pb_: Jet = (
            pb,
            [-cp * p2, -sp * p1 + cp * p3],
            [[-cp * p1, sp * p2], [sp * p2, -pb]],
        );
        let pn_: Jet = (p2, [p1, 0.0], [[-p2, 0.0], [0.0, 0.0]]);
        let py = cp * p3 - sp * p1;
        let py_: Jet = (
            py,
            [sp * p2, -sp * p3 - cp * p1],
            [[sp * p1, cp * p2], [cp * p2, -py]],
        );
        let alpha = atan2_jet(&c_, &a_);
        let beta = asin_jet(&s_);
        let (ca, cn) = self.slice.eval(alpha.0);
        let k = self.kv2;
        // H = Pb F(alpha) + Pn G(alpha) + Py M beta.
        let f = [self.thrust - k * ca[0], -k * ca[1], -k * ca[2]];
        let g = [k * cn[0], k * cn[1], k * cn[2]];
        let m = -k * self.cn_alpha0;
        let mut t = Terms {
            h: 0.0,
            grad: Vector2::zeros(),
            hess: Matrix2::zeros(),
        };
        // Each term is w(x) phi(angle(x)) with (phi, phi', phi'').
        for (w, phi, ang) in [
            (&pb_, f, &alpha),
            (&pn_, g, &alpha),
            (&py_, [m * beta.0, m, 0.0], &beta),
        ] {
            t.h += w.0 * phi[0];
            for i in 0..2 {
                t.grad[i] += w.1[i] * phi[0] + w.0 * phi[1] * ang.1[i];
                for j in 0..2 {
                    t.hess[(i, j)] += w.2[i][j] * phi[0]
                        + (w.1[i] * ang.1[j] + w.1[j] * ang.1[i]) * phi[1]
                        + w.0 * (phi[2] * ang.1[i] * ang.1[j] + phi[1] * ang.2[i][j]);
                }
            }
        }
        t
    }

    /// H at a unit body axis (up to terms free of 1_b); [`HeadsUpH::eval`]'s value without
    /// the derivatives.
    pub fn value(&self, b: &Vector3<f64>) -> f64 {
        let n = self.y.cross(b);
        let nn = n.norm();
        let (e, p) = (&self.e_vec, &self.p_vec);
        let (un, uy) = if nn > 0.0 {
            let un = n / nn;
            (un, b.cross(&un))
        } else {
            return self.eval(&self.coords(b)).h;
        };
        let alpha = (-e.dot(&un)).atan2(e.dot(b));
        let beta = e.dot(&uy).clamp(-1.0, 1.0).asin();
        let (ca, cn) = self.slice.eval(alpha);
        let k = self.kv2;
        p.dot(b) * (self.thrust - k * ca[0]) + p.dot(&un) * (k * cn[0])
            - p.dot(&uy) * (k * self.cn_alpha0 * beta)
    }

    /// The local maximum of H from the body axis `b` by the safeguarded Newton iteration
    /// of the module docs; `true` if it converged.
    pub fn refine(&self, b: &Vector3<f64>) -> (Vector3<f64>, bool) {
        let mut x = self.coords(b);
        let mut t = self.eval(&x);
        for _ in 0..MAX_ITERATIONS {
            let (d, definite) = ascent_step(&t);
            let mut step = d;
            let mut accepted = None;
            for _ in 0..60 {
                let mut xn = x + step;
                xn[1] = xn[1].clamp(-PSI_MAX_RAD, PSI_MAX_RAD);
                let tn = self.eval(&xn);
                // Near the optimum H is flat to rounding: take Newton steps as they come.
                if tn.h >= t.h || (definite && step.norm() < 1e-6) {
                    accepted = Some((xn, tn));
                    break;
                }
                step *= 0.5;
            }
            let Some((xn, tn)) = accepted else {
                return (self.axis(&x), false);
            };
            let moved = (xn - x).norm();
            (x, t) = (xn, tn);
            if definite && moved < STEP_TOL_RAD {
                return (self.axis(&x), negative_definite(&t.hess));
            }
        }
        (self.axis(&x), false)
    }
}

/// atan2(c, a) of two jets.
fn atan2_jet(c: &Jet, a: &Jet) -> Jet {
    let r2 = a.0 * a.0 + c.0 * c.0;
    if r2 <= 1e-30 {
        // V_r along the body y axis (never flown): alpha := 0, flat.
        return (0.0, [0.0; 2], [[0.0; 2]; 2]);
    }
    let num = [a.0 * c.1[0] - c.0 * a.1[0], a.0 * c.1[1] - c.0 * a.1[1]];
    let mut h = [[0.0; 2]; 2];
    for (i, row) in h.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            let dnum = a.1[j] * c.1[i] + a.0 * c.2[i][j] - c.1[j] * a.1[i] - c.0 * a.2[i][j];
            *v = dnum / r2 - num[i] * 2.0 * (a.0 * a.1[j] + c.0 * c.1[j]) / (r2 * r2);
        }
    }
    (c.0.atan2(a.0), [num[0] / r2, num[1] / r2], h)
}

/// asin(s) of a jet (|s| < 1; s = +-1 is V_r along +-1_y, never flown: flat there).
fn asin_jet(s: &Jet) -> Jet {
    let q2 = 1.0 - s.0 * s.0;
    if q2 <= 1e-30 {
        return (s.0.clamp(-1.0, 1.0).asin(), [0.0; 2], [[0.0; 2]; 2]);
    }
    let q = q2.sqrt();
    let mut h = [[0.0; 2]; 2];
    for (i, row) in h.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = s.2[i][j] / q + s.0 * s.1[i] * s.1[j] / (q2 * q);
        }
    }
    (s.0.asin(), [s.1[0] / q, s.1[1] / q], h)
}

fn negative_definite(h: &Matrix2<f64>) -> bool {
    h[(0, 0)] < 0.0 && h.determinant() > 0.0
}

/// The Newton step for a maximum, or a shifted one where the Hessian is not negative
/// definite (then -(Hess - mu I) has smallest eigenvalue 1e-3 of the spectral spread, at
/// least 1e-12), capped at [`MAX_STEP_RAD`]; and whether the Hessian was definite.
fn ascent_step(t: &Terms) -> (Vector2<f64>, bool) {
    let h = &t.hess;
    let definite = negative_definite(h);
    let m = if definite {
        -h
    } else {
        let eig = h.symmetric_eigenvalues();
        let (lmax, spread) = (eig.max(), eig.abs().sum());
        let shift = lmax + (1e-3 * spread).max(1e-12);
        Matrix2::identity() * shift - h
    };
    let d = m
        .try_inverse()
        .map(|inv| inv * t.grad)
        .unwrap_or(t.grad * 1e-3);
    let n = d.norm();
    let d = if n > MAX_STEP_RAD {
        d * (MAX_STEP_RAD / n)
    } else {
        d
    };
    (d, definite)
}
