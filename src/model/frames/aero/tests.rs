//! The heads-up convention against its definition and against the zero-sideslip construction.
//! (The zero-sideslip convention is tested in `frames/tests.rs`.)

use super::*;
use crate::model::frames::{t_bg, t_eg};

/// Guidance axes (X_G up, Y_G, Z_G downrange) in ECI at 28.5 deg N, 80.6 deg W for the
/// 51.6 deg azimuth of the ISS inclination.
fn axes() -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let t = t_eg(
        (-80.6f64).to_radians(),
        28.5f64.to_radians(),
        44.975f64.to_radians(),
    );
    (
        t.row(0).transpose(),
        t.row(1).transpose(),
        t.row(2).transpose(),
    )
}

/// xorshift64*: deterministic points in [-1, 1)^3.
fn randoms(n: usize, seed: u64) -> Vec<Vector3<f64>> {
    let mut s = seed;
    let mut next = move || {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        (s.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    };
    (0..n)
        .map(|_| Vector3::new(next(), next(), next()))
        .collect()
}

/// 1_n is a unit vector normal to 1_b and Y_G on the up side (1_n.(Y_G x 1_b) > 0),
/// 1_y = 1_b x 1_n, and alpha, beta place 1_Vr in the body frame:
/// 1_Vr = cos(beta)(cos(alpha) 1_b - sin(alpha) 1_n) + sin(beta) 1_y. Tolerance 1e-14
/// (a few ulps of unit vectors).
#[test]
fn heads_up_frame_is_orthonormal_and_alpha_is_the_pitch_plane_angle() {
    let (_, yg, _) = axes();
    let vs = randoms(300, 3);
    for (k, b) in randoms(300, 5).iter().enumerate() {
        if b.norm() < 0.1 || vs[k].norm() < 0.1 {
            continue;
        }
        let vrel = vs[k] * 700.0;
        let g = aero_geometry(b, &vrel, &yg);
        let ub = b.normalize();
        assert!((g.un.norm() - 1.0).abs() < 1e-14);
        assert!(g.un.dot(&ub).abs() < 1e-14 && g.un.dot(&yg).abs() < 1e-14);
        assert!(g.un.dot(&yg.cross(&ub)) > 0.0);
        assert!((g.uy - ub.cross(&g.un)).norm() < 1e-15);
        let e = vrel.normalize();
        let (a, s) = (g.alpha_rad, g.sideslip_rad);
        let rebuilt = (ub * a.cos() - g.un * a.sin()) * s.cos() + g.uy * s.sin();
        assert!(
            (rebuilt - e).norm() < 1e-14,
            "case {k}: {}",
            (rebuilt - e).norm()
        );
        assert!((g.uvr - e).norm() < 1e-15);
        assert!((g.up - yg.cross(&e).normalize()).norm() < 1e-14);
    }
}

/// "One roll orientation": 1_n = -1_z of Eq. 3.18 at roll 0 (1_n = -1_z below Eq. 3.12),
/// for pitch and yaw over the ascent's range. Guidance-frame components; 1e-15.
#[test]
fn heads_up_normal_is_minus_body_z_at_zero_roll() {
    let yg = Vector3::y();
    for pitch_deg in [-30.0, 0.0, 10.0, 45.0, 80.0, 95.0] {
        for yaw_deg in [-40.0, -3.0, 0.0, 2.0, 25.0] {
            let t = t_bg(f64::to_radians(pitch_deg), f64::to_radians(yaw_deg), 0.0);
            let (ub, uz) = (t.column(0).into_owned(), t.column(2).into_owned());
            let g = aero_geometry(&ub, &Vector3::new(1.0, 0.2, 0.3), &yg);
            assert!(
                (g.un + uz).norm() < 1e-15,
                "pitch {pitch_deg} yaw {yaw_deg}"
            );
        }
    }
}

/// With 1_b and V_r in the launch plane both conventions agree (the zero-sideslip alpha and
/// 1_n, no sideslip), over the whole circle of alpha: 1e-14 in alpha (rad), 1_n and 1_y.
#[test]
fn heads_up_equals_zero_sideslip_in_the_launch_plane() {
    let (xg, yg, zg) = axes();
    for gamma_deg in [-10.0, 0.0, 20.0, 60.0, 89.0] {
        let g = f64::to_radians(gamma_deg);
        let vrel = (xg * g.sin() + zg * g.cos()) * 900.0;
        for k in -34..=34 {
            let a = k as f64 * 0.09;
            let ub = xg * (g + a).sin() + zg * (g + a).cos();
            let hu = aero_geometry_with(AeroFrame::HeadsUp, &ub, &vrel, &yg);
            let zs = aero_geometry_with(AeroFrame::ZeroSideslip, &ub, &vrel, &yg);
            assert!(
                (hu.alpha_rad - a).abs() < 1e-14,
                "alpha {a}: {}",
                hu.alpha_rad
            );
            assert!((hu.alpha_rad - zs.alpha_rad).abs() < 1e-14);
            assert!((hu.un - zs.un).norm() < 1e-14, "alpha {a}");
            assert!(hu.sideslip_rad.abs() < 1e-14 && zs.sideslip_rad == 0.0);
            assert!((hu.uy - zs.uy).norm() < 1e-14);
            assert_eq!((hu.uvr, hu.up), (zs.uvr, zs.up));
        }
    }
}

/// Across the old switching surface (1_b.u = 0 with 1_b off the plane of 1_Vr and u, and
/// 1_b through V_r off that plane) the heads-up alpha, sideslip and 1_n are Lipschitz with
/// constant <= 2 (per rad of 1_b), while the zero-sideslip construction jumps: 1_b moves by 2e-6
/// rad per step, so a change above 1e-5 is a jump.
#[test]
fn heads_up_is_continuous_where_zero_sideslip_jumps() {
    let (xg, yg, zg) = axes();
    // 3 deg of cross-range relative velocity (Earth rotation on an inclined ascent).
    let vrel = (xg * 0.5 + zg * 0.85 + yg * 0.05) * 600.0;
    let e = vrel.normalize();
    let u = yg.cross(&e).normalize();
    let w = e.cross(&u);
    // Paths: b_u through 0 at b_w = 0.05 (alpha flips), and 1_b through V_r along w.
    let paths: [Box<dyn Fn(f64) -> Vector3<f64>>; 2] = [
        Box::new(move |t| (e + u * t + w * 0.05).normalize()),
        Box::new(move |t| (e + w * t + u * (0.1 * t * t)).normalize()),
    ];
    let dt = 2e-6;
    for (p, path) in paths.iter().enumerate() {
        let (mut hu_jump, mut zs_jump) = (0.0f64, 0.0f64);
        for k in -500..500 {
            let (b0, b1) = (path(k as f64 * dt), path((k + 1) as f64 * dt));
            let step = b0.angle(&b1);
            let change = |frame| {
                let (g0, g1) = (
                    aero_geometry_with(frame, &b0, &vrel, &yg),
                    aero_geometry_with(frame, &b1, &vrel, &yg),
                );
                (g1.alpha_rad - g0.alpha_rad)
                    .abs()
                    .max((g1.un - g0.un).norm())
                    .max((g1.sideslip_rad - g0.sideslip_rad).abs())
            };
            let hu = change(AeroFrame::HeadsUp);
            assert!(
                hu <= 2.0 * step + 1e-14,
                "path {p}, step {k}: change {hu:e}"
            );
            hu_jump = hu_jump.max(hu);
            zs_jump = zs_jump.max(change(AeroFrame::ZeroSideslip));
        }
        assert!(hu_jump < 1e-5, "path {p}: heads-up {hu_jump:e}");
        assert!(
            zs_jump > 0.09,
            "path {p}: zero sideslip should jump, {zs_jump:e}"
        );
    }
}

/// Degenerate cases of the module docs.
#[test]
fn heads_up_degenerate_cases() {
    let (xg, yg, zg) = axes();
    // On the pad: alpha = 0, 1_Vr := 1_b, 1_n = unit(Y_G x 1_b) = u = -Z_G at 1_b = X_G.
    for v in [Vector3::zeros(), Vector3::new(1e-12, -3e-13, 2e-13)] {
        let g = aero_geometry(&xg, &v, &yg);
        assert_eq!((g.alpha_rad, g.uvr), (0.0, xg));
        assert!((g.un + zg).norm() < 1e-15 && (g.up + zg).norm() < 1e-15);
    }
    // 1_b along Y_G: the zero-sideslip normal, alpha = acos(1_b.1_Vr) >= 0.
    let vrel = (xg + yg * 0.3) * 100.0;
    let g = aero_geometry(&yg, &vrel, &yg);
    assert!(g.un.dot(&yg).abs() < 1e-15 && (g.un.norm() - 1.0).abs() < 1e-15);
    let expected = yg.dot(&vrel.normalize()).acos();
    assert!(
        (g.alpha_rad - expected).abs() < 1e-14,
        "{} {expected}",
        g.alpha_rad
    );
    assert!(g.un.dot(&xg) < 0.0, "1_n against the normal part of V_r");
    // ... and V_r along it too: any unit normal, alpha = 0.
    let g = aero_geometry(&yg, &(yg * 5.0), &yg);
    assert!(g.un.dot(&yg).abs() < 1e-15 && (g.un.norm() - 1.0).abs() < 1e-15);
    assert_eq!(g.alpha_rad, 0.0);
    // V_r along the body y axis: alpha = 0, beta = pi/2.
    let ub = (xg + zg).normalize();
    let g = aero_geometry(&ub, &(yg * 50.0), &yg);
    assert_eq!(g.alpha_rad, 0.0);
    assert!((g.sideslip_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-7);
}

/// C_Y = -C_N,alpha(Ma, 0) beta, so the side force opposes the sideslip for a positive
/// normal-force slope (as N opposes the crossflow in pitch).
#[test]
fn side_force_opposes_the_sideslip() {
    assert!((side_force_coefficient(3.0, 0.1) + 0.3).abs() < 1e-15);
    assert_eq!(side_force_coefficient(3.0, 0.0), 0.0);
    assert!(side_force_coefficient(2.5, -0.02) > 0.0);
}
