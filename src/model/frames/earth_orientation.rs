//! Earth orientation: the rotations between the Earth-fixed frame and the inertial frames
//! other tools use (EME2000 = the mean equator and equinox of J2000.0, FK5 realisation;
//! GCRF), after the IAU 1976/1980 ("FK5") reduction as in the IERS Conventions 1996 and
//! Vallado, *Fundamentals of Astrodynamics and Applications*, Sec. 3.7:
//!
//! ```text
//! r_J2000 = P^T N^T R3(-GAST) W^T r_ITRF          r_GCRF = B^T r_J2000
//! ```
//!
//! - W, polar motion: [`polar_motion`]; the trajectory export takes it as the identity (no
//!   polar motion: the model's Earth-fixed frame is the pseudo-Earth-fixed frame PEF of the
//!   day; |x_p|, |y_p| < 0.5 arcsec, up to 15 m at the surface).
//! - GAST = GMST (IAU 1982, from UT1) + the equation of the equinoxes (IAU 1994, with its
//!   two complementary terms): [`gmst_iau82_rad`], [`equation_of_equinoxes_iau94_rad`].
//! - N, nutation IAU 1980 truncated to its 63 terms of at least 0.0003 arcsec
//!   ([`nutation_iau80_rad`]); within 2 milliarcseconds (mas) of the full 106-term series
//!   from 1970 to 2050.
//! - P, precession IAU 1976 (Lieske's zeta, z, theta): [`precession_iau76`].
//! - B, the frame bias GCRF -> J2000 (IERS Conventions 2003, Ch. 5:
//!   xi_0 = -16.617 mas, eta_0 = -6.8192 mas, d alpha_0 = -14.6 mas): [`frame_bias`].
//!
//! Accuracy (`tests/frames_erfa.rs` against ERFA's values in `tests/data/frames_erfa.csv`,
//! written by `tests/val_frames.py`, 11 epochs 1995-2049): the chain reproduces ERFA's
//! IAU 1976/1980 chain within 0.7 mas (2 cm at 7000 km; the series truncation bounds it
//! by 2 mas); the IAU 1976/1980 model itself departs from the IAU 2006/2000A GCRS by its
//! celestial pole offsets, which are not applied: 12-61 mas at the test epochs (0.4-2 m at
//! 7000 km; ~1 m in 2026). The largest error of an exported state is usually UT1: the
//! export uses UT1 = UTC + `ut1_minus_utc_s` of the mission (0 by default; |UT1 - UTC| <
//! 0.9 s, which is up to 400 m along the equator when it is left at 0).
//!
//! Rotations are coordinate (frame) rotations: `rot3(a)` turns the axes by `a` about Z,
//! so a fixed vector's coordinates turn by `-a`.

use super::nutation80::TERMS;
use nalgebra::{Matrix3, Vector3};

/// Arcseconds to radians.
pub const ARCSEC_RAD: f64 = std::f64::consts::PI / (180.0 * 3600.0);
/// Days in a Julian century.
pub const DAYS_PER_JULIAN_CENTURY: f64 = 36525.0;

/// Coordinate rotation about X by `a` (rad).
pub fn rot1(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// Coordinate rotation about Y by `a` (rad).
pub fn rot2(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

/// Coordinate rotation about Z by `a` (rad).
pub fn rot3(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// The time arguments of the reduction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeArgs {
    /// TT in Julian centuries from J2000.0 (2000-01-01 12:00 TT); TDB is taken as TT (they
    /// differ by < 2 ms, far below what precession and nutation resolve).
    pub tt_centuries: f64,
    /// UT1 in days from 2000-01-01 12:00 UT1.
    pub ut1_days: f64,
}

/// Precession IAU 1976 (Lieske et al. 1977): the matrix P with r_MOD = P r_J2000,
/// P = R3(-z) R2(theta) R3(-zeta).
pub fn precession_iau76(t: f64) -> Matrix3<f64> {
    let zeta = (2306.2181 + (0.30188 + 0.017998 * t) * t) * t * ARCSEC_RAD;
    let z = (2306.2181 + (1.09468 + 0.018203 * t) * t) * t * ARCSEC_RAD;
    let theta = (2004.3109 - (0.42665 + 0.041833 * t) * t) * t * ARCSEC_RAD;
    rot3(-z) * rot2(theta) * rot3(-zeta)
}

/// Mean obliquity of the ecliptic, IAU 1980 (rad).
pub fn mean_obliquity_iau80_rad(t: f64) -> f64 {
    (84381.448 + (-46.8150 + (-0.00059 + 0.001813 * t) * t) * t) * ARCSEC_RAD
}

/// The Delaunay arguments D, M, M', F, Omega (rad) of the IAU 1980 series (Meeus,
/// *Astronomical Algorithms*, Ch. 22).
fn fundamental_arguments_rad(t: f64) -> [f64; 5] {
    let t2 = t * t;
    let t3 = t2 * t;
    [
        297.85036 + 445267.111480 * t - 0.0019142 * t2 + t3 / 189474.0,
        357.52772 + 35999.050340 * t - 0.0001603 * t2 - t3 / 300000.0,
        134.96298 + 477198.867398 * t + 0.0086972 * t2 + t3 / 56250.0,
        93.27191 + 483202.017538 * t - 0.0036825 * t2 + t3 / 327270.0,
        125.04452 - 1934.136261 * t + 0.0020708 * t2 + t3 / 450000.0,
    ]
    .map(|deg: f64| deg.rem_euclid(360.0).to_radians())
}

/// Nutation in longitude and obliquity (Delta psi, Delta epsilon), rad: the IAU 1980
/// series of [`super::nutation80`].
pub fn nutation_iau80_rad(t: f64) -> (f64, f64) {
    let a = fundamental_arguments_rad(t);
    let (mut dpsi, mut deps) = (0.0, 0.0);
    // Smallest terms first, for the rounding.
    for term in TERMS.iter().rev() {
        let arg: f64 = term
            .args
            .iter()
            .zip(a.iter())
            .map(|(&k, &x)| f64::from(k) * x)
            .sum();
        let (s, c) = arg.sin_cos();
        dpsi += (term.s0 + term.s1 * t) * s;
        deps += (term.c0 + term.c1 * t) * c;
    }
    (dpsi * 1e-4 * ARCSEC_RAD, deps * 1e-4 * ARCSEC_RAD)
}

/// The nutation matrix N with r_TOD = N r_MOD: R1(-eps) R3(-dpsi) R1(eps_bar).
pub fn nutation_matrix(eps_bar: f64, dpsi: f64, deps: f64) -> Matrix3<f64> {
    rot1(-(eps_bar + deps)) * rot3(-dpsi) * rot1(eps_bar)
}

/// Greenwich mean sidereal time, IAU 1982 (Aoki et al.), rad in [0, 2 pi).
pub fn gmst_iau82_rad(ut1_days: f64) -> f64 {
    let tu = ut1_days / DAYS_PER_JULIAN_CENTURY;
    // 876600 h x 3600 s Tu = 86400 s x ut1_days: keep only its fraction of a day.
    let seconds = 67310.54841
        + 86400.0 * ut1_days.rem_euclid(1.0)
        + (8640184.812866 + (0.093104 - 6.2e-6 * tu) * tu) * tu;
    (seconds.rem_euclid(86400.0) / 86400.0) * std::f64::consts::TAU
}

/// Equation of the equinoxes, IAU 1994: dpsi cos(eps) + 0.00264" sin(Omega) +
/// 0.000063" sin(2 Omega) (rad).
pub fn equation_of_equinoxes_iau94_rad(t: f64, dpsi: f64, eps: f64) -> f64 {
    let om = fundamental_arguments_rad(t)[4];
    dpsi * eps.cos() + (0.00264 * om.sin() + 0.000063 * (2.0 * om).sin()) * ARCSEC_RAD
}

/// Polar motion W with r_ITRF = W r_PEF, W = R1(-y_p) R2(-x_p) (rad; s' neglected).
pub fn polar_motion(xp: f64, yp: f64) -> Matrix3<f64> {
    rot1(-yp) * rot2(-xp)
}

/// Frame bias B with r_J2000 = B r_GCRF: R1(-eta_0) R2(xi_0) R3(d alpha_0).
pub fn frame_bias() -> Matrix3<f64> {
    let xi0 = -0.0166170 * ARCSEC_RAD;
    let eta0 = -0.0068192 * ARCSEC_RAD;
    let da0 = -0.01460 * ARCSEC_RAD;
    rot1(-eta0) * rot2(xi0) * rot3(da0)
}

/// The rotation M with r_J2000 = M r_PEF (precession, nutation, GAST; no polar motion).
pub fn pef_to_j2000(args: TimeArgs) -> Matrix3<f64> {
    let t = args.tt_centuries;
    let eps_bar = mean_obliquity_iau80_rad(t);
    let (dpsi, deps) = nutation_iau80_rad(t);
    let gast =
        gmst_iau82_rad(args.ut1_days) + equation_of_equinoxes_iau94_rad(t, dpsi, eps_bar + deps);
    let p = precession_iau76(t);
    let n = nutation_matrix(eps_bar, dpsi, deps);
    p.transpose() * n.transpose() * rot3(-gast)
}

/// An Earth-fixed state (r, v relative to the rotating frame) in an inertial frame whose
/// rotation from the Earth-fixed one is `m`: r_I = m r, v_I = m (v + omega x r), omega
/// along the Earth-fixed Z (rad/s). The change of `m` by precession and nutation during a
/// flight (< 1e-11 rad/s) is neglected.
pub fn earth_fixed_to_inertial(
    m: &Matrix3<f64>,
    omega_rad_s: f64,
    r: &Vector3<f64>,
    v: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let w = Vector3::new(0.0, 0.0, omega_rad_s);
    (m * r, m * (v + w.cross(r)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64, what: &str) {
        assert!(
            (a - b).norm() < tol,
            "{what}: {a:?} vs {b:?} (|d| = {:e})",
            (a - b).norm()
        );
    }

    #[test]
    fn rotations_are_coordinate_rotations() {
        // Turning the axes by +90 deg about Z puts the old X axis at -Y.
        let x = Vector3::x();
        assert_close(
            &(rot3(std::f64::consts::FRAC_PI_2) * x),
            &-Vector3::y(),
            1e-15,
            "rot3",
        );
        assert_close(
            &(rot1(std::f64::consts::FRAC_PI_2) * Vector3::y()),
            &-Vector3::z(),
            1e-15,
            "rot1",
        );
        assert_close(
            &(rot2(std::f64::consts::FRAC_PI_2) * Vector3::z()),
            &-Vector3::x(),
            1e-15,
            "rot2",
        );
    }

    #[test]
    fn precession_vanishes_at_j2000_and_grows_by_50_arcsec_a_year() {
        assert!((precession_iau76(0.0) - Matrix3::identity()).norm() < 1e-15);
        // General precession in longitude ~5029"/century: the equinox moves by ~50.3" in a year.
        let p = precession_iau76(0.01);
        let angle = ((p.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos() / ARCSEC_RAD;
        assert!((angle - 50.3).abs() < 0.3, "{angle}");
    }

    #[test]
    fn nutation_principal_term() {
        // At J2000.0, Omega = 125.04 deg: dpsi is dominated by -17.2" sin(Omega) = -14.1"
        // (Meeus Ex. 22.a, 1987 April 10: dpsi = -3.788", deps = +9.443").
        let jd = 2446895.5;
        let t = (jd - 2451545.0) / DAYS_PER_JULIAN_CENTURY;
        let (dpsi, deps) = nutation_iau80_rad(t);
        assert!(
            (dpsi / ARCSEC_RAD - -3.788).abs() < 0.002,
            "{}",
            dpsi / ARCSEC_RAD
        );
        assert!(
            (deps / ARCSEC_RAD - 9.443).abs() < 0.002,
            "{}",
            deps / ARCSEC_RAD
        );
        // Meeus Ex. 22.a: mean obliquity 23 deg 26' 27.407".
        let eps0 = mean_obliquity_iau80_rad(t) / ARCSEC_RAD;
        assert!(
            (eps0 - (23.0 * 3600.0 + 26.0 * 60.0 + 27.407)).abs() < 0.001,
            "{eps0}"
        );
    }

    #[test]
    fn gmst_meeus_example_12a() {
        // Meeus Ex. 12.a: 1987 April 10, 0h UT: GMST = 13h 10m 46.3668s.
        let d = 2446895.5 - 2451545.0;
        let gmst_s = gmst_iau82_rad(d) / std::f64::consts::TAU * 86400.0;
        let want = 13.0 * 3600.0 + 10.0 * 60.0 + 46.3668;
        assert!((gmst_s - want).abs() < 1e-3, "{gmst_s} vs {want}");
    }

    /// Vallado, Fundamentals of Astrodynamics and Applications (4th ed.), Example 3-15:
    /// 2004 April 6, 07:51:28.386009 UTC (TT = UTC + 64.184 s), UT1 - UTC = -0.4399619 s,
    /// x_p = -0.140682", y_p = 0.333309", LOD = 1.5563 ms.
    #[test]
    fn vallado_example_3_15() {
        let utc_days = (2453101.5 - 2451545.0) + (7.0 * 3600.0 + 51.0 * 60.0 + 28.386009) / 86400.0;
        let args = TimeArgs {
            tt_centuries: (utc_days + 64.184 / 86400.0) / DAYS_PER_JULIAN_CENTURY,
            ut1_days: utc_days - 0.4399619 / 86400.0,
        };
        let w = polar_motion(-0.140682 * ARCSEC_RAD, 0.333309 * ARCSEC_RAD);
        let r_itrf = Vector3::new(-1033.4793830, 7901.2952754, 6380.3565958);
        let v_itrf = Vector3::new(-3.225636520, -2.872451450, 5.531924446);
        let omega = 7.292115146706979e-5 * (1.0 - 0.0015563 / 86400.0);
        let m = pef_to_j2000(args);
        let (r_pef, v_pef) = (w.transpose() * r_itrf, w.transpose() * v_itrf);
        let (r_j2000, v_j2000) = earth_fixed_to_inertial(&m, omega, &r_pef, &v_pef);
        // The example's IAU-76/FK5 J2000 result without the EOP nutation corrections
        // (r = 5102.5096, 6123.0115, 6378.1363 km; ERFA's pmat76/nut80/gmst82/eqeq94 give
        // 5102.509607, 6123.011515, 6378.136300): the 63-term series is within 2 mas, 0.1 m.
        assert_close(
            &r_j2000,
            &Vector3::new(5102.509607, 6123.011515, 6378.136300),
            1e-4,
            "r_J2000 (km)",
        );
        // The example's GCRF (IAU 2006/2000A, CIO based): r = 5102.508958, 6123.011401,
        // 6378.136928 km, v = -4.743220157, 0.790536497, 5.533755727 km/s. The FK5 chain
        // with the frame bias differs from it by the IAU 1980 model's celestial pole
        // offsets (the example's EOP give dpsi = -52.195 mas, deps = -3.875 mas at this
        // date): 0.73 m here; asserted within 1 m and 1 mm/s.
        let b = frame_bias();
        let (r_gcrf, v_gcrf) = (b.transpose() * r_j2000, b.transpose() * v_j2000);
        assert_close(
            &r_gcrf,
            &Vector3::new(5102.508958, 6123.011401, 6378.136928),
            1e-3,
            "r_GCRF (km)",
        );
        assert_close(
            &v_gcrf,
            &Vector3::new(-4.743220157, 0.790536497, 5.533755727),
            1e-6,
            "v_GCRF (km/s)",
        );
    }

    #[test]
    fn frame_bias_is_23_mas() {
        let b = frame_bias();
        let angle = ((b.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos() / ARCSEC_RAD;
        assert!((angle - 0.0233).abs() < 0.001, "{angle}");
        assert!((b * b.transpose() - Matrix3::identity()).norm() < 1e-15);
    }
}
