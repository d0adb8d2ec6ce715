//! The Jacobian df/dy of Eq. 5.2 with the optimal body axis substituted, by forward-mode
//! automatic differentiation (the hand-written [`dual::Dual9`], 9 directions) of the
//! model's equations, the body axis differentiated through the optimality condition; exact
//! in both conventions for alpha and 1_n ([`crate::model::frames::AeroFrame`]).
//!
//! f(tau, y) = F(y, 1_b*(y)), F the state and costate rates at a given body axis (Eq. 3.2,
//! Eqs. 3.25-3.27) and 1_b* the maximiser of H (Eqs. 3.28-3.33, [`super::control`]), so
//! df/dy = dF/dy + dF/d1_b d1_b*/dy. F is written here once more, generic over the scalar
//! ([`Num`]: f64 or a dual number), and evaluated at a dual y; 1_b*(y) is built as a dual
//! vector from the real optimum ([`EndoModel::optimum`]), per [`super::ControlCase`]:
//! - Stationary, zero sideslip: 1_b = cos(beta) 1_Vr + sin(beta) w, with 1_Vr, w and Phi
//!   dual through V_r and p_V (the plane itself moves) and d beta*/dy = -(dh'/dy)/h''(beta*)
//!   (implicit function theorem on h'(beta*) = 0): h' is evaluated with dual T, K v^2, Ma
//!   and Phi at the real beta*, and beta carries the dual part -(dh'/dy)/h''.
//! - Stationary, heads-up: 1_b*(theta, psi) of module `heads_up` in the basis (X0, Z0, y)
//!   of the real y, held fixed, with d x*/dy = -H_xx^{-1} d(grad H)/dy (implicit function
//!   theorem on the two-angle stationarity grad_(theta, psi) H = 0): grad H is evaluated
//!   with dual 1_Vr, p_V, T, K v^2, Ma and C_N,alpha(Ma, 0) at the real x*, H_xx is the real
//!   Hessian of `HeadsUpH::eval` there (1_b is held if it is singular).
//! - BracketEnd (both conventions): beta = -`BRACKET_MARGIN_RAD` (fixed),
//!   Phi + `BRACKET_MARGIN_RAD` or pi, in the moving plane of p_V and V_r.
//! - Pad, Antiparallel: 1_b = p_V/|p_V|; NoPrimer: 1_b = 1_Vr (r/|r| at the pad);
//!   VerticalRise: the pad vertical (fixed in ECI); Unconverged (heads-up refinement at its
//!   cap): the body axis reached, held fixed.
//!
//! alpha, 1_n, 1_y and the sideslip then follow from 1_b as in
//! [`crate::model::frames::aero_geometry_with`] (heads-up: 1_n = unit(Y_G x 1_b),
//! alpha = atan2(-1_Vr.1_n, 1_Vr.1_b), beta = asin(1_Vr.1_y), the side force
//! C_Y = -C_N,alpha(Ma, 0) beta along 1_y), and the coefficients as in [`crate::model::aero`].
//! Second derivatives that y-derivatives of F need:
//! - in Mach, of the rational fits: analytic (from the fits' polynomials), including that of
//!   C_N,alpha(Ma, 0) in the heads-up costate equations;
//! - in altitude, of rho, the speed of sound and DeltaT(h) (they enter through K_r, Ma_r and
//!   dT/dr of the costate equations): central differences of their analytic slopes with a
//!   step of `CURVATURE_STEP_M` (the atmosphere and the back-pressure spline give slopes
//!   only). Truncation (0.5 m / 6 km)^2 / 6 ~ 1e-9 relative; exact for the cubic spline.
//!   The planner atmosphere is a C1 Hermite interpolant ([`crate::model::atmosphere`]), so its
//!   slope is continuous and within 0.5 m of a knot the difference averages the two
//!   one-sided curvatures.
//!
//! Where f is not differentiable the result is the derivative of the formula the model
//! uses at that point: at the pad (|V_r| <= `PAD_SPEED_THRESHOLD`) G = 0 and Ma is held;
//! zero sideslip at alpha ~ 0 (sin alpha < `ALPHA_ZERO_RAD`): alpha is held and 1_n = +-u;
//! heads-up with 1_b within `CROSS_RANGE_AXIS_SIN` of +-Y_G: 1_n held; for p_V parallel to
//! V_r (Phi < `PHI_PARALLEL_RAD`) Phi is held and w = u (1_b held when u is undefined as
//! well); where h'' = 0 beta is held.

mod axis;
pub(crate) mod dual;
mod scalar;

pub(crate) use self::axis::Optimum;
pub(crate) use self::scalar::Num;

use self::dual::Dual9;
use self::scalar::{
    cross, cross_re, dot, lift, lin, norm, plus, re, scale, sub, unit, Coefficients, Taylor, V3,
};
use super::{EndoModel, Found};
use crate::endo::bvp::{Jac, Y};
use crate::model::frames::{
    aero_geometry, heads_up_normal, AeroFrame, ALPHA_ZERO_RAD, CROSS_RANGE_AXIS_SIN,
    PAD_SPEED_THRESHOLD,
};

/// Altitude step (m) of the central differences of the altitude slopes.
pub const CURVATURE_STEP_M: f64 = 0.5;

/// [`super::aero_terms::Local`] in the scalar T.
struct LocalJet<T> {
    r: V3<T>,
    rn: T,
    vr: V3<T>,
    /// |V_r| (held at the pad) and V_r.V_r.
    speed: T,
    speed2: T,
    /// V_r/|V_r| off the pad (`unit(vr)`, the same bits); V_r at the pad.
    uvr: V3<T>,
    k: T,
    /// K v^2.
    kv2: T,
    k_r: T,
    mach: T,
    mach_r: T,
    mach_per_speed: T,
    thrust: T,
    thrust_r: T,
    /// Heads-up: the side-force slope C_N,alpha(Ma, 0) and its Mach slope; 0 otherwise.
    cn_alpha0: T,
    cn_alpha0_mach: T,
    coefficients: Coefficients,
}

impl<T: Num> LocalJet<T> {
    /// unit(V_r), computed once off the pad.
    fn unit_vr(&self) -> V3<T> {
        if self.speed.re() > PAD_SPEED_THRESHOLD {
            self.uvr
        } else {
            unit(&self.vr)
        }
    }
}

/// alpha, 1_n, 1_Vr, 1_y and the sideslip of [`crate::model::frames::AeroGeometry`] in T.
struct Geometry<T> {
    alpha: T,
    un: V3<T>,
    uvr: V3<T>,
    uy: V3<T>,
    beta: T,
}

impl EndoModel {
    /// df/dy at (tau, y) (Eq. 5.2, the optimal body axis substituted; see the module docs).
    ///
    /// f depends on p_r only through p_r' = -(p_r + G) (1_b* and the rest do not involve
    /// p_r: it enters H as p_r.V alone), so the p_r columns are (0, 0, 0, -I) and the dual
    /// numbers carry the 9 directions of r, V and p_V.
    pub fn analytic_jacobian(&self, tau: f64, y: &Y) -> Jac {
        self.analytic_jacobian_from(tau, y, None)
    }

    /// [`EndoModel::analytic_jacobian`] with the optimal control at (tau, y) and its local
    /// data given when known (`Some`: from the right-hand side at the same (tau, y)).
    pub(crate) fn analytic_jacobian_from(&self, tau: f64, y: &Y, known: Option<&Found>) -> Jac {
        let opt = self.optimum_from(tau, y, known);
        let yd: [Dual9; 12] = std::array::from_fn(|k| match k {
            0..=5 => Dual9::variable(y[k], k),
            6..=8 => Dual9::from(y[k]),
            _ => Dual9::variable(y[k], k - 3),
        });
        let f = self.rhs_in(tau, &yd, &opt);
        let mut j = Jac::zeros();
        for (i, fi) in f.into_iter().enumerate() {
            let d = fi.eps;
            for c in 0..6 {
                j[(i, c)] = d[c];
                j[(i, c + 6)] = if c < 3 { 0.0 } else { d[c + 3] };
            }
        }
        for k in 0..3 {
            j[(9 + k, 6 + k)] = -1.0;
        }
        j
    }

    /// f(tau, y) in the scalar T at the optimal control `opt` of y's real part
    /// ([`EndoModel::optimum`]).
    pub(crate) fn rhs_in<T: Num>(&self, tau: f64, y: &[T; 12], opt: &Optimum) -> [T; 12] {
        let part = |k: usize| [y[k], y[k + 1], y[k + 2]];
        let (r, v, pr, pv) = (part(0), part(3), part(6), part(9));
        let l = self.local_in(tau, &r, &v);
        let ub = self.axis_in(opt, &l, &pv);
        let geo = self.geometry_in(&ub, &l);
        let c = l.coefficients.eval(l.mach, geo.alpha);
        let kv2 = l.kv2;
        let (axial, normal) = (kv2 * c.ca, kv2 * c.cn);
        // C_Y = -C_N,alpha(Ma, 0) beta (heads-up; beta = 0 and C_N,alpha(Ma, 0) := 0 else).
        let side = -kv2 * l.cn_alpha0 * geo.beta;
        // V' (Eq. 3.2) and (dH/dr, dH/dV) (Eq. 3.25), as in `aero_terms::Forces`.
        let r3 = l.rn * l.rn * l.rn;
        let acc = [0, 1, 2].map(|i| {
            -l.r[i] / r3 + ub[i] * (l.thrust - axial) + geo.un[i] * normal + geo.uy[i] * side
        });
        let gravity_r = lin(
            &pv,
            -r3.recip(),
            &r,
            dot(&pv, &r) * 3.0 / (r3 * l.rn * l.rn),
        );
        let (pb, pn, py) = (dot(&pv, &ub), dot(&pv, &geo.un), dot(&pv, &geo.uy));
        let bracket = -pb * c.ca + pn * c.cn - py * l.cn_alpha0 * geo.beta;
        let bracket_mach = -pb * c.ca_mach + pn * c.cn_mach - py * l.cn_alpha0_mach * geo.beta;
        let bracket_alpha = -pb * c.ca_alpha + pn * c.cn_alpha;
        let sp = l.speed;
        let radial = sp * bracket * 2.0 + l.speed2 * l.mach_per_speed * bracket_mach;
        let g = if sp.re() <= PAD_SPEED_THRESHOLD {
            [T::zero(); 3]
        } else if self.aero_frame == AeroFrame::HeadsUp {
            // d alpha/dV_r = -(a 1_n + c 1_b)/(a^2 + c^2), a = V_r.1_b, c = -V_r.1_n;
            // d beta/dV_r = (1_y - sin(beta) 1_Vr)/(v cos(beta)) (module docs of `model`).
            let (a, cc) = (dot(&l.vr, &ub), -dot(&l.vr, &geo.un));
            let rho2 = a * a + cc * cc;
            let d_alpha = if rho2.re() > PAD_SPEED_THRESHOLD * PAD_SPEED_THRESHOLD {
                scale(&lin(&geo.un, a, &ub, cc), -rho2.recip())
            } else {
                [T::zero(); 3]
            };
            let (sb, cb) = geo.beta.sin_cos();
            let d_beta = if cb.re() > ALPHA_ZERO_RAD {
                scale(&plus(&geo.uy, &geo.uvr, -sb), (sp * cb).recip())
            } else {
                [T::zero(); 3]
            };
            let angles = lin(&d_alpha, bracket_alpha, &d_beta, -py * l.cn_alpha0);
            scale(&lin(&geo.uvr, radial, &angles, l.speed2), l.k)
        } else {
            let (sa, ca) = geo.alpha.sin_cos();
            let t = lin(&ub, sa, &geo.un, ca);
            let mut g = lin(&geo.uvr, radial, &t, -sp * bracket_alpha);
            if sa.re().abs() >= ALPHA_ZERO_RAD {
                let lateral = -sp * c.cn * py / sa;
                g = plus(&g, &geo.uy, lateral);
            }
            scale(&g, l.k)
        };
        let aero_h = l.k_r * l.speed2 * bracket + kv2 * bracket_mach * l.mach_r;
        let radial_h = (pb * l.thrust_r + aero_h) / l.rn;
        let og = cross_re(&self.omega, &g);
        let mut out = [T::zero(); 12];
        for i in 0..3 {
            out[i] = v[i];
            out[3 + i] = acc[i];
            out[6 + i] = -(gravity_r[i] + l.r[i] * radial_h + og[i]);
            out[9 + i] = -(pr[i] + g[i]);
        }
        out
    }

    /// [`EndoModel::local`] in T: the altitude profiles to first order about the real
    /// altitude, their slopes with the differenced curvatures.
    fn local_in<T: Num>(&self, tau: f64, r: &V3<T>, v: &V3<T>) -> LocalJet<T> {
        let rn = norm(r);
        let r0 = self.scales.length_m;
        let alt = (rn - 1.0) * r0;
        let (h, dh) = (alt.re(), alt - alt.re());
        let air = self.atmosphere.sample(h);
        let (up, dn) = (
            self.atmosphere.sample(h + CURVATURE_STEP_M),
            self.atmosphere.sample(h - CURVATURE_STEP_M),
        );
        let diff = |a: f64, b: f64| (a - b) / (2.0 * CURVATURE_STEP_M);
        let rho = Taylor {
            value: air.density_kg_m3,
            slope: air.density_slope_kg_m4,
            curvature: diff(up.density_slope_kg_m4, dn.density_slope_kg_m4),
        };
        let sound = Taylor {
            value: air.sound_speed_mps,
            slope: air.sound_speed_slope_per_s,
            curvature: diff(up.sound_speed_slope_per_s, dn.sound_speed_slope_per_s),
        };
        let engine = &self.engines[self.history.segment(tau)];
        let (delta_n, delta_slope) = engine.delta_thrust_n(h);
        let delta = Taylor {
            value: delta_n,
            slope: delta_slope,
            curvature: diff(
                engine.thrust_slope_n_per_m(h + CURVATURE_STEP_M),
                engine.thrust_slope_n_per_m(h - CURVATURE_STEP_M),
            ),
        };
        let mass_kg = self.history.mass_kg(tau);
        let throttle = self.history.throttle(tau);
        let area_per_2m = self.reference_area_m2 / (2.0 * mass_kg);
        let weight_n = mass_kg * self.scales.accel_mps2;
        let vr = sub(v, &cross_re(&self.omega, r));
        let speed2 = dot(&vr, &vr);
        let (speed, uvr) = if speed2.re().sqrt() <= PAD_SPEED_THRESHOLD {
            (T::from(speed2.re().sqrt()), vr)
        } else {
            let speed = speed2.sqrt();
            (speed, scale(&vr, speed.recip()))
        };
        let k = rho.value(dh) * (self.aero_scale * r0 * area_per_2m);
        let a = sound.value(dh);
        let mach_per_speed = a.recip() * self.scales.speed_mps;
        let mach = speed * mach_per_speed;
        let coefficients = Coefficients::new(&self.aero, mach.re());
        let (cn_alpha0, cn_alpha0_mach) = match self.aero_frame {
            AeroFrame::HeadsUp => coefficients.normal_slope_at_zero_alpha(mach),
            AeroFrame::ZeroSideslip => (T::zero(), T::zero()),
        };
        LocalJet {
            r: *r,
            rn,
            vr,
            speed,
            speed2,
            uvr,
            k,
            kv2: k * speed2,
            k_r: rho.slope(dh) * (self.aero_scale * r0 * r0 * area_per_2m),
            mach,
            mach_r: -mach * sound.slope(dh) * r0 / a,
            mach_per_speed,
            thrust: (delta.value(dh) + throttle * engine.vacuum_thrust_n) / weight_n,
            thrust_r: delta.slope(dh) * (r0 / weight_n),
            cn_alpha0,
            cn_alpha0_mach,
            coefficients,
        }
    }

    /// alpha, 1_n, 1_Vr, 1_y and beta of the unit body axis `ub` in the model's convention
    /// ([`crate::model::frames::aero_geometry_with`]).
    fn geometry_in<T: Num>(&self, ub: &V3<T>, l: &LocalJet<T>) -> Geometry<T> {
        match self.aero_frame {
            AeroFrame::HeadsUp => self.heads_up_geometry_in(ub, l),
            AeroFrame::ZeroSideslip => self.zero_sideslip_geometry_in(ub, l),
        }
    }

    /// Heads-up: 1_n = unit(Y_G x 1_b) (held, from [`heads_up_normal`], within
    /// `CROSS_RANGE_AXIS_SIN` of 1_b = +-Y_G), 1_y = 1_b x 1_n,
    /// alpha = atan2(-1_Vr.1_n, 1_Vr.1_b), beta = asin(1_Vr.1_y); at the pad alpha = beta = 0.
    fn heads_up_geometry_in<T: Num>(&self, ub: &V3<T>, l: &LocalJet<T>) -> Geometry<T> {
        let c = cross_re(&self.y_g, ub);
        let un = if norm(&c).re() > CROSS_RANGE_AXIS_SIN {
            unit(&c)
        } else {
            lift(&heads_up_normal(&re(ub), &re(&l.vr), &self.y_g))
        };
        let uy = cross(ub, &un);
        if l.speed.re() <= PAD_SPEED_THRESHOLD {
            return Geometry {
                alpha: T::zero(),
                un,
                uvr: *ub,
                uy,
                beta: T::zero(),
            };
        }
        let uvr = l.uvr;
        let s = dot(&uvr, &uy);
        let beta = if s.re().abs() < 1.0 {
            s.asin()
        } else {
            T::from(s.re().clamp(-1.0, 1.0).asin())
        };
        Geometry {
            alpha: (-dot(&uvr, &un)).atan2(dot(&uvr, ub)),
            un,
            uvr,
            uy,
            beta,
        }
    }

    /// Zero sideslip ([`crate::model::frames::aero_geometry_with`], Eqs. 3.13-3.16): 1_n in
    /// the plane of 1_b and V_r on the side of u = unit(Y_G x 1_Vr); beta = 0.
    fn zero_sideslip_geometry_in<T: Num>(&self, ub: &V3<T>, l: &LocalJet<T>) -> Geometry<T> {
        let up_normal = |uvr: &V3<T>| {
            let c = cross_re(&self.y_g, uvr);
            if norm(&c).re() > 1e-12 {
                return unit(&c);
            }
            let part = plus(ub, uvr, -dot(ub, uvr));
            if norm(&part).re() > 1e-12 {
                return unit(&part);
            }
            lift(&aero_geometry(&re(ub), &re(&l.vr), &self.y_g).up)
        };
        let done = |alpha: T, un: V3<T>, uvr: V3<T>| Geometry {
            alpha,
            un,
            uvr,
            uy: cross(ub, &un),
            beta: T::zero(),
        };
        if l.speed.re() <= PAD_SPEED_THRESHOLD {
            return done(T::zero(), up_normal(ub), *ub);
        }
        let uvr = l.uvr;
        let up = up_normal(&uvr);
        let w = cross(&uvr, &up);
        let (b_v, b_u, b_w) = (dot(ub, &uvr), dot(ub, &up), dot(ub, &w));
        let sign = if b_u.re() >= 0.0 { 1.0 } else { -1.0 };
        let s = (b_u * b_u + b_w * b_w).sqrt();
        if s.re() < ALPHA_ZERO_RAD {
            let flip = if b_v.re() >= 0.0 { 1.0 } else { -1.0 };
            let alpha = T::from(sign * s.re().atan2(b_v.re()));
            return done(alpha, scale(&up, T::from(flip)), uvr);
        }
        let d = scale(&lin(&up, b_u, &w, b_w), s.recip());
        done(
            s.atan2(b_v) * sign,
            lin(&d, b_v * sign, &uvr, -s * sign),
            uvr,
        )
    }
}
