//! Truth model at single states: relative velocity with wind, aerodynamic force, the
//! off-nominal scales, and the dynamic-pressure law against finite differences.

mod truth_support;

use ascent::mission::{TruthOptions, WindProfile};
use ascent::model::atmosphere::Atmosphere;
use ascent::model::planet::{LaunchSite, Planet};
use ascent::truth::{Command, TruthModel, TruthSettings, TruthState};
use nalgebra::Vector3;
use truth_support::*;

fn wind() -> WindProfile {
    WindProfile {
        altitude_m: vec![0.0, 10_000.0, 20_000.0],
        east_mps: vec![10.0, 40.0, 20.0],
        north_mps: vec![-5.0, 15.0, 0.0],
    }
}

fn state_at(r: Vector3<f64>, v: Vector3<f64>, mass_kg: f64, segment: usize) -> TruthState {
    TruthState {
        t_s: 50.0,
        position_m: r,
        velocity_mps: v,
        mass_kg,
        segment,
        segment_propellant_used_kg: 0.0,
    }
}

/// On the pad the vehicle is at rest on the Earth, so V_r = -V_w: q = 0.5 rho0 |V_w|^2.
#[test]
fn pad_relative_velocity_is_minus_wind() {
    let planet = Planet::default();
    let site = LaunchSite::default();
    let truth = TruthOptions {
        wind: Some(wind()),
        ..nominal_truth()
    };
    let m = model(generic_vehicle(0.3), truth, Default::default());
    let r = site.position_m(&planet);
    let s = state_at(r, site.velocity_mps(&planet), 122_176.39, 0);
    let f = m.flow(None, None, &s).unwrap();
    let up = r.normalize();
    let east = Vector3::z().cross(&up).normalize();
    let north = up.cross(&east);
    let expect = -(east * 10.0 - north * 5.0);
    assert!(
        (f.vrel_mps - expect).norm() < 1e-9,
        "{:?} vs {expect:?}",
        f.vrel_mps
    );
    let air = Atmosphere::Us76.sample(0.0);
    assert!((f.q_pa - 0.5 * air.density_kg_m3 * 125.0).abs() < 1e-9);
    assert!((f.mach - 125f64.sqrt() / air.sound_speed_mps).abs() < 1e-12);
    // A coast: gravity only, body axis along V.
    let g = -r * (planet.mu_m3_s2 / r.norm().powi(3));
    assert_eq!((f.accel_mps2, f.thrust_n, f.mass_flow_kg_s), (g, 0.0, 0.0));
}

/// At 10 km, body axis along V_r, drag-only C_D: the aerodynamic acceleration is
/// -q S C_D / m along 1_b, with density x 1.1 and C_D x 0.9; none on a vacuum segment.
#[test]
fn drag_force_and_scales() {
    let planet = Planet::default();
    let truth = TruthOptions {
        density_scale: 1.1,
        aero_scale: 0.9,
        ..nominal_truth()
    };
    let settings = TruthSettings {
        q_limit: false,
        axial_limit: false,
        ..Default::default()
    };
    let m = model(generic_vehicle(0.3), truth, settings);
    let r = Vector3::new(planet.radius_m + 10_000.0, 0.0, 0.0);
    let vrel = Vector3::new(300.0, 400.0, 0.0);
    let v = vrel + planet.omega_vec().cross(&r);
    let mass = 100_000.0;
    let cmd = Command {
        body_axis_eci: vrel * 3.0,
        throttle: 0.8,
    };
    let g = -r * (planet.mu_m3_s2 / r.norm().powi(3));
    let ub = vrel.normalize();
    let rho = 1.1 * Atmosphere::Us76.sample(10_000.0).density_kg_m3;
    let q = 0.5 * rho * 250_000.0;
    for (segment, aero) in [(0, true), (1, false)] {
        let f = m
            .flow(Some(segment), Some(&cmd), &state_at(r, v, mass, segment))
            .unwrap();
        let thrust = 0.8 * m.vehicle.segments[segment].vacuum_thrust_n;
        let drag = if aero {
            q * 149.388 * 0.3 * 0.9 / mass
        } else {
            0.0
        };
        let expect = g + ub * (thrust / mass - drag);
        assert!(
            (f.accel_mps2 - expect).norm() < 1e-9,
            "segment {segment}: {:?} vs {expect:?}",
            f.accel_mps2
        );
        assert!((f.q_pa - q).abs() < 1e-9 && f.alpha_rad.abs() < 1e-12);
        assert_eq!((f.throttle, f.thrust_n), (0.8, thrust));
        assert_eq!(
            f.mass_flow_kg_s,
            0.8 * m.vehicle.segments[segment].mass_flow_kg_s
        );
    }
}

/// Where the q law is active with eta in (eta_min, eta_0), it sets the throttle so that
/// q + q' delta = q_max (Eq. 3.41 with equality). q' is taken by central differences of
/// q along the truth's own derivative (r +- V h, V +- a h), with wind and Earth rotation:
/// step h = 1e-3 s; truncation ~ q''' h^2 ~ 1e-5 Pa/s, rounding ~ eps q / h ~ 4e-9 Pa/s;
/// tolerance 1e-3 Pa on q + q' delta.
#[test]
fn q_law_meets_the_limit_to_first_order() {
    let planet = Planet::default();
    let truth = TruthOptions {
        wind: Some(wind()),
        ..nominal_truth()
    };
    let m: TruthModel = model(generic_vehicle(0.3), truth, Default::default());
    let h0 = 12_000.0;
    let up = Vector3::new(0.6, 0.0, 0.8);
    let r = up * (planet.radius_m + h0);
    let east = Vector3::z().cross(&up).normalize();
    let rho = Atmosphere::Us76.sample(h0).density_kg_m3;
    // |V_r| so that q = 18 100 Pa, climbing at 30 deg.
    let vr_mag = (2.0 * 18_100.0 / rho).sqrt();
    let dir = (up * 0.5 + east * 0.75f64.sqrt()).normalize();
    let v = dir * vr_mag + planet.omega_vec().cross(&r) + m.wind_mps(&r);
    let cmd = Command {
        body_axis_eci: dir,
        throttle: 1.0,
    };
    let s = state_at(r, v, 110_000.0, 0);
    let f = m.flow(Some(0), Some(&cmd), &s).unwrap();
    assert!((f.q_pa - 18_100.0).abs() < 1e-6);
    assert!(
        f.throttle > 0.45 && f.throttle < 0.95,
        "law active inside its range: eta = {}",
        f.throttle
    );
    let hstep = 1e-3;
    let q_at = |sign: f64| {
        let s2 = state_at(
            r + v * (sign * hstep),
            v + f.accel_mps2 * (sign * hstep),
            110_000.0,
            0,
        );
        m.flow(None, None, &s2).unwrap().q_pa
    };
    let qdot = (q_at(1.0) - q_at(-1.0)) / (2.0 * hstep);
    let predicted = f.q_pa + qdot * m.settings.q_limit_delta_s;
    assert!(
        (predicted - 18_194.0).abs() < 1e-3,
        "q + q' delta = {predicted} (q' = {qdot} Pa/s)"
    );
}
