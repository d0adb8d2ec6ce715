//! Angle of attack and the body-normal direction 1_n (Eqs. 3.11-3.16), in two conventions
//! ([`AeroFrame`]). Y_G is the fixed guidance axis of Eq. 3.17, expressed in the same frame
//! as the other vectors; 1_Vr = V_r/|V_r|; u = unit(Y_G x 1_Vr) is the up-normal of the
//! relative velocity (docs/model.md, "Aerodynamics"), reported by both conventions.
//!
//! # Decision: the heads-up convention is the default
//!
//! The vehicle keeps one roll orientation, heads up in the launch plane (docs/model.md);
//! the dissertation defines alpha and 1_n by the zero-sideslip construction below
//! (Sec. 3.3.3), which keeps 1_n "upwards" (Eq. 3.15). Out of the launch plane that
//! construction is discontinuous (the vehicle would have to roll through 180 deg in no
//! time), and with C_N(0) != 0 and the even and odd terms of Eqs. 3.7-3.8 the
//! aerodynamic force jumps: Newton on the atmospheric boundary-value problem stalls and
//! the truth integrator chatters on the switching surface. The default is therefore the
//! smooth reading of "one roll orientation":
//!
//! ## [`AeroFrame::HeadsUp`] (default): fixed roll
//!
//! - 1_n = unit(Y_G x 1_b): the body's up axis at a fixed roll. It is -1_z of Eq. 3.18 at
//!   roll 0 (1_n = -1_z as below Eq. 3.12), a function of 1_b alone.
//! - alpha = atan2(-1_Vr.1_n, 1_Vr.1_b), in [-pi, pi]: the angle of attack in the pitch
//!   plane (1_b, 1_n); C_A(Ma, alpha) and C_N(Ma, alpha) of Eqs. 3.7-3.8 act along -1_b and
//!   1_n. q and Mach use the whole |V_r|.
//! - Sideslip beta = asin(1_Vr.1_y) with the body y axis 1_y = 1_b x 1_n (= the part of Y_G
//!   normal to 1_b, normalised). It produces the side force C_Y = -C_N,alpha(Ma, 0) beta
//!   along 1_y ([`side_force_coefficient`]): the linear part of the normal-force curve,
//!   which an axisymmetric body has in yaw as in pitch. Appendix B has no sideslip data;
//!   without any side force the optimal-control model is ill-posed: a yaw out of the pitch
//!   plane would cost no aerodynamic force and raise the pitch-plane alpha, so the
//!   Hamiltonian would have no maximum near the plane of p_V and V_r (measured on the
//!   optimal planar ascent of Mission 4: the in-plane optimum is a saddle, and the maximum
//!   over the sphere is at 1_b = +-Y_G).
//! - With 1_b and V_r both in the launch plane (normal to Y_G) beta = 0 and this is exactly
//!   the zero-sideslip alpha and 1_n. With only 1_b in it, 1_n agrees but alpha is the pitch-plane
//!   angle (|alpha| <= acos(1_b.1_Vr)).
//! - Degenerate cases (documented choices): |V_r| <= [`PAD_SPEED_THRESHOLD`]: alpha = 0,
//!   1_Vr := 1_b. 1_b within 1e-12 rad of +-Y_G (a body axis pointing cross-range,
//!   unreachable in an ascent): 1_n := the unit part of -1_Vr normal to 1_b (zero
//!   sideslip, alpha = acos(1_b.1_Vr) >= 0), or any unit normal to 1_b if V_r is along
//!   1_b too. V_r along the body y axis (1_Vr.1_b = 1_Vr.1_n = 0): alpha = atan2(0, 0) = 0,
//!   beta = +-pi/2.
//!
//! ## [`AeroFrame::ZeroSideslip`]: Eqs. 3.11-3.16 as written
//!
//! With w = 1_Vr x u (cross-range), write 1_b = b_v 1_Vr + b_u u + b_w w and
//! s = sqrt(b_u^2 + b_w^2) = sin|alpha|.
//!
//! - No sideslip by construction: beta = 0, no side force; 1_y = 1_b x 1_n (Eq. 3.16 up
//!   to sign).
//! - |alpha| = atan2(s, b_v) = acos(1_b . 1_Vr) (Eq. 3.14), alpha takes the sign of
//!   b_u = 1_b . u (b_u = 0 counts as positive), so alpha is in [-pi, pi].
//! - 1_n is Eq. 3.13 for alpha > 0 and Eq. 3.15 for alpha < 0, i.e. the unit normal to 1_b
//!   in the plane of 1_b and V_r: 1_n = sign(b_u) (b_v d - s 1_Vr), d = (b_u u + b_w w)/s
//!   the direction of the part of 1_b normal to V_r. For |alpha| < 90 deg it lies on the side
//!   of u (1_n . u >= 0), "upwards" as Eq. 3.15 asks; beyond 90 deg (never flown)
//!   Eqs. 3.13/3.15 are followed as written.
//! - In the launch plane (b_w = 0) this is 1_n = cos(alpha) u - sin(alpha) 1_Vr: smooth
//!   through alpha = 0 where 1_n = u (Eq. 3.16). Out of that plane the definition itself is
//!   not smooth: when 1_b passes through V_r off the (1_Vr, u) plane the limit of 1_n is
//!   +-d (it depends on the direction of approach), and where b_u changes sign with
//!   b_w != 0 alpha jumps from +|alpha| to -|alpha| and 1_n flips.
//! - Degenerate cases (documented choices): 1_b parallel to V_r (s below
//!   [`ALPHA_ZERO_RAD`]): 1_n = u, the in-plane limit (antiparallel: 1_n = -u, the same
//!   limit); alpha keeps its formula, so it stays continuous (|alpha| < 1e-10 there).
//!   |V_r| <= [`PAD_SPEED_THRESHOLD`] (on the pad): 1_Vr := 1_b, so alpha = 0,
//!   u = unit(Y_G x 1_b) and 1_n = u. The aerodynamic force vanishes there (q ~ V_r^2),
//!   so the choice only fixes the coefficients' arguments. 1_Vr parallel to Y_G (u
//!   undefined, a purely cross-range relative velocity): u := the unit part of 1_b normal
//!   to 1_Vr (then alpha >= 0), or any unit normal to 1_Vr if 1_b is parallel to 1_Vr as
//!   well.
//! - Conditioning: the part of 1_b normal to V_r is O(alpha), so rounding of order 1e-16
//!   in the inputs moves 1_n out of the launch plane by about 1e-16/|alpha| rad (1e-8 rad at
//!   alpha = 1e-8). That is a property of the definition, not of the arithmetic used here.

use nalgebra::Vector3;
use serde::Serialize;

/// Relative speed (in the caller's velocity unit) at or below which V_r is treated as zero
/// (on the pad). 1e-9 is 1 nm/s in SI and 7.9e-6 m/s in the units of Sec. 3.2; either way
/// the dynamic pressure there is below 1e-10 Pa.
pub const PAD_SPEED_THRESHOLD: f64 = 1e-9;

/// sin|alpha| below which 1_b is taken as parallel to V_r: below it the direction of the
/// normal part of 1_b is dominated by rounding (1e-16 / 1e-10 = 1e-6 rad of noise at most),
/// while taking 1_n = u moves it by at most 1e-10 rad in the launch plane.
pub const ALPHA_ZERO_RAD: f64 = 1e-10;

/// |Y_G x 1_b| below which 1_b counts as parallel to Y_G (heads-up fallback, module docs).
pub const CROSS_RANGE_AXIS_SIN: f64 = 1e-12;

/// How alpha, 1_n and the sideslip are defined (module docs). Mission key
/// `model.aero_frame`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AeroFrame {
    /// Fixed roll: 1_n = unit(Y_G x 1_b), alpha in the pitch plane, the side force of the
    /// sideslip; smooth everywhere except at the unreachable 1_b = +-Y_G. The default.
    #[default]
    HeadsUp,
    /// The dissertation's construction as written (Eqs. 3.13-3.16 with the sign of 1_b.u);
    /// discontinuous where 1_b crosses V_r out of the launch plane.
    ZeroSideslip,
}

/// Angle of attack and force directions (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroGeometry {
    /// Signed angle of attack (rad), in [-pi, pi].
    pub alpha_rad: f64,
    /// Body-normal unit vector 1_n (direction of the normal force N).
    pub un: Vector3<f64>,
    /// Unit relative velocity 1_Vr (1_b on the pad).
    pub uvr: Vector3<f64>,
    /// Up-normal u = unit(Y_G x 1_Vr) (both conventions).
    pub up: Vector3<f64>,
    /// Body y axis 1_y = 1_b x 1_n (direction of the side force).
    pub uy: Vector3<f64>,
    /// Sideslip beta = asin(1_Vr.1_y) (rad), in [-pi/2, pi/2]; 0 with zero sideslip and on
    /// the pad.
    pub sideslip_rad: f64,
}

/// Side-force coefficient of the heads-up convention (module docs): C_Y = -C_N,alpha(Ma, 0)
/// beta, from the normal-force slope at zero angle of attack `cn_alpha_at_zero`; the force
/// is q S_ref C_Y along 1_y. Zero with zero sideslip.
pub fn side_force_coefficient(cn_alpha_at_zero: f64, sideslip_rad: f64) -> f64 {
    -cn_alpha_at_zero * sideslip_rad
}

/// [`aero_geometry_with`] in the default convention, [`AeroFrame::HeadsUp`].
pub fn aero_geometry(ub: &Vector3<f64>, vrel: &Vector3<f64>, y_g: &Vector3<f64>) -> AeroGeometry {
    aero_geometry_with(AeroFrame::HeadsUp, ub, vrel, y_g)
}

/// Angle of attack, 1_n, 1_Vr and u for body axis `ub`, relative velocity `vrel` and
/// guidance axis `y_g`, all in one frame, in convention `frame` (Eqs. 3.13-3.16,
/// docs/model.md, module docs). `ub` and `y_g` are normalised here and must be non-zero.
pub fn aero_geometry_with(
    frame: AeroFrame,
    ub: &Vector3<f64>,
    vrel: &Vector3<f64>,
    y_g: &Vector3<f64>,
) -> AeroGeometry {
    match frame {
        AeroFrame::HeadsUp => heads_up(ub, vrel, y_g),
        AeroFrame::ZeroSideslip => zero_sideslip(ub, vrel, y_g),
    }
}

/// 1_n = unit(Y_G x 1_b) with the fallback of the module docs (1_b along Y_G).
pub fn heads_up_normal(ub: &Vector3<f64>, vrel: &Vector3<f64>, y_g: &Vector3<f64>) -> Vector3<f64> {
    let b = ub.normalize();
    let c = y_g.normalize().cross(&b);
    let n = c.norm();
    if n > CROSS_RANGE_AXIS_SIN {
        return c / n;
    }
    let back = b * vrel.dot(&b) - vrel;
    let m = back.norm();
    if m > PAD_SPEED_THRESHOLD {
        return back / m;
    }
    any_unit_normal(&b)
}

fn heads_up(ub: &Vector3<f64>, vrel: &Vector3<f64>, y_g: &Vector3<f64>) -> AeroGeometry {
    let b = ub.normalize();
    let un = heads_up_normal(&b, vrel, y_g);
    let speed = vrel.norm();
    if speed.is_nan() || speed <= PAD_SPEED_THRESHOLD {
        return AeroGeometry {
            alpha_rad: 0.0,
            un,
            uvr: b,
            up: up_normal(y_g, &b, &b),
            uy: b.cross(&un),
            sideslip_rad: 0.0,
        };
    }
    let uvr = vrel / speed;
    let uy = b.cross(&un);
    AeroGeometry {
        alpha_rad: (-uvr.dot(&un)).atan2(uvr.dot(&b)),
        un,
        uvr,
        up: up_normal(y_g, &uvr, &b),
        uy,
        sideslip_rad: uvr.dot(&uy).clamp(-1.0, 1.0).asin(),
    }
}

fn zero_sideslip(ub: &Vector3<f64>, vrel: &Vector3<f64>, y_g: &Vector3<f64>) -> AeroGeometry {
    let b = ub.normalize();
    let speed = vrel.norm();
    if speed.is_nan() || speed <= PAD_SPEED_THRESHOLD {
        let up = up_normal(y_g, &b, &b);
        return AeroGeometry {
            alpha_rad: 0.0,
            un: up,
            uvr: b,
            up,
            uy: b.cross(&up),
            sideslip_rad: 0.0,
        };
    }
    let uvr = vrel / speed;
    let up = up_normal(y_g, &uvr, &b);
    let w = uvr.cross(&up);
    let (b_v, b_u, b_w) = (b.dot(&uvr), b.dot(&up), b.dot(&w));
    let s = b_u.hypot(b_w);
    let sign = if b_u >= 0.0 { 1.0 } else { -1.0 };
    let alpha_rad = sign * s.atan2(b_v);
    let un = if s < ALPHA_ZERO_RAD {
        if b_v >= 0.0 {
            up
        } else {
            -up
        }
    } else {
        let d = (b_u * up + b_w * w) / s;
        sign * (b_v * d - s * uvr)
    };
    AeroGeometry {
        alpha_rad,
        un,
        uvr,
        up,
        uy: b.cross(&un),
        sideslip_rad: 0.0,
    }
}

/// u = unit(Y_G x 1_Vr) with the fallbacks of the module docs.
fn up_normal(y_g: &Vector3<f64>, uvr: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    let y = y_g.normalize();
    let c = y.cross(uvr);
    let n = c.norm();
    if n > 1e-12 {
        return c / n;
    }
    let normal_part = b - b.dot(uvr) * uvr;
    let m = normal_part.norm();
    if m > 1e-12 {
        return normal_part / m;
    }
    any_unit_normal(uvr)
}

/// A unit vector normal to the unit vector `v` (crossed with the axis it is least along).
pub fn any_unit_normal(v: &Vector3<f64>) -> Vector3<f64> {
    let a = v.abs();
    let axis = if a.x <= a.y && a.x <= a.z {
        Vector3::x()
    } else if a.y <= a.z {
        Vector3::y()
    } else {
        Vector3::z()
    };
    v.cross(&axis).normalize()
}

#[cfg(test)]
mod tests;
