//! The scalar the Jacobian's model is written in (f64 or a dual number), 3-vectors in it,
//! and the aerodynamic coefficients about one Mach number with their analytic Mach
//! curvatures (from the fits' polynomials, Eqs. 8.43-8.48).

pub(crate) use super::dual::Num;
use crate::model::aero::{AeroModel, RationalFit};
use nalgebra::Vector3;

pub(super) type V3<T> = [T; 3];

pub(super) fn lift<T: Num>(a: &Vector3<f64>) -> V3<T> {
    [T::from(a.x), T::from(a.y), T::from(a.z)]
}
pub(super) fn dot<T: Num>(a: &V3<T>, b: &V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
/// a.b for a real a (its components times b's: no products with zero derivatives).
pub(super) fn dot_re<T: Num>(a: &Vector3<f64>, b: &V3<T>) -> T {
    b[0] * a.x + b[1] * a.y + b[2] * a.z
}
pub(super) fn cross<T: Num>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
/// a x b for a real a ([`cross`] of the lifted a, the same values).
pub(super) fn cross_re<T: Num>(a: &Vector3<f64>, b: &V3<T>) -> V3<T> {
    [
        b[2] * a.y - b[1] * a.z,
        b[0] * a.z - b[2] * a.x,
        b[1] * a.x - b[0] * a.y,
    ]
}
pub(super) fn sub<T: Num>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    [0, 1, 2].map(|i| a[i] - b[i])
}
/// a + b kb ([`lin`] with ka = 1).
pub(super) fn plus<T: Num>(a: &V3<T>, b: &V3<T>, kb: T) -> V3<T> {
    [0, 1, 2].map(|i| a[i] + b[i] * kb)
}
pub(super) fn lin<T: Num>(a: &V3<T>, ka: T, b: &V3<T>, kb: T) -> V3<T> {
    [0, 1, 2].map(|i| a[i] * ka + b[i] * kb)
}
pub(super) fn scale<T: Num>(a: &V3<T>, k: T) -> V3<T> {
    a.map(|x| x * k)
}
pub(super) fn norm<T: Num>(a: &V3<T>) -> T {
    dot(a, a).sqrt()
}
pub(super) fn unit<T: Num>(a: &V3<T>) -> V3<T> {
    scale(a, norm(a).recip())
}
pub(super) fn re<T: Num>(a: &V3<T>) -> Vector3<f64> {
    Vector3::new(a[0].re(), a[1].re(), a[2].re())
}
/// The dual part alone (zero real part).
pub(super) fn eps<T: Num>(x: T) -> T {
    x - x.re()
}

/// A function of one variable at x0 with its first two derivatives; evaluated at x0 + dx
/// to first order (dx: a dual number with zero real part).
#[derive(Debug, Clone, Copy)]
pub(super) struct Taylor {
    pub value: f64,
    pub slope: f64,
    pub curvature: f64,
}

impl Taylor {
    pub fn value<T: Num>(&self, dx: T) -> T {
        dx * self.slope + self.value
    }
    pub fn slope<T: Num>(&self, dx: T) -> T {
        dx * self.curvature + self.slope
    }
}

/// (p, p', p'') of sum(c[k] x^powers[k]); `pow(k)` = x^k (bitwise `x.powi(k)`: the
/// fits' shared power table).
fn poly(powers: &[u32], coefs: &[f64], x: f64, pow: &impl Fn(u32) -> f64) -> [f64; 3] {
    powers
        .iter()
        .zip(coefs)
        .fold([0.0; 3], |[v, d, dd], (&p, &c)| {
            let pf = f64::from(p);
            match p {
                0 => [v + c, d, dd],
                1 => [v + c * x, d + c, dd],
                _ => {
                    let q = pow(p - 2);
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
/// times `inside` (0 where the clamp of [`crate::model::aero::RationalAero`] holds Ma).
fn fit(f: &RationalFit, mach: f64, inside: f64, pow: &impl Fn(u32) -> f64) -> Taylor {
    let [n, dn, ddn] = poly(&f.num_powers, &f.num, mach, pow);
    let [d, dd, ddd] = poly(&f.den_powers, &f.den, mach, pow);
    let value = n / d;
    let slope = (dn * d - n * dd) / (d * d);
    Taylor {
        value,
        slope: slope * inside,
        curvature: (ddn - 2.0 * slope * dd - value * ddd) / d * inside,
    }
}

/// The coefficient model about one Mach number.
pub(super) enum Coefficients {
    /// CA0, CA1, CA2, CN0, CN1, CN2 (Eqs. 3.7-3.8).
    Rational([Taylor; 6]),
    DragOnly(f64),
    /// C_D(Ma) of a drag table (its spline's value, slope and curvature).
    DragTable(Taylor),
}

/// C_A, C_N, their Mach and alpha partials and (real) second alpha partials.
pub(super) struct Coef<T> {
    pub ca: T,
    pub cn: T,
    pub ca_mach: T,
    pub cn_mach: T,
    pub ca_alpha: T,
    pub cn_alpha: T,
    pub ca_alpha2: f64,
    pub cn_alpha2: f64,
}

impl Coefficients {
    pub fn new(aero: &AeroModel, mach: f64) -> Self {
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
                let table = r.power_table(m);
                let pow = |k: u32| table.pow(k);
                Self::Rational(fits.map(|f| fit(f, m, inside, &pow)))
            }
            AeroModel::Table(t) => {
                // The splines' (value, slope, curvature); slopes 0 outside the grid.
                let inside = if t.inside(mach) { 1.0 } else { 0.0 };
                Self::Rational(t.taylor_at(mach).map(|(value, slope, curvature)| Taylor {
                    value,
                    slope: slope * inside,
                    curvature: curvature * inside,
                }))
            }
            &AeroModel::DragOnly { cd } => Self::DragOnly(cd),
            AeroModel::DragTable(t) => {
                let (value, slope, curvature) = t.taylor_at(mach);
                let inside = if t.inside(mach) { 1.0 } else { 0.0 };
                Self::DragTable(Taylor {
                    value,
                    slope: slope * inside,
                    curvature: curvature * inside,
                })
            }
        }
    }

    /// The side-force slope C_N,alpha(Ma, 0) and its Mach slope at Mach `mach` (about the
    /// Mach number of `new`): CN1 and CN1' (Eq. 3.8; [`Coefficients::eval`] at alpha = 0).
    pub fn normal_slope_at_zero_alpha<T: Num>(&self, mach: T) -> (T, T) {
        match self {
            Self::Rational(f) => {
                let dm = eps(mach);
                (f[4].value(dm), f[4].slope(dm))
            }
            &Self::DragOnly(cd) => (T::from(cd), T::zero()),
            Self::DragTable(t) => {
                let dm = eps(mach);
                (t.value(dm), t.slope(dm))
            }
        }
    }

    /// As [`AeroModel::coefficients`], at Mach `mach` about the Mach number of `new`.
    #[inline]
    pub fn eval<T: Num>(&self, mach: T, alpha: T) -> Coef<T> {
        match self {
            Self::Rational(f) => {
                let dm = eps(mach);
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
            Self::DragTable(t) => {
                let dm = eps(mach);
                let (cd, cd_mach) = (t.value(dm), t.slope(dm));
                let (sa, ca) = alpha.sin_cos();
                Coef {
                    ca: ca * cd,
                    cn: sa * cd,
                    ca_mach: ca * cd_mach,
                    cn_mach: sa * cd_mach,
                    ca_alpha: -sa * cd,
                    cn_alpha: ca * cd,
                    ca_alpha2: -ca.re() * t.value,
                    cn_alpha2: -sa.re() * t.value,
                }
            }
        }
    }
}
