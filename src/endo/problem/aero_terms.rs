//! The forces of Eq. 3.2 and their state derivatives at one state and body axis, in the
//! nondimensional units of Sec. 3.2 (accelerations in g0).
//!
//! With K = R0 rho(r) S_ref / (2 m(tau)) (dimensionless) and v = |V_r|,
//! A = K v^2 C_A(Ma, alpha), N = K v^2 C_N(Ma, alpha) (Eqs. 3.3-3.4), Ma = v * V_unit / a(r),
//! T = (eta T_vac + DeltaT(h)) / (m g0) (Eq. 3.5), V_r = V - omega_E x r (Eq. 3.6; no wind
//! in the planner). alpha and 1_n in either convention of [`crate::model::frames`] ("aero").

use crate::model::aero::{AeroCoefficients, AeroModel};
use crate::model::frames::{
    aero_geometry_with, side_force_coefficient, AeroFrame, AeroGeometry, ALPHA_ZERO_RAD,
    PAD_SPEED_THRESHOLD,
};
use nalgebra::Vector3;

/// What depends on (tau, r, V) but not on the body axis.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Local {
    pub r: Vector3<f64>,
    pub rn: f64,
    pub v: Vector3<f64>,
    /// V_r = V - omega x r.
    pub vr: Vector3<f64>,
    /// |V_r|.
    pub speed: f64,
    pub altitude_m: f64,
    /// K = R0 rho S / (2 m).
    pub k: f64,
    /// dK/dr at fixed tau (per unit R0).
    pub k_r: f64,
    pub mach: f64,
    /// dMa/dr at fixed V_r (per unit R0).
    pub mach_r: f64,
    /// Ma / v (Mach number per unit relative speed).
    pub mach_per_speed: f64,
    /// Thrust acceleration T (g0) and dT/dr (Eq. 3.5, back pressure).
    pub thrust: f64,
    pub thrust_r: f64,
    pub throttle: f64,
    pub mass_kg: f64,
    pub q_pa: f64,
    /// Heads-up: C_N,alpha(Ma, 0) and d/dMa of it (the side-force slope); 0 otherwise.
    pub cn_alpha0: f64,
    pub cn_alpha0_mach: f64,
    /// The rational fits at this Mach number (none for other models).
    pub fits: Option<MachFits>,
}

/// The six fits of a rational model (Eqs. 3.7-3.8, 8.43-8.48) at one Mach number: (value,
/// Mach slope) of CA0, CA1, CA2 and CN0, CN1, CN2, evaluated once per state so that the
/// coefficients at any alpha are two quadratics. Bitwise the same as
/// [`crate::model::aero::RationalAero::coefficients`] (same clamp, same arithmetic).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MachFits {
    pub ca: [(f64, f64); 3],
    pub cn: [(f64, f64); 3],
}

impl MachFits {
    /// The fits of `aero` at `mach` (clamped to [0, `mach_clamp`], slopes 0 outside it,
    /// as [`crate::model::aero::RationalAero::coefficients`]); none for a model without fits.
    pub fn new(aero: &AeroModel, mach: f64) -> Option<Self> {
        let [ca, cn] = match aero {
            AeroModel::Rational(r) => r.fits_at(mach),
            AeroModel::Table(t) => t.fits_at(mach),
            AeroModel::DragOnly { .. } | AeroModel::DragTable(_) => return None,
        };
        Some(Self { ca, cn })
    }

    /// The coefficients at angle of attack `alpha_rad`.
    pub fn coefficients(&self, alpha_rad: f64) -> AeroCoefficients {
        AeroCoefficients::from_fits(&[self.ca, self.cn], alpha_rad)
    }
}

/// The aerodynamic part of the model at one body axis.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Forces {
    pub frame: AeroFrame,
    pub ub: Vector3<f64>,
    pub geo: AeroGeometry,
    pub c: AeroCoefficients,
    /// A and N (g0).
    pub axial: f64,
    pub normal: f64,
    /// Heads-up: C_N,alpha(Ma, 0) and its Mach slope, and the side force
    /// Y = K v^2 C_Y (g0) along 1_y (C_Y = -C_N,alpha(Ma, 0) beta); all 0 with zero sideslip.
    pub cn_alpha0: f64,
    pub cn_alpha0_mach: f64,
    pub side: f64,
}

impl Forces {
    /// 1_b normalised, alpha and 1_n in convention `frame`, the coefficients and A, N.
    pub fn new(
        local: &Local,
        ub: &Vector3<f64>,
        y_g: &Vector3<f64>,
        aero: &AeroModel,
        frame: AeroFrame,
    ) -> Self {
        let ub = ub.normalize();
        let geo = aero_geometry_with(frame, &ub, &local.vr, y_g);
        let c = match &local.fits {
            Some(f) => f.coefficients(geo.alpha_rad),
            None => aero.coefficients(local.mach, geo.alpha_rad),
        };
        let kv2 = local.k * local.speed * local.speed;
        let (cn_alpha0, cn_alpha0_mach) = match frame {
            AeroFrame::HeadsUp => (local.cn_alpha0, local.cn_alpha0_mach),
            AeroFrame::ZeroSideslip => (0.0, 0.0),
        };
        Self {
            frame,
            ub,
            geo,
            c,
            axial: kv2 * c.ca,
            normal: kv2 * c.cn,
            cn_alpha0,
            cn_alpha0_mach,
            side: kv2 * side_force_coefficient(cn_alpha0, geo.sideslip_rad),
        }
    }

    /// V' of Eq. 3.2: -r/r^3 + (T - A) 1_b + N 1_n (+ Y 1_y, heads-up).
    pub fn acceleration(&self, local: &Local) -> Vector3<f64> {
        let r3 = local.rn * local.rn * local.rn;
        -local.r / r3
            + self.ub * (local.thrust - self.axial)
            + self.geo.un * self.normal
            + self.geo.uy * self.side
    }

    /// The part of Eq. 3.24 that depends on x and p: p_r.V + p_V.V' (the constraint term
    /// vanishes for the unit 1_b; the mass term -m' is added by the caller).
    pub fn hamiltonian(&self, local: &Local, pr: &Vector3<f64>, pv: &Vector3<f64>) -> f64 {
        pr.dot(&local.v) + pv.dot(&self.acceleration(local))
    }

    /// (dH/dr, dH/dV) at fixed 1_b (Eq. 3.25; see the module docs of `model` for the
    /// derivation). `omega` is the nondimensional Earth rotation vector.
    pub fn hamiltonian_gradient(
        &self,
        local: &Local,
        pr: &Vector3<f64>,
        pv: &Vector3<f64>,
        omega: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let (r, rn) = (&local.r, local.rn);
        let r3 = rn * rn * rn;
        let gravity_r = -pv / r3 + r * (3.0 * pv.dot(r) / (r3 * rn * rn));
        let (pb, pn, py) = (pv.dot(&self.ub), pv.dot(&self.geo.un), pv.dot(&self.geo.uy));
        let c = &self.c;
        let v = local.speed;
        let beta = self.geo.sideslip_rad;
        // Phi_a = K v^2 (-pb C_A + pn C_N + py C_Y): the aerodynamic part of p_V.V'
        // (C_Y = -C_N,alpha(Ma, 0) beta, heads-up only).
        let bracket = -pb * c.ca + pn * c.cn - py * self.cn_alpha0 * beta;
        let bracket_mach = -pb * c.ca_mach + pn * c.cn_mach - py * self.cn_alpha0_mach * beta;
        let bracket_alpha = -pb * c.ca_alpha + pn * c.cn_alpha;
        let g = if v <= PAD_SPEED_THRESHOLD {
            Vector3::zeros()
        } else if self.frame == AeroFrame::HeadsUp {
            // 1_n = unit(Y_G x 1_b) does not depend on V_r; alpha = atan2(c, a) with
            // a = V_r.1_b, c = -V_r.1_n: d alpha / d V_r = -(a 1_n + c 1_b) / (a^2 + c^2).
            // a = c = 0 (V_r along the body y axis, never flown): taken as 0.
            let (a, cc) = (local.vr.dot(&self.ub), -local.vr.dot(&self.geo.un));
            let rho2 = a * a + cc * cc;
            let d_alpha = if rho2 > PAD_SPEED_THRESHOLD * PAD_SPEED_THRESHOLD {
                -(self.geo.un * a + self.ub * cc) / rho2
            } else {
                Vector3::zeros()
            };
            // beta = asin(V_r.1_y / v): d beta / d V_r = (1_y - sin(beta) 1_Vr) / (v cos(beta)).
            let cb = beta.cos();
            let d_beta = if cb > ALPHA_ZERO_RAD {
                (self.geo.uy - self.geo.uvr * beta.sin()) / (v * cb)
            } else {
                Vector3::zeros()
            };
            let radial = 2.0 * v * bracket + v * v * local.mach_per_speed * bracket_mach;
            let angles = d_alpha * bracket_alpha - d_beta * (py * self.cn_alpha0);
            (self.geo.uvr * radial + angles * (v * v)) * local.k
        } else {
            let e = self.geo.uvr;
            let (sa, ca) = self.geo.alpha_rad.sin_cos();
            // d alpha / d V_r = -(sin a 1_b + cos a 1_n) / v.
            let t = self.ub * sa + self.geo.un * ca;
            // d 1_n / d V_r = -1_y 1_y^T / (v sin a); its limit at alpha = 0 out of the
            // plane of 1_b and V_r is undefined, taken as 0 there.
            let lateral = if sa.abs() < ALPHA_ZERO_RAD {
                Vector3::zeros()
            } else {
                let uy = self.ub.cross(&self.geo.un);
                uy * (-v * c.cn * pv.dot(&uy) / sa)
            };
            let radial = 2.0 * v * bracket + v * v * local.mach_per_speed * bracket_mach;
            (e * radial - t * (v * bracket_alpha) + lateral) * local.k
        };
        let v2 = v * v;
        let aero_h = local.k_r * v2 * bracket + local.k * v2 * bracket_mach * local.mach_r;
        let dh_dr = gravity_r + (r / rn) * (pb * local.thrust_r + aero_h) + omega.cross(&g);
        let dh_dv = pr + g;
        (dh_dr, dh_dv)
    }
}

/// C_A and C_N with their first and second alpha derivatives at one Mach number, as
/// functions of alpha alone (the optimal-axis search varies alpha at fixed Mach).
#[derive(Debug, Clone, Copy)]
pub(crate) enum AlphaSlice<'a> {
    /// Eqs. 3.7-3.8: C = c0 + c1 alpha + c2 alpha^2 with (c0, c1, c2) for C_A and C_N;
    /// exact for the rational model (same arithmetic as `aero`).
    Quadratic { ca: [f64; 3], cn: [f64; 3] },
    /// Any other model, evaluated through `AeroModel::coefficients`.
    Model { aero: &'a AeroModel, mach: f64 },
}

/// (C, dC/dalpha, d2C/dalpha2) for C_A and C_N.
pub(crate) type SliceValue = ([f64; 3], [f64; 3]);

impl<'a> AlphaSlice<'a> {
    /// The slice of the model at `local`'s Mach number, from its fits where it has them
    /// (the same values as [`AlphaSlice::new`]).
    pub fn at(aero: &'a AeroModel, local: &Local) -> Self {
        match &local.fits {
            Some(f) => {
                let c = |q: &[(f64, f64); 3]| [q[0].0, q[1].0, q[2].0];
                Self::Quadratic {
                    ca: c(&f.ca),
                    cn: c(&f.cn),
                }
            }
            None => Self::new(aero, local.mach),
        }
    }

    pub fn new(aero: &'a AeroModel, mach: f64) -> Self {
        match aero {
            AeroModel::Rational(_) | AeroModel::Table(_) => {
                let c = aero.coefficients(mach, 0.0);
                Self::Quadratic {
                    ca: [c.ca, c.ca_alpha, 0.5 * c.ca_alpha2],
                    cn: [c.cn, c.cn_alpha, 0.5 * c.cn_alpha2],
                }
            }
            _ => Self::Model { aero, mach },
        }
    }

    pub fn eval(&self, alpha: f64) -> SliceValue {
        match *self {
            Self::Quadratic { ca, cn } => {
                let q = |c: [f64; 3]| {
                    [
                        c[0] + (c[1] + c[2] * alpha) * alpha,
                        c[1] + 2.0 * c[2] * alpha,
                        2.0 * c[2],
                    ]
                };
                (q(ca), q(cn))
            }
            Self::Model { aero, mach } => {
                let c = aero.coefficients(mach, alpha);
                (
                    [c.ca, c.ca_alpha, c.ca_alpha2],
                    [c.cn, c.cn_alpha, c.cn_alpha2],
                )
            }
        }
    }
}
