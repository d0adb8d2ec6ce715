//! Classical orbital elements <-> position and velocity (two-body, gravitational parameter
//! mu), and the flight-path angle, for the targets of Sec. 4.2.4.
//!
//! Any consistent units work (SI, or the units of Sec. 3.2 with mu = 1); the field names
//! give the SI units.
//!
//! Conventions:
//! - inclination in [0, pi]; longitude of the ascending node (raan) in (-pi, pi], measured
//!   in ECI from X_I (the missions use Omega = -104 deg); argument of perigee and true
//!   anomaly in [0, 2 pi).
//! - Equatorial orbits (sin i < [`EQUATORIAL_SIN_INCLINATION`]): raan = 0, the node line is
//!   X_I, so the argument of perigee is the longitude of perigee measured from X_I in the
//!   direction of motion.
//! - Circular orbits (e < [`CIRCULAR_ECCENTRICITY`]): arg_perigee = 0, the true anomaly is
//!   measured from the ascending node (the argument of latitude; from X_I, the true
//!   longitude, if also equatorial). The eccentricity keeps its computed value.
//! - Hyperbolic orbits have a < 0 and e > 1; parabolic orbits (a infinite) are outside
//!   what [`to_rv`] accepts. Rectilinear states (r parallel to v) have no orbit plane and
//!   give NaN angles.

use nalgebra::Vector3;
use std::f64::consts::{PI, TAU};

/// Eccentricity below which an orbit is treated as circular (angle conventions only).
/// Rounding leaves e ~ 1e-15 for an exactly circular state, and near e = 1e-11 the
/// perigee direction is only known to ~1e-5 rad, so the two conventions meet there.
pub const CIRCULAR_ECCENTRICITY: f64 = 1e-11;

/// sin(inclination) below which an orbit is treated as equatorial (raan = 0).
pub const EQUATORIAL_SIN_INCLINATION: f64 = 1e-11;

/// Classical orbital elements (conventions in the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elements {
    pub semi_major_axis_m: f64,
    pub eccentricity: f64,
    pub inclination_rad: f64,
    /// Longitude of the ascending node in ECI, (-pi, pi].
    pub raan_rad: f64,
    pub arg_perigee_rad: f64,
    pub true_anomaly_rad: f64,
}

/// Elements of the state (r, v) about a body of gravitational parameter `mu_m3_s2`.
pub fn from_rv(r_m: &Vector3<f64>, v_mps: &Vector3<f64>, mu_m3_s2: f64) -> Elements {
    let mu = mu_m3_s2;
    let r = r_m.norm();
    let h = r_m.cross(v_mps);
    let h_hat = h.normalize();
    let node = Vector3::new(-h.y, h.x, 0.0);
    let sin_i = node.norm() / h.norm();
    let inclination_rad = sin_i.atan2(h_hat.z);
    let (raan_rad, node_hat) = if sin_i < EQUATORIAL_SIN_INCLINATION {
        (0.0, Vector3::x())
    } else {
        let raan = node.y.atan2(node.x);
        (if raan <= -PI { PI } else { raan }, node / node.norm())
    };
    let e_vec = ((v_mps.norm_squared() - mu / r) * r_m - r_m.dot(v_mps) * v_mps) / mu;
    let eccentricity = e_vec.norm();
    let (arg_perigee_rad, true_anomaly_rad) = if eccentricity < CIRCULAR_ECCENTRICITY {
        (0.0, angle_about(&h_hat, &node_hat, r_m))
    } else {
        (
            angle_about(&h_hat, &node_hat, &e_vec),
            angle_about(&h_hat, &e_vec, r_m),
        )
    };
    Elements {
        semi_major_axis_m: 1.0 / (2.0 / r - v_mps.norm_squared() / mu),
        eccentricity,
        inclination_rad,
        raan_rad,
        arg_perigee_rad,
        true_anomaly_rad,
    }
}

/// Position and velocity of `el` about a body of gravitational parameter `mu_m3_s2`
/// (perifocal state rotated by R_z(raan) R_x(i) R_z(arg_perigee)). Needs a finite
/// semi-major axis with a (1 - e^2) > 0.
pub fn to_rv(el: &Elements, mu_m3_s2: f64) -> (Vector3<f64>, Vector3<f64>) {
    let e = el.eccentricity;
    let p = el.semi_major_axis_m * (1.0 - e * e);
    let (sn, cn) = el.true_anomaly_rad.sin_cos();
    let (so, co) = el.raan_rad.sin_cos();
    let (sw, cw) = el.arg_perigee_rad.sin_cos();
    let (si, ci) = el.inclination_rad.sin_cos();
    // Perifocal axes: P towards perigee, Q 90 deg ahead in the direction of motion.
    let pv = Vector3::new(co * cw - so * sw * ci, so * cw + co * sw * ci, sw * si);
    let qv = Vector3::new(-co * sw - so * cw * ci, -so * sw + co * cw * ci, cw * si);
    let r = p / (1.0 + e * cn);
    let vs = (mu_m3_s2 / p).sqrt();
    (r * (cn * pv + sn * qv), vs * (-sn * pv + (e + cn) * qv))
}

/// Flight-path angle (rad): the angle of v above the local horizontal (the plane normal
/// to r), in [-pi/2, pi/2]; zero at perigee and apogee (Eq. 4.24).
pub fn flight_path_angle_rad(r: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
    r.dot(v).atan2(r.cross(v).norm())
}

/// Angle in [0, 2 pi) from `a` to `b`, positive about the unit axis `axis` (both in the
/// plane normal to `axis`).
fn angle_about(axis: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let x = axis.dot(&a.cross(b)).atan2(a.dot(b)).rem_euclid(TAU);
    // rem_euclid of a tiny negative angle rounds to exactly 2 pi.
    if x >= TAU {
        0.0
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MU: f64 = 3.986004418e14;
    const R0: f64 = 6_378_137.0;

    /// Difference of two angles, wrapped to [-pi, pi).
    fn dang(a: f64, b: f64) -> f64 {
        (a - b + PI).rem_euclid(TAU) - PI
    }

    fn assert_rv_close(a: &(Vector3<f64>, Vector3<f64>), b: &(Vector3<f64>, Vector3<f64>)) {
        let er = (a.0 - b.0).norm() / b.0.norm();
        let ev = (a.1 - b.1).norm() / b.1.norm();
        assert!(
            er < 1e-13 && ev < 1e-13,
            "rel errors r {er:e} v {ev:e}: {a:?} vs {b:?}"
        );
    }

    #[test]
    fn round_trip_grid() {
        let mut n = 0;
        for a in [R0 + 185.2e3, 7.0e6, 4.2164e7] {
            for e in [0.0, 1e-6, 0.005, 0.1, 0.7] {
                for i_deg in [0.0, 28.5, 51.6, 90.0, 120.0, 180.0] {
                    for raan_deg in [-104.0, 0.0, 45.0, 170.0] {
                        for w_deg in [0.0, 30.0, 200.0] {
                            for nu_deg in [0.0, 10.0, 135.0, 300.0] {
                                let el = Elements {
                                    semi_major_axis_m: a,
                                    eccentricity: e,
                                    inclination_rad: f64::to_radians(i_deg),
                                    raan_rad: f64::to_radians(raan_deg),
                                    arg_perigee_rad: f64::to_radians(w_deg),
                                    true_anomaly_rad: f64::to_radians(nu_deg),
                                };
                                check_round_trip(&el);
                                n += 1;
                            }
                        }
                    }
                }
            }
        }
        assert_eq!(n, 4320);
    }

    fn check_round_trip(el: &Elements) {
        let rv = to_rv(el, MU);
        let back = from_rv(&rv.0, &rv.1, MU);
        assert_rv_close(&to_rv(&back, MU), &rv);
        assert!((back.semi_major_axis_m / el.semi_major_axis_m - 1.0).abs() < 1e-13);
        assert!(
            (back.eccentricity - el.eccentricity).abs() < 1e-13,
            "{el:?} -> {back:?}"
        );
        assert!((back.inclination_rad - el.inclination_rad).abs() < 1e-13);
        assert!(back.raan_rad > -PI && back.raan_rad <= PI);
        for x in [back.arg_perigee_rad, back.true_anomaly_rad] {
            assert!((0.0..TAU).contains(&x));
        }
        let equatorial = el.inclination_rad.sin() < 1e-9;
        let circular = el.eccentricity < CIRCULAR_ECCENTRICITY;
        // Angle of r from the node line (argument of latitude) is always defined.
        let u = |x: &Elements| x.arg_perigee_rad + x.true_anomaly_rad;
        if !equatorial {
            assert!(
                dang(back.raan_rad, el.raan_rad).abs() < 1e-12,
                "{el:?} -> {back:?}"
            );
            assert!(dang(u(&back), u(el)).abs() < 1e-12, "{el:?} -> {back:?}");
        } else {
            assert_eq!(back.raan_rad, 0.0);
        }
        if circular {
            assert_eq!(back.arg_perigee_rad, 0.0);
        } else if !equatorial {
            // The perigee direction of an orbit with e = 1e-6 is known to ~1e-16/e rad.
            let tol = 1e-13 / el.eccentricity.min(1e-2);
            assert!(dang(back.arg_perigee_rad, el.arg_perigee_rad).abs() < tol);
            assert!(dang(back.true_anomaly_rad, el.true_anomaly_rad).abs() < tol);
        }
    }

    /// Circular and equatorial conventions of the module docs.
    #[test]
    fn circular_and_equatorial_conventions() {
        let r = 7.0e6;
        let vc = (MU / r).sqrt();
        // Circular equatorial prograde at 30 deg true longitude.
        let t = 30f64.to_radians();
        let el = from_rv(
            &(r * Vector3::new(t.cos(), t.sin(), 0.0)),
            &(vc * Vector3::new(-t.sin(), t.cos(), 0.0)),
            MU,
        );
        assert!(el.eccentricity < 1e-15 && el.inclination_rad.abs() < 1e-15);
        assert_eq!((el.raan_rad, el.arg_perigee_rad), (0.0, 0.0));
        assert!((el.true_anomaly_rad - t).abs() < 1e-15);
        // Circular, inclined 51.6 deg, node at -104 deg, 40 deg past the node.
        let el = Elements {
            semi_major_axis_m: r,
            eccentricity: 0.0,
            inclination_rad: 51.6f64.to_radians(),
            raan_rad: (-104f64).to_radians(),
            arg_perigee_rad: 0.0,
            true_anomaly_rad: 40f64.to_radians(),
        };
        let (rr, vv) = to_rv(&el, MU);
        let back = from_rv(&rr, &vv, MU);
        assert!(
            (back.raan_rad.to_degrees() + 104.0).abs() < 1e-12,
            "{back:?}"
        );
        assert_eq!(back.arg_perigee_rad, 0.0);
        assert!((back.true_anomaly_rad.to_degrees() - 40.0).abs() < 1e-12);
        // Equatorial elliptic: the perigee longitude raan + arg_perigee, from X_I, comes
        // back as the argument of perigee (prograde); retrograde measures it with the motion.
        let el = Elements {
            inclination_rad: 0.0,
            eccentricity: 0.1,
            arg_perigee_rad: 1.0,
            ..el
        };
        let (rr, vv) = to_rv(&el, MU);
        let back = from_rv(&rr, &vv, MU);
        assert_eq!(back.raan_rad, 0.0);
        assert!(
            dang(back.arg_perigee_rad, el.raan_rad + 1.0).abs() < 1e-13,
            "{back:?}"
        );
        let el = Elements {
            inclination_rad: PI,
            ..el
        };
        let (rr, vv) = to_rv(&el, MU);
        let back = from_rv(&rr, &vv, MU);
        assert_eq!(back.raan_rad, 0.0);
        assert!(
            dang(back.arg_perigee_rad, 1.0 - el.raan_rad).abs() < 1e-13,
            "{back:?}"
        );
    }

    /// Mission orbits: 185.2 km x e = 0.005 at 28.5 deg and 51.6 deg (Omega = -104 deg),
    /// inserted at perigee (Eqs. 4.15-4.16): r*, V*, flight-path angle 0.
    #[test]
    fn mission_orbits() {
        for i_deg in [28.5, 51.6] {
            let a = R0 + 185.2e3;
            let e = 0.005;
            let el = Elements {
                semi_major_axis_m: a,
                eccentricity: e,
                inclination_rad: f64::to_radians(i_deg),
                raan_rad: (-104f64).to_radians(),
                arg_perigee_rad: 0.7,
                true_anomaly_rad: 0.0,
            };
            let (r, v) = to_rv(&el, MU);
            // Eq. 4.16 and Eq. 4.15 (in SI: V* = sqrt(mu (1+e) / (a (1-e)))).
            assert!((r.norm() - a * (1.0 - e)).abs() < 1e-7);
            assert!((v.norm() - (MU * (1.0 + e) / (a * (1.0 - e))).sqrt()).abs() < 1e-9);
            assert!(flight_path_angle_rad(&r, &v).abs() < 1e-15);
            let back = from_rv(&r, &v, MU);
            assert!((back.raan_rad.to_degrees() + 104.0).abs() < 1e-11);
            assert!((back.inclination_rad.to_degrees() - i_deg).abs() < 1e-12);
            assert!(back.true_anomaly_rad.min(TAU - back.true_anomaly_rad) < 1e-12);
        }
    }

    /// tan(gamma) = e sin(nu) / (1 + e cos(nu)) on an ellipse and a hyperbola.
    #[test]
    fn flight_path_angle_matches_elements() {
        for (a, e) in [(8.0e6, 0.3), (-2.0e7, 1.4)] {
            for nu_deg in [-100.0, -30.0, 0.0, 45.0, 100.0] {
                let nu = f64::to_radians(nu_deg);
                let el = Elements {
                    semi_major_axis_m: a,
                    eccentricity: e,
                    inclination_rad: 0.4,
                    raan_rad: 2.0,
                    arg_perigee_rad: 1.0,
                    true_anomaly_rad: nu,
                };
                let (r, v) = to_rv(&el, MU);
                let gamma = flight_path_angle_rad(&r, &v);
                let expected = (e * nu.sin()).atan2(1.0 + e * nu.cos());
                assert!((gamma - expected).abs() < 1e-14, "a {a} e {e} nu {nu_deg}");
                let back = from_rv(&r, &v, MU);
                assert!((back.semi_major_axis_m / a - 1.0).abs() < 1e-12);
                assert!((back.eccentricity - e).abs() < 1e-13);
                assert!(dang(back.true_anomaly_rad, nu).abs() < 1e-12);
            }
        }
    }
}
