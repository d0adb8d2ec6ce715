//! Reference frames of Sec. 3.3: launch azimuth (Eqs. 3.9-3.10), ECI -> guidance frame
//! (Eq. 3.17), body -> guidance frame and Euler angles (Eqs. 3.18-3.22), and the
//! aerodynamic geometry (Eqs. 3.11-3.16; heads-up by default, zero sideslip on request) in
//! [`aero`].
//!
//! Frames (Sec. 3.3.1-3.3.2; docs/model.md, "Frames, launch site and angles"):
//! - ECI: X_I through the Greenwich meridian at lift-off, Z_I to the north pole.
//! - Guidance frame: X_G the local vertical at the launch site, Z_G downrange along the
//!   launch azimuth, Y_G completing the right-handed triad. For an orbit launched along the
//!   azimuth of Eq. 3.9, Y_G = -h/|h| (opposite to the orbital angular momentum).
//!
//! The launch azimuth is measured at the site from local north towards east.

mod aero;
pub mod earth_orientation;
pub mod epoch;
mod nutation80;
pub mod standard;

pub use aero::{
    aero_geometry, aero_geometry_with, any_unit_normal, heads_up_normal, side_force_coefficient,
    AeroFrame, AeroGeometry, ALPHA_ZERO_RAD, CROSS_RANGE_AXIS_SIN, PAD_SPEED_THRESHOLD,
};

use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

/// Errors of the frame computations.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum FrameError {
    /// Eqs. 3.9-3.10 need |cos i / cos lat| <= 1: from this latitude no launch azimuth
    /// reaches the requested inclination.
    #[error(
        "no launch azimuth from geocentric latitude {latitude_deg} deg reaches inclination \
         {inclination_deg} deg: |cos i / cos lat| = {ratio} > 1 (need inclination >= |latitude| \
         and <= 180 deg - |latitude|)"
    )]
    UnreachableInclination {
        inclination_deg: f64,
        latitude_deg: f64,
        ratio: f64,
    },
}

/// Launch azimuth (rad, from north towards east) that puts a due-in-plane launch from
/// geocentric latitude `latitude_rad` into an orbit of inclination `inclination_rad`.
///
/// - Ascending pass (the vehicle heads north of east/west, `descending = false`),
///   Eq. 3.9: `A_z = asin(cos i / cos lat)`, in [-pi/2, pi/2].
/// - Descending pass (`descending = true`): `A_z = pi - asin(cos i / cos lat)`, in
///   [pi/2, 3 pi/2]. Eq. 3.10 as printed reads `pi/2 + asin(cos i / cos lat)`, which does not
///   reach inclination i unless the azimuth is 45 deg; the mirror image of Eq. 3.9 about the
///   east-west line, `pi - asin(..) = pi/2 + acos(..)`, is the one that does (see the test
///   `azimuth_reaches_inclination`), so that is what is implemented.
///
/// Both give a horizontal velocity whose orbit normal `r x v` has z-component
/// `cos(lat) sin(A_z) = cos i`, i.e. inclination i (Sec. 3.3.2). Inertial azimuth: Earth
/// rotation is not accounted for here.
pub fn launch_azimuth_rad(
    inclination_rad: f64,
    latitude_rad: f64,
    descending: bool,
) -> Result<f64, FrameError> {
    let ratio = inclination_rad.cos() / latitude_rad.cos();
    // Also rejects NaN (non-finite angles) and a pole (ratio infinite).
    if ratio.is_nan() || ratio.abs() > 1.0 {
        return Err(FrameError::UnreachableInclination {
            inclination_deg: inclination_rad.to_degrees(),
            latitude_deg: latitude_rad.to_degrees(),
            ratio: ratio.abs(),
        });
    }
    let ascending = ratio.asin();
    Ok(if descending {
        std::f64::consts::PI - ascending
    } else {
        ascending
    })
}

/// Eq. 3.17: the transformation ECI -> guidance frame, `x_G = T_EG x_I`.
///
/// Rows are the guidance axes in ECI: X_G the local vertical (radial) at the site, Y_G, and
/// Z_G downrange along the azimuth. `longitude_rad` is the site's ECI longitude at lift-off
/// (east positive; equal to the geographic longitude since X_I passes through Greenwich at
/// t = 0). The dissertation calls the latitude "geodetic" below Eq. 3.17 but "geocentric"
/// in Eq. 3.9; on the project's spherical Earth the local vertical is radial, so
/// `latitude_rad` is the geocentric latitude.
pub fn t_eg(longitude_rad: f64, latitude_rad: f64, azimuth_rad: f64) -> Matrix3<f64> {
    let (st, ct) = longitude_rad.sin_cos();
    let (sp, cp) = latitude_rad.sin_cos();
    let (sa, ca) = azimuth_rad.sin_cos();
    Matrix3::new(
        ct * cp,
        st * cp,
        sp,
        -st * ca + ct * sp * sa,
        ct * ca + st * sp * sa,
        -cp * sa,
        -st * sa - ct * sp * ca,
        ct * sa - st * sp * ca,
        cp * ca,
    )
}

/// Eq. 3.18: body -> guidance frame, `x_G = T_BG x_B`, for the pitch-yaw-roll sequence.
///
/// Equals `R_y(pitch) R_z(yaw) R_x(roll)` with the right-handed elementary rotations
/// `R_y(t) = [[c,0,s],[0,1,0],[-s,0,c]]`, `R_z(t) = [[c,-s,0],[s,c,0],[0,0,1]]`,
/// `R_x(t) = [[1,0,0],[0,c,-s],[0,s,c]]`. Its columns are 1_b, 1_y, 1_z in the guidance
/// frame (Eqs. 3.19-3.21).
pub fn t_bg(pitch_rad: f64, yaw_rad: f64, roll_rad: f64) -> Matrix3<f64> {
    let (st, ct) = pitch_rad.sin_cos();
    let (ss, cs) = yaw_rad.sin_cos();
    let (sf, cf) = roll_rad.sin_cos();
    Matrix3::new(
        ct * cs,
        st * sf - ct * ss * cf,
        st * cf + ct * ss * sf,
        ss,
        cs * cf,
        -cs * sf,
        -st * cs,
        ct * sf + st * ss * cf,
        ct * cf - st * ss * sf,
    )
}

/// Eq. 3.22: (pitch, yaw, roll) in rad of a body -> guidance matrix (inverse of [`t_bg`]).
///
/// The arctangents of Eq. 3.22 are taken as `atan2` with the quadrants fixed by
/// `cos(yaw) >= 0`:
/// - yaw   = atan2(T[1][0], sqrt(T[0][0]^2 + T[2][0]^2)) in [-pi/2, pi/2],
/// - pitch = atan2(-T[2][0], T[0][0]) in (-pi, pi] (Eq. 3.22 first line, 1_b = column 0),
/// - roll  = atan2(-T[1][2], T[1][1]) in (-pi, pi] (Eq. 3.22 third line: (1_z)_y/(1_y)_y).
///
/// At the gimbal lock (1_b along +-Y_G, cos(yaw) = 0) only pitch +- roll is defined; then
/// roll = 0 and pitch = atan2(T[0][2], T[2][2]), which reproduces the matrix.
pub fn euler_angles(t_bg: &Matrix3<f64>) -> (f64, f64, f64) {
    let horizontal = t_bg[(0, 0)].hypot(t_bg[(2, 0)]);
    let yaw = t_bg[(1, 0)].atan2(horizontal);
    // Below this, 1_b is within ~1e-12 rad of +-Y_G and pitch/roll of Eq. 3.22 are
    // dominated by rounding; use the gimbal-lock branch.
    if horizontal < 1e-12 {
        let pitch = t_bg[(0, 2)].atan2(t_bg[(2, 2)]);
        return (pitch, yaw, 0.0);
    }
    let pitch = (-t_bg[(2, 0)]).atan2(t_bg[(0, 0)]);
    let roll = (-t_bg[(1, 2)]).atan2(t_bg[(1, 1)]);
    (pitch, yaw, roll)
}

/// Eq. 3.19 inverted: (pitch, yaw) in rad of a body axis 1_b given in the guidance frame.
///
/// pitch = atan2(-b_z, b_x) in (-pi, pi], yaw = atan2(b_y, sqrt(b_x^2 + b_z^2)) in
/// [-pi/2, pi/2]. The vector need not be normalised. Along +-Y_G the pitch is undefined
/// and returned as 0; the zero vector gives (0, 0).
pub fn pitch_yaw_from_body_axis(ub_g: &Vector3<f64>) -> (f64, f64) {
    let pitch = (-ub_g.z).atan2(ub_g.x);
    let yaw = ub_g.y.atan2(ub_g.x.hypot(ub_g.z));
    (pitch, yaw)
}

#[cfg(test)]
mod tests;
