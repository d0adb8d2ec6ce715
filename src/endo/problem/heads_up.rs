//! The optimal body axis (Eq. 3.28) in the heads-up convention ([`crate::model::frames`], "aero"):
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
//! and halved until H does not fall (Newton steps below 1e-6 rad are taken as they come).
//! It stops when a step taken with a negative-definite Hessian is below [`STEP_TOL_RAD`]
//! (the next Newton step would be ~1e-24 rad: the result is smooth in the state to
//! rounding), converged if the Hessian at the end point is negative definite: that of the
//! step's start decides where it is so with a margin that no change over the step reaches.
//! The line search compares H alone ([`HeadsUpH::point`]); the derivatives are formed at
//! the points it accepts.

use super::aero_terms::AlphaSlice;
use nalgebra::{Matrix2, Vector2, Vector3};

/// Largest Newton step in (theta, psi) (rad).
pub const MAX_STEP_RAD: f64 = 0.1;
/// Newton stops after a step below this (rad) taken with a negative-definite Hessian.
pub const STEP_TOL_RAD: f64 = 1e-12;

/// Below this squared norm (of (e.1_b, e.1_n), or of 1 - s^2 for the sideslip) the
/// relative velocity lies along the body y axis: alpha (or beta) is taken as 0 with zero
/// derivatives, a state never flown (|V_r| >= 1e-15 in units of sqrt(R0 g0) is 8e-12 m/s).
pub const DEGENERATE_NORM2: f64 = 1e-30;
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
            let nn = n.norm();
            (nn > 1e-9).then(|| n / nn)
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
    #[cfg(test)]
    pub fn axis(&self, x: &Vector2<f64>) -> Vector3<f64> {
        self.axis_at(&self.point(x))
    }

    /// H, dH/d(theta, psi) and the Hessian (module docs).
    pub fn eval(&self, x: &Vector2<f64>) -> Terms {
        self.terms(&self.point(x))
    }

    /// H at (theta, psi) with what its derivatives reuse ([`HeadsUpH::terms`]); the same
    /// value as [`HeadsUpH::eval`]'s, which the refinement's line search compares.
    fn point(&self, x: &Vector2<f64>) -> Point {
        let (st, ct) = x[0].sin_cos();
        let (sp, cp) = x[1].sin_cos();
        let rot = |v: &[f64; 3]| [ct * v[0] + st * v[1], st * v[0] - ct * v[1], v[2]];
        let (e, p) = (rot(&self.e), rot(&self.p));
        // a = e.1_b, c = -e.1_n, s = e.1_y.
        let a = cp * e[0] + sp * e[2];
        let c = -e[1];
        let s = cp * e[2] - sp * e[0];
        let r2 = a * a + c * c;
        // V_r along the body y axis (never flown): alpha := 0 (flat, see `terms`).
        let alpha = if r2 <= DEGENERATE_NORM2 {
            0.0
        } else {
            c.atan2(a)
        };
        let beta = s.clamp(-1.0, 1.0).asin();
        let (ca, cn) = self.slice.eval(alpha);
        let k = self.kv2;
        let (pb, py) = (cp * p[0] + sp * p[2], cp * p[2] - sp * p[0]);
        let m = -k * self.cn_alpha0;
        // H = Pb F(alpha) + Pn G(alpha) + Py M beta, summed from 0 term by term.
        let h = 0.0 + pb * (self.thrust - k * ca[0]) + p[1] * (k * cn[0]) + py * (m * beta);
        Point {
            sc: [st, ct, sp, cp],
            e,
            p,
            a,
            s,
            pb,
            py,
            r2,
            alpha,
            beta,
            ca,
            cn,
            h,
        }
    }

    /// The gradient and Hessian of H at `pt` by the chain rule (module docs). The jets of
    /// c = -e2 and Pn = p2 depend on theta alone (gradients [-e1, 0] and [p1, 0], Hessians
    /// [[-c, 0], [0, 0]] and [[-p2, 0], [0, 0]]) and the side-force term is linear in beta:
    /// their zero entries are left out of the sums (which only drops additions of +-0).
    fn terms(&self, pt: &Point) -> Terms {
        let [_, _, sp, cp] = pt.sc;
        let [e1, e2, e3] = pt.e;
        let [p1, p2, p3] = pt.p;
        let (pb, py) = (pt.pb, pt.py);
        // a = e.1_b, c = -e.1_n, s = e.1_y and their derivatives ([theta, psi]).
        let (a, c, sy) = (pt.a, -e2, pt.s);
        let a_: Jet = (
            a,
            [cp * c, -sp * e1 + cp * e3],
            [[-cp * e1, -sp * c], [-sp * c, -a]],
        );
        let s_: Jet = (
            sy,
            [-sp * c, -sp * e3 - cp * e1],
            [[sp * e1, -cp * c], [-cp * c, -sy]],
        );
        let pb_: Jet = (
            pb,
            [-cp * p2, -sp * p1 + cp * p3],
            [[-cp * p1, sp * p2], [sp * p2, -pb]],
        );
        let py_: Jet = (
            py,
            [sp * p2, -sp * p3 - cp * p1],
            [[sp * p1, cp * p2], [cp * p2, -py]],
        );
        let (_, al1, al2) = alpha_jet(&a_, c, -e1, pt.r2, pt.alpha);
        let (_, be1, be2) = asin_jet(&s_, pt.beta);
        let (ca, cn) = (pt.ca, pt.cn);
        let k = self.kv2;
        // H = Pb F(alpha) + Pn G(alpha) + Py M beta.
        let f = [self.thrust - k * ca[0], -k * ca[1], -k * ca[2]];
        let g = [k * cn[0], k * cn[1], k * cn[2]];
        let m = -k * self.cn_alpha0;
        let mb = m * pt.beta;
        let mut t = Terms {
            h: pt.h,
            grad: Vector2::zeros(),
            hess: Matrix2::zeros(),
        };
        // Each term w(x) phi(angle(x)) adds w' phi + w phi' angle' to the gradient and
        // w'' phi + (w'_i angle'_j + w'_j angle'_i) phi' + w (phi'' angle'_i angle'_j
        // + phi' angle''_ij) to the Hessian.
        let (w1, w2) = (pb_.1, pb_.2);
        for i in 0..2 {
            t.grad[i] += w1[i] * f[0] + pb * f[1] * al1[i];
            for j in 0..2 {
                t.hess[(i, j)] += w2[i][j] * f[0]
                    + (w1[i] * al1[j] + w1[j] * al1[i]) * f[1]
                    + pb * (f[2] * al1[i] * al1[j] + f[1] * al2[i][j]);
            }
        }
        // Pn G(alpha).
        let pg = p2 * g[1];
        t.grad[0] += p1 * g[0] + pg * al1[0];
        t.grad[1] += pg * al1[1];
        let pn_part = |i: usize, j: usize| p2 * (g[2] * al1[i] * al1[j] + g[1] * al2[i][j]);
        t.hess[(0, 0)] += -p2 * g[0] + (p1 * al1[0] + p1 * al1[0]) * g[1] + pn_part(0, 0);
        t.hess[(0, 1)] += p1 * al1[1] * g[1] + pn_part(0, 1);
        t.hess[(1, 0)] += p1 * al1[1] * g[1] + pn_part(1, 0);
        t.hess[(1, 1)] += pn_part(1, 1);
        // Py M beta.
        let (w1, w2) = (py_.1, py_.2);
        for i in 0..2 {
            t.grad[i] += w1[i] * mb + py * m * be1[i];
            for j in 0..2 {
                t.hess[(i, j)] +=
                    w2[i][j] * mb + (w1[i] * be1[j] + w1[j] * be1[i]) * m + py * (m * be2[i][j]);
            }
        }
        t
    }

    /// The unit body axis at `pt`, from the sines and cosines at hand.
    fn axis_at(&self, pt: &Point) -> Vector3<f64> {
        self.axis_from(pt.sc)
    }

    /// The unit body axis from [sin theta, cos theta, sin psi, cos psi].
    fn axis_from(&self, [st, ct, sp, cp]: [f64; 4]) -> Vector3<f64> {
        (self.x0 * ct + self.z0 * st) * cp + self.y * sp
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
            return self.point(&self.coords(b)).h;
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
        let mut pt = self.point(&x);
        let mut t = self.terms(&pt);
        for _ in 0..MAX_ITERATIONS {
            let (d, definite) = ascent_step(&t);
            let Some((xn, found)) = self.line_search(&x, &pt, t.h, d, definite) else {
                return (self.axis_at(&pt), false);
            };
            // A step lost to rounding (xn = x bitwise) leaves the point as it is.
            let same = same_bits(&xn, &x);
            if definite && (xn - x).norm() < STEP_TOL_RAD {
                return if same {
                    (self.axis_at(&pt), negative_definite(&t.hess))
                } else {
                    self.converged_at(&xn, &t.hess)
                };
            }
            if !same {
                pt = found.unwrap_or_else(|| self.point(&xn));
                t = self.terms(&pt);
                x = xn;
            }
        }
        (self.axis_at(&pt), false)
    }

    /// The step from `x` (at `pt`, H = `h`): `d` halved until H does not fall (up to 60
    /// times), or as it comes where Newton's (`definite`) is below 1e-6 rad (H is flat to
    /// rounding there, and is not evaluated). The new point, with the point there if it was
    /// evaluated; none if H fell along every step.
    fn line_search(
        &self,
        x: &Vector2<f64>,
        pt: &Point,
        h: f64,
        d: Vector2<f64>,
        definite: bool,
    ) -> Option<(Vector2<f64>, Option<Point>)> {
        let mut step = d;
        for _ in 0..60 {
            let mut xn = x + step;
            xn[1] = xn[1].clamp(-PSI_MAX_RAD, PSI_MAX_RAD);
            if definite && step.norm() < 1e-6 {
                return Some((xn, None));
            }
            let next = if same_bits(&xn, x) {
                *pt
            } else {
                self.point(&xn)
            };
            if next.h >= h {
                return Some((xn, Some(next)));
            }
            step *= 0.5;
        }
        None
    }

    /// The converged body axis at `x`, a Newton step below [`STEP_TOL_RAD`] from where the
    /// Hessian was `hess` (negative definite), and whether the Hessian at `x` is negative
    /// definite: it is when `hess` is with a margin ([`robustly_negative_definite`]),
    /// which no change of the Hessian over that step reaches; else it is evaluated.
    fn converged_at(&self, x: &Vector2<f64>, hess: &Matrix2<f64>) -> (Vector3<f64>, bool) {
        if robustly_negative_definite(hess) {
            let (st, ct) = x[0].sin_cos();
            let (sp, cp) = x[1].sin_cos();
            (self.axis_from([st, ct, sp, cp]), true)
        } else {
            let pt = self.point(x);
            (self.axis_at(&pt), negative_definite(&self.terms(&pt).hess))
        }
    }
}

/// What [`HeadsUpH::point`] computes at (theta, psi) for H: sin and cos of theta and psi
/// ([st, ct, sp, cp]), the (b_theta, 1_n, y) components of e and p, a = e.1_b, s = e.1_y,
/// Pb, Py, a^2 + c^2, alpha, beta, the slice at alpha and H.
#[derive(Debug, Clone, Copy)]
struct Point {
    sc: [f64; 4],
    e: [f64; 3],
    p: [f64; 3],
    a: f64,
    s: f64,
    pb: f64,
    py: f64,
    r2: f64,
    alpha: f64,
    beta: f64,
    ca: [f64; 3],
    cn: [f64; 3],
    h: f64,
}

/// Whether two points are the same bit for bit (so that H there is the same).
fn same_bits(a: &Vector2<f64>, b: &Vector2<f64>) -> bool {
    a.iter()
        .zip(b.iter())
        .all(|(u, v)| u.to_bits() == v.to_bits())
}

/// atan2(c, a) of the jet `a` and the jet of c = -e2 (gradient [c1, 0], Hessian
/// [[-c, 0], [0, 0]]), given r2 = a^2 + c^2 and the value `angle` = atan2(c, a)
/// ([`HeadsUpH::point`]).
fn alpha_jet(a: &Jet, c: f64, c1: f64, r2: f64, angle: f64) -> Jet {
    if r2 <= DEGENERATE_NORM2 {
        // V_r along the body y axis (never flown): alpha := 0, flat.
        return (0.0, [0.0; 2], [[0.0; 2]; 2]);
    }
    let (a0, a1, a2) = a;
    // d(a c' - c a') and (a a' + c c') / r2^2 (the derivatives of num / r2).
    let num = [a0 * c1 - c * a1[0], -(c * a1[1])];
    let dnum = [
        [
            a1[0] * c1 + a0 * -c - c1 * a1[0] - c * a2[0][0],
            a1[1] * c1 - c * a2[0][1],
        ],
        [-(c1 * a1[1]) - c * a2[1][0], -(c * a2[1][1])],
    ];
    let q = [a0 * a1[0] + c * c1, a0 * a1[1]];
    let mut h = [[0.0; 2]; 2];
    for (i, row) in h.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = dnum[i][j] / r2 - num[i] * 2.0 * q[j] / (r2 * r2);
        }
    }
    (angle, [num[0] / r2, num[1] / r2], h)
}

/// asin(s) of a jet given its value `angle` = asin(s) (|s| < 1; s = +-1 is V_r along
/// +-1_y, never flown: flat there).
fn asin_jet(s: &Jet, angle: f64) -> Jet {
    let q2 = 1.0 - s.0 * s.0;
    if q2 <= DEGENERATE_NORM2 {
        return (angle, [0.0; 2], [[0.0; 2]; 2]);
    }
    let q = q2.sqrt();
    let mut h = [[0.0; 2]; 2];
    for (i, row) in h.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = s.2[i][j] / q + s.0 * s.1[i] * s.1[j] / (q2 * q);
        }
    }
    (angle, [s.1[0] / q, s.1[1] / q], h)
}

fn negative_definite(h: &Matrix2<f64>) -> bool {
    h[(0, 0)] < 0.0 && h.determinant() > 0.0
}

/// Relative margin of [`robustly_negative_definite`].
const DEFINITE_MARGIN: f64 = 1e-6;

/// Negative definite with a margin: with S = max |h_ij| and eps = [`DEFINITE_MARGIN`],
/// h_00 < -eps S and det h > eps S^2, so that h + E is negative definite for every E with
/// entries below eps S / 8 (h_00 + E_00 < 0, and det moves by at most
/// 4 |E| S + 2 |E|^2 < eps S^2). Over a step below [`STEP_TOL_RAD`] the Hessian changes by
/// about 1e-12 |H'''| plus rounding: far below 1e-7 S unless H''' exceeds 1e5 S (only near
/// the coordinates' singularities, never flown).
fn robustly_negative_definite(h: &Matrix2<f64>) -> bool {
    let s = h.amax();
    h[(0, 0)] < -DEFINITE_MARGIN * s && h.determinant() > DEFINITE_MARGIN * s * s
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
