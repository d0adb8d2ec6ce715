//! The optimal body axis 1_b*(y) as a function of y in the dual scalar (module docs of
//! [`super`]): from the real optimum, through the optimality condition by the implicit
//! function theorem where 1_b* is a stationary point of H, as the fixed formula of each
//! other case.

use super::scalar::{cross_re, dot, dot_re, eps, lift, lin, norm, plus, scale, unit, Num, V3};
use super::LocalJet;
use crate::endo::bvp::Y;
use crate::endo::problem::aero_terms::AlphaSlice;
use crate::endo::problem::control::{
    Control, ControlCase, BRACKET_MARGIN_RAD, MIN_UP_NORMAL_NORM, PHI_PARALLEL_RAD,
};
use crate::endo::problem::heads_up::{HeadsUpH, DEGENERATE_NORM2};
use crate::endo::problem::{parts, EndoModel, Found};
use crate::model::frames::{AeroFrame, PAD_SPEED_THRESHOLD};
use nalgebra::{Matrix2, Vector2, Vector3};
use std::f64::consts::PI;

/// |beta - (-`BRACKET_MARGIN_RAD`)| below which a heads-up bracket end is the lower end
/// (the heads-up search reports beta through atan2, so it carries rounding).
const BRACKET_END_MATCH_RAD: f64 = 1e-9;

/// The real optimal control at one (tau, y) with what the implicit function theorem needs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Optimum {
    pub control: Control,
    /// Heads-up stationary optimum: its coordinates and inverse Hessian.
    heads_up: Option<HeadsUpOptimum>,
}

/// A heads-up stationary 1_b*: (theta*, psi*) in the basis (X0, Z0, y) of
/// [`HeadsUpH`] at the real y, held fixed while y varies, and H_xx^{-1} there.
#[derive(Debug, Clone, Copy)]
struct HeadsUpOptimum {
    x: Vector2<f64>,
    hess_inv: Matrix2<f64>,
    basis: [Vector3<f64>; 3],
}

impl EndoModel {
    /// The optimal control at (tau, y) ([`EndoModel::control`]) with, for a heads-up
    /// stationary optimum, its coordinates and the inverse of the Hessian of H there
    /// ([`HeadsUpH::eval`]; none if that Hessian is singular, then 1_b is held).
    #[cfg(test)]
    pub(crate) fn optimum(&self, tau: f64, y: &Y) -> Optimum {
        self.optimum_from(tau, y, None)
    }

    /// [`EndoModel::optimum`], the local data and the search skipped when `known` holds them
    /// at (tau, y) (from the right-hand side there: the same bits).
    pub(crate) fn optimum_from(&self, tau: f64, y: &Y, known: Option<&Found>) -> Optimum {
        let [r, v, pr, pv] = parts(y);
        let (local, control) = match known {
            Some(f) => (f.local, f.control),
            None => {
                let local = self.local(tau, &r, &v);
                let control = self.control_at(tau, &local, &pr, &pv);
                (local, control)
            }
        };
        let stationary_heads_up =
            self.aero_frame == AeroFrame::HeadsUp && control.case == ControlCase::Stationary;
        let heads_up = stationary_heads_up
            .then(|| {
                let hu = HeadsUpH::new(
                    local.thrust,
                    local.k * local.speed * local.speed,
                    AlphaSlice::at(&self.aero, &local),
                    &(local.vr / local.speed),
                    &pv,
                    &self.y_g,
                );
                let x = hu.coords(&control.body_axis);
                let hess_inv = hu.eval(&x).hess.try_inverse()?;
                hess_inv
                    .iter()
                    .all(|h| h.is_finite())
                    .then_some(HeadsUpOptimum {
                        x,
                        hess_inv,
                        basis: hu.basis(),
                    })
            })
            .flatten();
        Optimum { control, heads_up }
    }

    /// The optimal 1_b of `opt` as a function of y (module docs).
    pub(super) fn axis_in<T: Num>(&self, opt: &Optimum, l: &LocalJet<T>, pv: &V3<T>) -> V3<T> {
        let control = &opt.control;
        let moving = l.speed.re() > PAD_SPEED_THRESHOLD;
        let heads_up = self.aero_frame == AeroFrame::HeadsUp;
        match control.case {
            ControlCase::Pad | ControlCase::Antiparallel => unit(pv),
            ControlCase::NoPrimer if moving => l.uvr,
            ControlCase::NoPrimer => unit(&l.r),
            ControlCase::Unconverged | ControlCase::VerticalRise => lift(&control.body_axis),
            ControlCase::Stationary if heads_up => match &opt.heads_up {
                Some(o) => Self::heads_up_axis_in(o, l, pv),
                None => lift(&control.body_axis),
            },
            ControlCase::Stationary | ControlCase::BracketEnd => {
                let e = l.unit_vr();
                let upv = unit(pv);
                let along = dot(&upv, &e);
                let perp = plus(&upv, &e, -along);
                let perp_n = norm(&perp);
                let phi_re = perp_n.re().atan2(along.re());
                let c = cross_re(&self.y_g, &e);
                let u = (norm(&c).re() > MIN_UP_NORMAL_NORM).then(|| unit(&c));
                let (w, phi) = if phi_re >= PHI_PARALLEL_RAD {
                    (scale(&perp, perp_n.recip()), perp_n.atan2(along))
                } else {
                    match u {
                        Some(u) => (u, T::from(phi_re)),
                        None => return lift(&control.body_axis),
                    }
                };
                let s = match u {
                    Some(u) if dot(&w, &u).re() < 0.0 => -1.0,
                    _ => 1.0,
                };
                let b = control.beta_rad;
                let beta = match control.case {
                    ControlCase::Stationary => {
                        let (dh, d2h) = Self::dh_in(l, phi, s, b);
                        if d2h != 0.0 && d2h.is_finite() {
                            T::from(b) - eps(dh) / d2h
                        } else {
                            T::from(b)
                        }
                    }
                    _ if (b + BRACKET_MARGIN_RAD).abs() < BRACKET_END_MATCH_RAD => {
                        T::from(-BRACKET_MARGIN_RAD)
                    }
                    _ if phi_re + BRACKET_MARGIN_RAD <= PI => phi + BRACKET_MARGIN_RAD,
                    _ => T::from(PI),
                };
                let (sb, cb) = beta.sin_cos();
                lin(&e, cb, &w, sb)
            }
        }
    }

    /// (h'(beta)/P in T, h''(beta)/P real) at the real beta, as [`super::super::control::Plane::dh`].
    fn dh_in<T: Num>(l: &LocalJet<T>, phi: T, s: f64, beta: f64) -> (T, f64) {
        let c = l.coefficients.eval(l.mach, T::from(s * beta));
        let kv2 = l.kv2;
        let (a, a1, n, n1) = (kv2 * c.ca, kv2 * c.ca_alpha, kv2 * c.cn, kv2 * c.cn_alpha);
        let (sd, cd) = (phi - beta).sin_cos();
        let dh = (l.thrust - a + n1) * sd - (a1 + n) * cd * s;
        let (k, t) = (kv2.re(), l.thrust.re());
        let (a, a1, a2) = (a.re(), a1.re(), k * c.ca_alpha2);
        let (n, n1, n2) = (n.re(), n1.re(), k * c.cn_alpha2);
        let (sd, cd) = (sd.re(), cd.re());
        let d2h = s * (n2 - 2.0 * a1 - n) * sd - (t - a + 2.0 * n1 + a2) * cd;
        (dh, d2h)
    }

    /// Heads-up stationary 1_b*(y): x* + dx with dx = -H_xx^{-1} d(grad H)/dy dy (implicit
    /// function theorem on grad_(theta, psi) H = 0), grad H evaluated in T at the real x*.
    fn heads_up_axis_in<T: Num>(o: &HeadsUpOptimum, l: &LocalJet<T>, pv: &V3<T>) -> V3<T> {
        let [x0, z0, y] = &o.basis;
        let comp = |v: &V3<T>| [dot_re(x0, v), dot_re(z0, v), dot_re(y, v)];
        let e = l.unit_vr();
        let g = heads_up_gradient(&o.x, l, &comp(&e), &comp(pv)).map(eps);
        let h = &o.hess_inv;
        let theta = T::from(o.x[0]) - g[0] * h[(0, 0)] - g[1] * h[(0, 1)];
        let psi = T::from(o.x[1]) - g[0] * h[(1, 0)] - g[1] * h[(1, 1)];
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = psi.sin_cos();
        lin(&lin(&lift(x0), ct, &lift(z0), st), cp, &lift(y), sp)
    }
}

/// dH/d(theta, psi) at the real `x` in the fixed basis of [`HeadsUpOptimum`], from the
/// components `e` of 1_Vr and `p` of p_V in (X0, Z0, y): the first derivatives of
/// [`HeadsUpH::eval`] (see the docs of module `heads_up`), in T.
fn heads_up_gradient<T: Num>(x: &Vector2<f64>, l: &LocalJet<T>, e: &V3<T>, p: &V3<T>) -> [T; 2] {
    let (st, ct) = x[0].sin_cos();
    let (sp, cp) = x[1].sin_cos();
    let rot = |v: &V3<T>| (v[0] * ct + v[1] * st, v[0] * st - v[1] * ct, v[2]);
    let (e1, e2, e3) = rot(e);
    let (p1, p2, p3) = rot(p);
    let (a, c, s) = (e1 * cp + e3 * sp, -e2, e3 * cp - e1 * sp);
    let da = [c * cp, e3 * cp - e1 * sp];
    let dc = [-e1, T::zero()];
    let ds = [-c * sp, -(e3 * sp + e1 * cp)];
    let (pb, pn, py) = (p1 * cp + p3 * sp, p2, p3 * cp - p1 * sp);
    let dpb = [-p2 * cp, p3 * cp - p1 * sp];
    let dpn = [p1, T::zero()];
    let dpy = [p2 * sp, -(p3 * sp + p1 * cp)];
    // atan2 and asin as in `heads_up` (flat where V_r is along the body y axis).
    let r2 = a * a + c * c;
    let alpha = c.atan2(a);
    let d_alpha = |i: usize| {
        if r2.re() <= DEGENERATE_NORM2 {
            T::zero()
        } else {
            (a * dc[i] - c * da[i]) / r2
        }
    };
    let q2 = -s * s + 1.0;
    let beta = s.asin();
    let d_beta = |i: usize| {
        if q2.re() <= DEGENERATE_NORM2 {
            T::zero()
        } else {
            ds[i] / q2.sqrt()
        }
    };
    let co = l.coefficients.eval(l.mach, alpha);
    let kv2 = l.kv2;
    let f = l.thrust - kv2 * co.ca;
    let (f1, g0, g1) = (-kv2 * co.ca_alpha, kv2 * co.cn, kv2 * co.cn_alpha);
    let m = -kv2 * l.cn_alpha0;
    [0, 1].map(|i| {
        dpb[i] * f
            + (pb * f1 + pn * g1) * d_alpha(i)
            + dpn[i] * g0
            + dpy[i] * m * beta
            + py * m * d_beta(i)
    })
}
