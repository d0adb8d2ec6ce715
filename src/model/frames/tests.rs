use super::*;
use std::f64::consts::{FRAC_PI_2, PI};

const KSC_LAT_DEG: f64 = 28.5;
const KSC_LON_DEG: f64 = -80.6;

/// Largest absolute entry of `a - b`.
fn max_diff(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a - b).abs().max()
}

fn assert_rotation(m: &Matrix3<f64>, what: &str) {
    let e = max_diff(&(m.transpose() * m), &Matrix3::identity());
    assert!(e < 1e-14, "{what}: |M^T M - I| = {e:e}");
    let d = m.determinant();
    assert!((d - 1.0).abs() < 1e-14, "{what}: det = {d}");
}

/// Hand computation: cos 51.6 deg = 0.62114778, cos 28.5 deg = 0.87881711,
/// ratio 0.70679982, asin = 44.975133 deg; descending 180 - 44.975133 = 135.024867 deg.
#[test]
fn azimuth_iss_from_ksc() {
    let (i, lat) = (51.6_f64.to_radians(), KSC_LAT_DEG.to_radians());
    let asc = launch_azimuth_rad(i, lat, false).unwrap().to_degrees();
    let desc = launch_azimuth_rad(i, lat, true).unwrap().to_degrees();
    assert!((asc - 44.975133).abs() < 1e-6, "ascending {asc}");
    assert!((desc - 135.024867).abs() < 1e-6, "descending {desc}");
    // Due east reaches exactly the site latitude.
    let east = launch_azimuth_rad(lat, lat, false).unwrap();
    assert!((east - FRAC_PI_2).abs() < 1e-7, "east {east}");
}

#[test]
fn azimuth_unreachable_inclination_is_an_error() {
    let err = launch_azimuth_rad(20f64.to_radians(), KSC_LAT_DEG.to_radians(), false).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("28.5") && msg.contains("20"), "{msg}");
    // Retrograde beyond 180 - 28.5 deg, and a pole, are unreachable too.
    assert!(launch_azimuth_rad(160f64.to_radians(), KSC_LAT_DEG.to_radians(), true).is_err());
    assert!(launch_azimuth_rad(1.0, FRAC_PI_2, false).is_err());
    assert!(launch_azimuth_rad(f64::NAN, 0.3, false).is_err());
}

/// A horizontal launch along Z_G (Eqs. 3.9-3.10 azimuths) gives the target inclination,
/// northbound for ascending and southbound for descending.
#[test]
fn azimuth_reaches_inclination() {
    let lon = KSC_LON_DEG.to_radians();
    for lat_deg in [-40.0, 0.0, 28.5, 45.0] {
        let lat = f64::to_radians(lat_deg);
        for i_deg in [50.0, 51.6, 63.4, 90.0, 98.0, 120.0] {
            let i = f64::to_radians(i_deg);
            for descending in [false, true] {
                let az = launch_azimuth_rad(i, lat, descending).unwrap();
                let t = t_eg(lon, lat, az);
                let r = t.row(0).transpose();
                let v = t.row(2).transpose();
                let h = r.cross(&v);
                let inc = h.z.atan2(h.xy().norm()).to_degrees();
                let inc = 90.0 - inc;
                assert!(
                    (inc - i_deg).abs() < 1e-9,
                    "lat {lat_deg} i {i_deg}: got {inc}"
                );
                // v_z > 0 is northbound (ascending pass).
                assert_eq!(v.z < 0.0, descending, "lat {lat_deg} i {i_deg}");
                // Y_G is minus the orbit normal.
                assert!((t.row(1).transpose() + h.normalize()).norm() < 1e-14);
            }
        }
    }
}

#[test]
fn t_eg_is_a_rotation_with_the_right_axes() {
    let (lon, lat) = (KSC_LON_DEG.to_radians(), KSC_LAT_DEG.to_radians());
    for az_deg in [-170.0, -45.0, 0.0, 30.0, 44.975, 90.0, 135.0, 180.0] {
        let t = t_eg(lon, lat, f64::to_radians(az_deg));
        assert_rotation(&t, "T_EG");
        // X_G is the site's radial direction.
        let site = Vector3::new(lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin());
        assert!((t * site - Vector3::x()).norm() < 1e-15);
        // Z_G = cos(Az) north + sin(Az) east.
        let east = Vector3::new(-lon.sin(), lon.cos(), 0.0);
        let north = Vector3::new(-lat.sin() * lon.cos(), -lat.sin() * lon.sin(), lat.cos());
        let az = f64::to_radians(az_deg);
        let zg = az.cos() * north + az.sin() * east;
        assert!((t.row(2).transpose() - zg).norm() < 1e-14, "Az {az_deg}");
        // Round trip ECI -> G -> ECI.
        let x = Vector3::new(1.2e6, -5.5e6, 3.1e6);
        let back = t.transpose() * (t * x);
        assert!((back - x).norm() < 1e-8, "round trip {}", (back - x).norm());
    }
}

/// Angle grid: pitch and roll in (-pi, pi], yaw in (-pi/2, pi/2).
fn angle_grid() -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    for k in 0..13 {
        let pitch = -PI + (k as f64 + 0.5) * 2.0 * PI / 13.0;
        for j in 0..9 {
            let yaw = -FRAC_PI_2 + (j as f64 + 0.5) * PI / 9.0;
            for m in 0..11 {
                let roll = -PI + (m as f64 + 0.25) * 2.0 * PI / 11.0;
                out.push((pitch, yaw, roll));
            }
        }
    }
    out.push((0.0, 0.0, 0.0));
    out.push((PI, 0.0, 0.0));
    out
}

#[test]
fn t_bg_euler_round_trip() {
    for (pitch, yaw, roll) in angle_grid() {
        let t = t_bg(pitch, yaw, roll);
        assert_rotation(&t, "T_BG");
        let (p, y, r) = euler_angles(&t);
        let t2 = t_bg(p, y, r);
        assert!(
            max_diff(&t, &t2) < 1e-14,
            "matrix round trip at {pitch} {yaw} {roll}"
        );
        // Angles come back exactly (angles wrap: compare sines and cosines).
        for (a, b) in [(pitch, p), (yaw, y), (roll, r)] {
            assert!(
                (a.sin() - b.sin()).abs() < 1e-13 && (a.cos() - b.cos()).abs() < 1e-13,
                "{a} vs {b}"
            );
        }
        assert!(y.abs() <= FRAC_PI_2);
        // Eq. 3.19: column 0 is 1_b, and pitch/yaw follow from it alone.
        let ub = t.column(0).into_owned();
        let (p1, y1) = pitch_yaw_from_body_axis(&ub);
        assert!((p1 - p).abs() < 1e-14 && (y1 - y).abs() < 1e-14);
        let (p2, y2) = pitch_yaw_from_body_axis(&(3.0 * ub));
        assert!((p2 - p1).abs() < 1e-15 && (y2 - y1).abs() < 1e-15);
    }
}

/// T_BG = R_y(pitch) R_z(yaw) R_x(roll), the documented rotation sequence.
#[test]
fn t_bg_is_pitch_yaw_roll_sequence() {
    let (p, y, r) = (0.3, -0.7, 1.9);
    let ry = nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), p);
    let rz = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), y);
    let rx = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), r);
    let m = (ry * rz * rx).into_inner();
    assert!(max_diff(&m, &t_bg(p, y, r)) < 1e-15);
}

#[test]
fn euler_gimbal_lock_reproduces_matrix() {
    for yaw in [FRAC_PI_2, -FRAC_PI_2] {
        for (pitch, roll) in [(0.4, 0.0), (0.4, 1.1), (-2.5, 0.7)] {
            let t = t_bg(pitch, yaw, roll);
            let (p, y, r) = euler_angles(&t);
            assert_eq!(r, 0.0);
            assert!(
                max_diff(&t, &t_bg(p, y, r)) < 1e-14,
                "yaw {yaw} pitch {pitch} roll {roll}"
            );
        }
    }
}

// ---------------------------------------------------------------- aerodynamic geometry

/// Launch-plane frame at KSC for the ISS azimuth: (X_G up, Y_G, Z_G downrange) in ECI.
fn ksc_axes() -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let t = t_eg(
        KSC_LON_DEG.to_radians(),
        KSC_LAT_DEG.to_radians(),
        44.975f64.to_radians(),
    );
    (
        t.row(0).transpose(),
        t.row(1).transpose(),
        t.row(2).transpose(),
    )
}

#[test]
fn alpha_positive_when_body_axis_above_velocity_in_launch_plane() {
    let (xg, yg, zg) = ksc_axes();
    // Relative velocity 20 deg above the horizon, downrange.
    let g = 20f64.to_radians();
    let vrel = 800.0 * (g.cos() * zg + g.sin() * xg);
    let uvr = vrel.normalize();
    let up_expected = (-g.sin() * zg + g.cos() * xg).normalize();
    for a_deg in [-30.0, -5.0, -1e-6, 1e-6, 3.0, 10.0, 45.0] {
        let a = f64::to_radians(a_deg);
        let ub = (g + a).cos() * zg + (g + a).sin() * xg;
        let geo = aero_geometry_with(AeroFrame::ZeroSideslip, &ub, &vrel, &yg);
        assert!((geo.up - up_expected).norm() < 1e-14);
        assert!((geo.uvr - uvr).norm() < 1e-15);
        assert!(
            (geo.alpha_rad - a).abs() < 1e-12,
            "alpha {} vs {a}",
            geo.alpha_rad
        );
        // In-plane form: 1_n = cos(a) u - sin(a) 1_Vr.
        // Rounding of 1e-16 in ub tilts 1_n out of plane by ~1e-16/|alpha| (module docs).
        let un = a.cos() * geo.up - a.sin() * geo.uvr;
        let tol = 1e-13 + 1e-15 / a.abs();
        assert!(
            (geo.un - un).norm() < tol,
            "alpha {a_deg}: 1_n off by {}",
            (geo.un - un).norm()
        );
    }
}

/// Random body axes (deterministic LCG), including out of the launch plane.
fn pseudo_random_units(n: usize) -> Vec<Vector3<f64>> {
    let mut state: u64 = 0x2545_F491_4F6C_DD1D;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..n)
        .map(|_| Vector3::new(next(), next(), next()))
        .filter(|v| v.norm() > 0.1)
        .map(|v| v.normalize())
        .collect()
}

#[test]
fn body_normal_is_eqs_3_13_and_3_15_in_general() {
    let (xg, yg, zg) = ksc_axes();
    let vrel = 1500.0 * zg + 600.0 * xg + 40.0 * yg;
    for ub in pseudo_random_units(400) {
        let geo = aero_geometry_with(AeroFrame::ZeroSideslip, &ub, &vrel, &yg);
        let cross = ub.cross(&vrel);
        assert!((geo.un.norm() - 1.0).abs() < 1e-14);
        assert!(geo.un.dot(&ub).abs() < 1e-14, "1_n not normal to 1_b");
        assert!(
            geo.un.dot(&cross.normalize()).abs() < 1e-14,
            "1_n not in plane (1_b, V_r)"
        );
        assert!((geo.alpha_rad.abs() - ub.dot(&geo.uvr).clamp(-1.0, 1.0).acos()).abs() < 1e-12);
        assert_eq!(geo.alpha_rad >= 0.0, ub.dot(&geo.up) >= 0.0);
        // Eq. 3.13 (alpha > 0) and Eq. 3.15 (alpha < 0) literally.
        let eq = if geo.alpha_rad > 0.0 {
            ub.cross(&(ub.cross(&vrel))) / cross.norm()
        } else {
            ub.cross(&(vrel.cross(&ub))) / cross.norm()
        };
        assert!((geo.un - eq).norm() < 1e-13);
        if geo.alpha_rad.abs() < FRAC_PI_2 {
            assert!(geo.un.dot(&geo.up) >= 0.0, "1_n on the side of u");
        }
    }
}

#[test]
fn body_normal_smooth_through_zero_alpha_in_plane() {
    // Axes along the coordinate axes, so that 1_b has no rounding out of the launch plane
    // and the test sees the formula, not the conditioning of the module docs.
    let (xg, yg, zg): (Vector3<f64>, Vector3<f64>, Vector3<f64>) =
        (Vector3::x(), Vector3::y(), Vector3::z());
    let vrel = 300.0 * xg + 10.0 * zg;
    let uvr = vrel.normalize();
    let up = yg.cross(&uvr).normalize();
    let mut prev: Option<Vector3<f64>> = None;
    for k in -200..=200 {
        let a = k as f64 * 1e-9;
        let ub = a.cos() * uvr + a.sin() * up;
        let geo = aero_geometry_with(AeroFrame::ZeroSideslip, &ub, &vrel, &yg);
        assert!((geo.alpha_rad - a).abs() < 1e-15);
        if let Some(p) = prev {
            assert!((geo.un - p).norm() < 2e-9, "jump at alpha {a}");
        }
        prev = Some(geo.un);
    }
}

#[test]
fn degenerate_cases() {
    let (xg, yg, zg) = ksc_axes();
    // 1_b parallel to V_r: alpha = 0, 1_n = u.
    let vrel = 250.0 * xg + 5.0 * zg;
    let geo = aero_geometry_with(AeroFrame::ZeroSideslip, &vrel.normalize(), &vrel, &yg);
    assert!(geo.alpha_rad.abs() < 1e-15);
    assert_eq!(geo.un, geo.up);
    // Antiparallel: |alpha| = pi, 1_n = -u (the in-plane limit).
    let geo = aero_geometry_with(AeroFrame::ZeroSideslip, &(-vrel.normalize()), &vrel, &yg);
    assert!((geo.alpha_rad - PI).abs() < 1e-15);
    assert!((geo.un + geo.up).norm() < 1e-15);
    // On the pad: 1_Vr := 1_b, alpha = 0, 1_n = u = unit(Y_G x 1_b).
    let ub = xg;
    for v in [Vector3::zeros(), Vector3::new(1e-12, -3e-13, 2e-13)] {
        let geo = aero_geometry_with(AeroFrame::ZeroSideslip, &ub, &v, &yg);
        assert_eq!(geo.alpha_rad, 0.0);
        assert_eq!(geo.uvr, ub);
        assert!((geo.up - (-zg)).norm() < 1e-15, "u = Y_G x X_G = -Z_G");
        assert_eq!(geo.un, geo.up);
    }
    // Relative velocity along Y_G: u falls back to the normal part of 1_b, alpha >= 0.
    let ub = (yg + 0.2 * xg).normalize();
    let geo = aero_geometry_with(AeroFrame::ZeroSideslip, &ub, &(7.0 * yg), &yg);
    assert!((geo.up - xg).norm() < 1e-14);
    assert!((geo.alpha_rad - 0.2f64.atan()).abs() < 1e-14);
    assert!(geo.un.dot(&ub).abs() < 1e-15);
    let geo = aero_geometry_with(AeroFrame::ZeroSideslip, &yg, &(7.0 * yg), &yg);
    assert!(geo.alpha_rad.abs() < 1e-15);
    assert!(geo.up.dot(&yg).abs() < 1e-15 && (geo.up.norm() - 1.0).abs() < 1e-15);
}
