//! The Jacobian df/dy of Eq. 5.2 with the optimal body axis substituted, by forward-mode
//! automatic differentiation (num-dual, 12 directions) of the model's equations, the body
//! axis differentiated through the optimality condition.
//!
//! f(tau, y) = F(y, 1_b*(y)), F the state and costate rates at a given body axis (Eq. 3.2,
//! Eqs. 3.25-3.27) and 1_b* the maximiser of H (Eqs. 3.28-3.33, [`super::control`]), so
//! df/dy = dF/dy + dF/d1_b d1_b*/dy. F is written here once more, generic over the scalar
//! ([`Num`]: f64 or a dual number), and evaluated at a dual y; 1_b*(y) is built as a dual
//! vector from the real optimum, per [`ControlCase`]:
//! - Stationary: 1_b = cos(beta) 1_Vr + sin(beta) w, with 1_Vr, w and Phi dual through V_r
//!   and p_V (the plane itself moves) and d beta*/dy = -(dh'/dy)/h''(beta*) (implicit
//!   function theorem on h'(beta*) = 0): h' is evaluated with dual T, K v^2, Ma and Phi at
//!   the real beta*, and beta carries the dual part -(dh'/dy)/h''.
//! - BracketEnd: beta = -`BRACKET_MARGIN_RAD` (fixed), Phi + `BRACKET_MARGIN_RAD` or pi.
//! - Pad, Antiparallel: 1_b = p_V/|p_V|; NoPrimer: 1_b = 1_Vr (r/|r| at the pad).
//!
//! alpha and 1_n then follow from 1_b as in [`crate::frames::aero_geometry`], and the
//! coefficients as in [`crate::aero`]. Second derivatives that y-derivatives of F need:
//! - in Mach, of the rational fits: analytic (from the fits' polynomials);
//! - in altitude, of rho, the speed of sound and DeltaT(h) (they enter through K_r, Ma_r and
//!   dT/dr of the costate equations): central differences of their analytic slopes with a
//!   step of `CURVATURE_STEP_M` (the atmosphere and the back-pressure spline give slopes
//!   only). Truncation (0.5 m / 6 km)^2 / 6 ~ 1e-9 relative; exact for the cubic spline.
//!
//! Where f is not differentiable the result is the derivative of the formula the model
//! uses at that point: at the pad (|V_r| <= `PAD_SPEED_THRESHOLD`) G = 0 and Ma is held;
//! at alpha ~ 0 (sin alpha < `ALPHA_ZERO_RAD`) alpha is held and 1_n = +-u; for p_V
//! parallel to V_r (Phi < `PHI_PARALLEL_RAD`) Phi is held and w = u (1_b held when u is
//! undefined as well); where h'' = 0 beta is held. Within 0.5 m of a US76 layer boundary
//! (where rho' jumps) the difference straddles the jump.

use super::control::{Control, ControlCase, BRACKET_MARGIN_RAD, PHI_PARALLEL_RAD};
use super::EndoModel;
use crate::aero::{AeroModel, RationalFit};
use crate::endo::bvp::{Jac, Y};
use crate::frames::{aero_geometry, ALPHA_ZERO_RAD, PAD_SPEED_THRESHOLD};
use nalgebra::{Const, Vector3, U1};
use num_dual::{DualNum, DualSVec64};
use std::f64::consts::PI;

/// Altitude step (m) of the central differences of the altitude slopes.
pub const CURVATURE_STEP_M: f64 = 0.5;

/// The scalar the model is evaluated in: f64 or a dual number over f64.
pub(crate) trait Num: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Num for T {}

type V3<T> = [T; 3];

fn lift<T: Num>(a: &Vector3<f64>) -> V3<T> {
    [T::from(a.x), T::from(a.y), T::from(a.z)]
}
fn dot<T: Num>(a: &V3<T>, b: &V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross<T: Num>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn lin<T: Num>(a: &V3<T>, ka: T, b: &V3<T>, kb: T) -> V3<T> {
    [0, 1, 2].map(|i| a[i] * ka + b[i] * kb)
}
fn scale<T: Num>(a: &V3<T>, k: T) -> V3<T> {
    a.map(|x| x * k)
}
fn norm<T: Num>(a: &V3<T>) -> T {
    dot(a, a).sqrt()
}
fn unit<T: Num>(a: &V3<T>) -> V3<T> {
    scale(a, norm(a).recip())
}
fn re<T: Num>(a: &V3<T>) -> Vector3<f64> {
    Vector3::new(a[0].re(), a[1].re(), a[2].re())
}

/// A function of one variable at x0 with its first two derivatives; evaluated at x0 + dx
/// to first order (dx: a dual number with zero real part).
#[derive(Debug, Clone, Copy)]
struct Taylor {
    value: f64,
    slope: f64,
    curvature: f64,
}

impl Taylor {
    fn value<T: Num>(&self, dx: T) -> T {
        dx * self.slope + self.value
    }
    fn slope<T: Num>(&self, dx: T) -> T {
        dx * self.curvature + self.slope
    }
}

/// (p, p', p'') of sum(c[k] x^powers[k]) (one `powi` per term).
fn poly(powers: &[u32], coefs: &[f64], x: f64) -> [f64; 3] {
    powers
        .iter()
        .zip(coefs)
        .fold([0.0; 3], |[v, d, dd], (&p, &c)| {
            let pf = f64::from(p);
            match p {
                0 => [v + c, d, dd],
                1 => [v + c * x, d + c, dd],
                _ => {
                    let q = x.powi(p as i32 - 2);
                    [
                        v + c * q * x * x,
                        d + c * pf * q * x,
                        dd + c * pf * (pf - 1.0) * q,
                    ]
                }
            }
        })
}

/// A rational fit and its first two Mach derivatives (Eqs. 8.43-8.48), the derivatives
/// times `inside` (0 where the clamp of [`crate::aero::RationalAero`] holds Ma).
fn fit(f: &RationalFit, mach: f64, inside: f64) -> Taylor {
    let [n, dn, ddn] = poly(&f.num_powers, &f.num, mach);
    let [d, dd, ddd] = poly(&f.den_powers, &f.den, mach);
    let value = n / d;
    let slope = (dn * d - n * dd) / (d * d);
    Taylor {
        value,
        slope: slope * inside,
        curvature: (ddn - 2.0 * slope * dd - value * ddd) / d * inside,
    }
}

/// The coefficient model about one Mach number.
enum Coefficients {
    /// CA0, CA1, CA2, CN0, CN1, CN2 (Eqs. 3.7-3.8).
    Rational([Taylor; 6]),
    DragOnly(f64),
}

/// C_A, C_N, their Mach and alpha partials and (real) second alpha partials.
struct Coef<T> {
    ca: T,
    cn: T,
    ca_mach: T,
    cn_mach: T,
    ca_alpha: T,
    cn_alpha: T,
    ca_alpha2: f64,
    cn_alpha2: f64,
}

impl Coefficients {
    fn new(aero: &AeroModel, mach: f64) -> Self {
        match aero {
            AeroModel::Rational(r) => {
                let m = if mach.is_nan() {
                    mach
                } else {
                    mach.max(0.0).min(r.mach_clamp)
                };
                let inside = if (0.0..=r.mach_clamp).contains(&mach) {
                    1.0
                } else {
                    0.0
                };
                let fits = [&r.ca0, &r.ca1, &r.ca2, &r.cn0, &r.cn1, &r.cn2];
                Self::Rational(fits.map(|f| fit(f, m, inside)))
            }
            &AeroModel::DragOnly { cd } => Self::DragOnly(cd),
        }
    }

    /// As [`AeroModel::coefficients`], at Mach `mach` about the Mach number of `new`.
    fn eval<T: Num>(&self, mach: T, alpha: T) -> Coef<T> {
        match self {
            Self::Rational(f) => {
                let dm = mach - mach.re();
                let c = f.map(|t| t.value(dm));
                let s = f.map(|t| t.slope(dm));
                let quad = |c0: T, c1: T, c2: T| c0 + (c1 + c2 * alpha) * alpha;
                Coef {
                    ca: quad(c[0], c[1], c[2]),
                    cn: quad(c[3], c[4], c[5]),
                    ca_mach: quad(s[0], s[1], s[2]),
                    cn_mach: quad(s[3], s[4], s[5]),
                    ca_alpha: c[1] + c[2] * alpha * 2.0,
                    cn_alpha: c[4] + c[5] * alpha * 2.0,
                    ca_alpha2: 2.0 * f[2].value,
                    cn_alpha2: 2.0 * f[5].value,
                }
            }
            &Self::DragOnly(cd) => {
                let (sa, ca) = alpha.sin_cos();
                Coef {
                    ca: ca * cd,
                    cn: sa * cd,
                    ca_mach: T::zero(),
                    cn_mach: T::zero(),
                    ca_alpha: -sa * cd,
                    cn_alpha: ca * cd,
                    ca_alpha2: -ca.re() * cd,
                    cn_alpha2: -sa.re() * cd,
                }
            }
        }
    }
}

/// [`super::aero_terms::Local`] in the scalar T.
struct Local<T> {
    r: V3<T>,
    rn: T,
    vr: V3<T>,
    /// |V_r| (held at the pad) and V_r.V_r.
    speed: T,
    speed2: T,
    k: T,
    k_r: T,
    mach: T,
    mach_r: T,
    mach_per_speed: T,
    thrust: T,
    thrust_r: T,
    coefficients: Coefficients,
}

/// alpha, 1_n, 1_Vr of [`crate::frames::AeroGeometry`] in the scalar T.
struct Geometry<T> {
    alpha: T,
    un: V3<T>,
    uvr: V3<T>,
}

impl EndoModel {
    /// df/dy at (tau, y) (Eq. 5.2, the optimal body axis substituted; see the module docs).
    pub fn analytic_jacobian(&self, tau: f64, y: &Y) -> Jac {
        type D = DualSVec64<12>;
        let control = self.control(tau, y);
        let yd: [D; 12] = std::array::from_fn(|k| D::from_re(y[k]).derivative(k));
        let f = self.rhs_in(tau, &yd, &control);
        let mut j = Jac::zeros();
        for (i, fi) in f.into_iter().enumerate() {
            j.set_row(i, &fi.eps.unwrap_generic(Const::<12>, U1).transpose());
        }
        j
    }

    /// f(tau, y) in the scalar T at the optimal control `control` of y's real part.
    pub(crate) fn rhs_in<T: Num>(&self, tau: f64, y: &[T; 12], control: &Control) -> [T; 12] {
        let part = |k: usize| [y[k], y[k + 1], y[k + 2]];
        let (r, v, pr, pv) = (part(0), part(3), part(6), part(9));
        let l = self.local_in(tau, &r, &v);
        let ub = self.axis_in(control, &l, &pv);
        let geo = self.geometry_in(&ub, &l);
        let c = l.coefficients.eval(l.mach, geo.alpha);
        let kv2 = l.k * l.speed2;
        let (axial, normal) = (kv2 * c.ca, kv2 * c.cn);
        // V' (Eq. 3.2) and (dH/dr, dH/dV) (Eq. 3.25), as in `aero_terms::Forces`.
        let r3 = l.rn * l.rn * l.rn;
        let acc = [0, 1, 2].map(|i| -l.r[i] / r3 + ub[i] * (l.thrust - axial) + geo.un[i] * normal);
        let gravity_r = lin(
            &pv,
            -r3.recip(),
            &r,
            dot(&pv, &r) * 3.0 / (r3 * l.rn * l.rn),
        );
        let (pb, pn) = (dot(&pv, &ub), dot(&pv, &geo.un));
        let bracket = -pb * c.ca + pn * c.cn;
        let bracket_mach = -pb * c.ca_mach + pn * c.cn_mach;
        let bracket_alpha = -pb * c.ca_alpha + pn * c.cn_alpha;
        let sp = l.speed;
        let g = if sp.re() <= PAD_SPEED_THRESHOLD {
            [T::zero(); 3]
        } else {
            let (sa, ca) = geo.alpha.sin_cos();
            let t = lin(&ub, sa, &geo.un, ca);
            let radial = sp * bracket * 2.0 + l.speed2 * l.mach_per_speed * bracket_mach;
            let mut g = lin(&geo.uvr, radial, &t, -sp * bracket_alpha);
            if sa.re().abs() >= ALPHA_ZERO_RAD {
                let uy = cross(&ub, &geo.un);
                let lateral = -sp * c.cn * dot(&pv, &uy) / sa;
                g = lin(&g, T::one(), &uy, lateral);
            }
            scale(&g, l.k)
        };
        let aero_h = l.k_r * l.speed2 * bracket + l.k * l.speed2 * bracket_mach * l.mach_r;
        let radial_h = (pb * l.thrust_r + aero_h) / l.rn;
        let og = cross(&lift(&self.omega), &g);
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
    fn local_in<T: Num>(&self, tau: f64, r: &V3<T>, v: &V3<T>) -> Local<T> {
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
        let vr = lin(v, T::one(), &cross(&lift(&self.omega), r), -T::one());
        let speed2 = dot(&vr, &vr);
        let speed = if speed2.re().sqrt() <= PAD_SPEED_THRESHOLD {
            T::from(speed2.re().sqrt())
        } else {
            speed2.sqrt()
        };
        let a = sound.value(dh);
        let mach_per_speed = a.recip() * self.scales.speed_mps;
        let mach = speed * mach_per_speed;
        Local {
            r: *r,
            rn,

            vr,
            speed,
            speed2,
            k: rho.value(dh) * (self.aero_scale * r0 * area_per_2m),
            k_r: rho.slope(dh) * (self.aero_scale * r0 * r0 * area_per_2m),
            mach,
            mach_r: -mach * sound.slope(dh) * r0 / a,
            mach_per_speed,
            thrust: (delta.value(dh) + throttle * engine.vacuum_thrust_n) / weight_n,
            thrust_r: delta.slope(dh) * (r0 / weight_n),
            coefficients: Coefficients::new(&self.aero, mach.re()),
        }
    }

    /// The optimal 1_b of `control` as a function of y (module docs).
    fn axis_in<T: Num>(&self, control: &Control, l: &Local<T>, pv: &V3<T>) -> V3<T> {
        let moving = l.speed.re() > PAD_SPEED_THRESHOLD;
        match control.case {
            ControlCase::Pad | ControlCase::Antiparallel => unit(pv),
            ControlCase::NoPrimer if moving => unit(&l.vr),
            ControlCase::NoPrimer => unit(&l.r),
            // Heads-up only (that frame is differenced, not here): hold the axis.
            ControlCase::Unconverged | ControlCase::VerticalRise => lift(&control.body_axis),
            ControlCase::Stationary | ControlCase::BracketEnd => {
                let e = unit(&l.vr);
                let upv = unit(pv);
                let along = dot(&upv, &e);
                let perp = lin(&upv, T::one(), &e, -along);
                let perp_n = norm(&perp);
                let phi_re = perp_n.re().atan2(along.re());
                let c = cross(&lift(&self.y_g), &e);
                let u = (norm(&c).re() > 1e-12).then(|| unit(&c));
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
                        let (dh, d2h) = self.dh_in(l, phi, s, b);
                        if d2h != 0.0 && d2h.is_finite() {
                            T::from(b) - (dh - dh.re()) / d2h
                        } else {
                            T::from(b)
                        }
                    }
                    _ if b == -BRACKET_MARGIN_RAD => T::from(b),
                    _ if phi_re + BRACKET_MARGIN_RAD <= PI => phi + BRACKET_MARGIN_RAD,
                    _ => T::from(PI),
                };
                let (sb, cb) = beta.sin_cos();
                lin(&e, cb, &w, sb)
            }
        }
    }

    /// (h'(beta)/P in T, h''(beta)/P real) at the real beta, as [`super::control::Plane::dh`].
    fn dh_in<T: Num>(&self, l: &Local<T>, phi: T, s: f64, beta: f64) -> (T, f64) {
        let c = l.coefficients.eval(l.mach, T::from(s * beta));
        let kv2 = l.k * l.speed2;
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

    /// alpha, 1_n and 1_Vr of the unit body axis `ub` ([`crate::frames::aero_geometry`]).
    fn geometry_in<T: Num>(&self, ub: &V3<T>, l: &Local<T>) -> Geometry<T> {
        let up_normal = |uvr: &V3<T>| {
            let c = cross(&lift(&self.y_g), uvr);
            if norm(&c).re() > 1e-12 {
                return unit(&c);
            }
            let part = lin(ub, T::one(), uvr, -dot(ub, uvr));
            if norm(&part).re() > 1e-12 {
                return unit(&part);
            }
            lift(&aero_geometry(&re(ub), &re(&l.vr), &self.y_g).up)
        };
        if l.speed.re() <= PAD_SPEED_THRESHOLD {
            let up = up_normal(ub);
            return Geometry {
                alpha: T::zero(),
                un: up,
                uvr: *ub,
            };
        }
        let uvr = scale(&l.vr, l.speed.recip());
        let up = up_normal(&uvr);
        let w = cross(&uvr, &up);
        let (b_v, b_u, b_w) = (dot(ub, &uvr), dot(ub, &up), dot(ub, &w));
        let sign = if b_u.re() >= 0.0 { 1.0 } else { -1.0 };
        let s = (b_u * b_u + b_w * b_w).sqrt();
        let (alpha, un) = if s.re() < ALPHA_ZERO_RAD {
            let flip = if b_v.re() >= 0.0 { 1.0 } else { -1.0 };
            let alpha = T::from(sign * s.re().atan2(b_v.re()));
            (alpha, scale(&up, T::from(flip)))
        } else {
            let d = scale(&lin(&up, b_u, &w, b_w), s.recip());
            (s.atan2(b_v) * sign, lin(&d, b_v * sign, &uvr, -s * sign))
        };
        Geometry { alpha, un, uvr }
    }
}
