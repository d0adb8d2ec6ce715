//! The prescribed throttle and mass history.

use super::*;
use crate::endo::problem::EndoModelError;
use crate::model::units::Scales;

const M0_KG: f64 = 122_176.39;
const PROP1_KG: f64 = 43_008.0;
const MDOT1_KG_S: f64 = 275.0;

#[test]
fn full_throttle_burns_stage_1_in_its_full_throttle_time() {
    let m = mission();
    let s = Scales::new(&m.planet);
    let (h, tau1) =
        ThrustHistory::full_throttle(&crate::endo::problem::EndoInput::from_mission(&m)).unwrap();
    assert_eq!(tau1, h.tau1());
    // 156.392727... s (Table 6.1); 1e-9 s is rounding of the s <-> tau scaling.
    assert!(
        (s.time_s(tau1) - PROP1_KG / MDOT1_KG_S).abs() < 1e-9,
        "{}",
        s.time_s(tau1)
    );
    assert_eq!(h.mass_kg(0.0), M0_KG);
    assert!((h.mass_kg(tau1) - (M0_KG - PROP1_KG)).abs() < 1e-8);
    let t = s.time_nd(100.0);
    assert!((h.mass_kg(t) - (M0_KG - 100.0 * MDOT1_KG_S)).abs() < 1e-8);
    assert!((h.mass_rate_kg_per_tau(t) + MDOT1_KG_S * s.time_s).abs() < 1e-8);
    assert_eq!((h.throttle(t), h.segment(t)), (1.0, 0));
    assert!((h.mass_after_tau1_kg() - 79_168.39).abs() < 1e-8);
}

/// eta = 1 to 40 s, down to 0.6 at 60 s, held to 90 s, back to 1 at 110 s, then 1: the
/// propellant of 156.3927 s at full flow is gone 20 s later than at full throttle (the
/// ramps and the hold cost 4 + 12 + 4 s of full-flow burning). Masses by hand:
/// integral of eta to 50 s = 40 + 0.9 * 10 = 49 s, to 75 s = 40 + 16 + 0.6 * 15 = 65 s.
#[test]
fn sampled_throttle_mass_is_the_exact_integral() {
    let m = mission();
    let s = Scales::new(&m.planet);
    let t_s = [0.0, 40.0, 60.0, 90.0, 110.0];
    let eta = [1.0, 1.0, 0.6, 0.6, 1.0];
    let tau: Vec<f64> = t_s.iter().map(|&t| s.time_nd(t)).collect();
    let (h, tau1) = ThrustHistory::from_samples(
        &crate::endo::problem::EndoInput::from_mission(&m),
        &tau,
        &eta,
    )
    .unwrap();
    assert!((s.time_s(tau1) - (PROP1_KG / MDOT1_KG_S + 20.0)).abs() < 1e-9);
    for (t, burned_s) in [(50.0, 49.0), (75.0, 65.0)] {
        let mass = h.mass_kg(s.time_nd(t));
        assert!(
            (mass - (M0_KG - MDOT1_KG_S * burned_s)).abs() < 1e-8,
            "{t} s: {mass}"
        );
    }
    assert!((h.throttle(s.time_nd(50.0)) - 0.8).abs() < 1e-12);
    assert!((h.mass_kg(tau1) - (M0_KG - PROP1_KG)).abs() < 1e-8);
    // The model flies eta T_vac: T = 0.8 * 2.303 MN / (m g0) at 50 s.
    let model = EndoModel::new(
        &crate::endo::problem::EndoInput::from_mission(&m),
        h.clone(),
    )
    .unwrap();
    let y = state(
        &model,
        5_000.0,
        200.0,
        70.0,
        0.0,
        Vector3::zeros(),
        Vector3::x(),
    );
    let a = model.aero_state(s.time_nd(50.0), &y);
    let want = 0.8 * 2_303_000.0 / ((M0_KG - MDOT1_KG_S * 49.0) * s.accel_mps2);
    assert!((a.thrust_g0 - want).abs() < 1e-12, "{} {want}", a.thrust_g0);
    // Mass is continuous and decreasing.
    let mut prev = f64::INFINITY;
    for i in 0..=400 {
        let mass = h.mass_kg(tau1 * i as f64 / 400.0);
        assert!(mass < prev, "sample {i}");
        prev = mass;
    }
}

/// Stage 1 drops 5 t at burnout and stage 2 also flies in the atmosphere: two spans, the
/// mass falls by the jettison between them and the second span burns stage 2's propellant
/// at stage 2's flow with stage 2's engine.
#[test]
fn two_atmospheric_segments_with_a_jettison() {
    let mut m = mission();
    m.vehicle.segments[0].jettison_kg = 5_000.0;
    m.vehicle.segments[1].atmospheric = true;
    let s = Scales::new(&m.planet);
    let (h, tau1) =
        ThrustHistory::full_throttle(&crate::endo::problem::EndoInput::from_mission(&m)).unwrap();
    let sp = h.spans().to_vec();
    assert_eq!(sp.len(), 2);
    let t_stage = PROP1_KG / MDOT1_KG_S;
    let prop2 = m.vehicle.segments[1].propellant_kg;
    assert!((s.time_s(sp[0].tau_end) - t_stage).abs() < 1e-9);
    assert_eq!(sp[1].tau_start, sp[0].tau_end);
    assert!((s.time_s(tau1) - (t_stage + prop2 / 183.33)).abs() < 1e-9);
    let m2 = M0_KG - PROP1_KG - 5_000.0;
    assert!((sp[1].mass_start_kg - m2).abs() < 1e-9);
    let eps = 1e-9;
    assert_eq!(h.segment(sp[0].tau_end - eps), 0);
    assert_eq!(h.segment(sp[0].tau_end), 1);
    let drop = h.mass_kg(sp[0].tau_end - eps) - h.mass_kg(sp[0].tau_end + eps);
    assert!((drop - 5_000.0).abs() < 1e-3, "drop {drop}");
    assert!((h.mass_kg(tau1) - (m2 - prop2)).abs() < 1e-8);
    let model = EndoModel::new(&crate::endo::problem::EndoInput::from_mission(&m), h).unwrap();
    let t = sp[0].tau_end + s.time_nd(10.0);
    let y = state(
        &model,
        60_000.0,
        2_000.0,
        20.0,
        0.0,
        Vector3::zeros(),
        Vector3::x(),
    );
    let a = model.aero_state(t, &y);
    let want = 1_535_333.33 / ((m2 - 183.33 * 10.0) * s.accel_mps2);
    assert_eq!(a.segment, 1);
    assert!((a.thrust_g0 - want).abs() < 1e-9, "{} {want}", a.thrust_g0);
}

/// The burn map between a throttled and the full-throttle history of two atmospheric
/// segments: the mapped time has the same mass (same segment, same propellant used), the
/// ends map to the ends, and before the throttle first changes the map is the identity.
#[test]
fn time_at_same_burn_keeps_the_mass() {
    let mut m = mission();
    m.vehicle.segments[0].jettison_kg = 5_000.0;
    m.vehicle.segments[1].atmospheric = true;
    let s = Scales::new(&m.planet);
    let (full, _) =
        ThrustHistory::full_throttle(&crate::endo::problem::EndoInput::from_mission(&m)).unwrap();
    let tau: Vec<f64> = [0.0, 40.0, 60.0, 90.0, 110.0, 170.0, 180.0]
        .iter()
        .map(|&t| s.time_nd(t))
        .collect();
    let eta = [1.0, 1.0, 0.6, 0.6, 1.0, 1.0, 0.7];
    let (throttled, tau1) = ThrustHistory::from_samples(
        &crate::endo::problem::EndoInput::from_mission(&m),
        &tau,
        &eta,
    )
    .unwrap();
    assert!(tau1 > full.tau1());
    for k in 0..=200 {
        let t = tau1 * k as f64 / 200.0;
        let mapped = full.time_at_same_burn(&throttled, t);
        assert_eq!(full.segment(mapped), throttled.segment(t), "{k}");
        let (a, b) = (full.mass_kg(mapped), throttled.mass_kg(t));
        assert!((a - b).abs() < 1e-6, "{k}: {a} {b}");
    }
    let early = s.time_nd(30.0);
    assert!((full.time_at_same_burn(&throttled, early) - early).abs() < 1e-12);
    assert_eq!(full.time_at_same_burn(&throttled, 0.0), 0.0);
    assert!((full.time_at_same_burn(&throttled, tau1) - full.tau1()).abs() < 1e-12);
    // Back again: the map and its inverse compose to the identity.
    let t = s.time_nd(75.0);
    let there = full.time_at_same_burn(&throttled, t);
    assert!((throttled.time_at_same_burn(&full, there) - t).abs() < 1e-12);
}

#[test]
fn bad_throttle_samples_are_errors() {
    let m = mission();
    let err = |tau: &[f64], eta: &[f64]| {
        ThrustHistory::from_samples(&crate::endo::problem::EndoInput::from_mission(&m), tau, eta)
            .unwrap_err()
    };
    assert_eq!(
        err(&[], &[]),
        EndoModelError::SampleCount {
            tau_len: 0,
            eta_len: 0
        }
    );
    assert!(matches!(
        err(&[0.0, 0.1], &[1.0]),
        EndoModelError::SampleCount { .. }
    ));
    assert_eq!(
        err(&[0.0, 0.1, 0.1], &[1.0; 3]),
        EndoModelError::SampleTime { index: 2, tau: 0.1 }
    );
    assert!(matches!(
        err(&[f64::NAN], &[1.0]),
        EndoModelError::SampleTime { index: 0, .. }
    ));
    assert_eq!(
        err(&[0.0, 0.1], &[1.0, 0.0]),
        EndoModelError::SampleThrottle { index: 1, eta: 0.0 }
    );
    assert!(matches!(
        err(&[0.0], &[1.5]),
        EndoModelError::SampleThrottle { index: 0, .. }
    ));
    let msg = err(&[0.0], &[1.5]).to_string();
    assert!(msg.contains("1.5") && msg.contains("(0, 1]"), "{msg}");
    // A history of a two-segment atmosphere on a vehicle with one.
    let mut two = mission();
    two.vehicle.segments[1].atmospheric = true;
    let (h2, _) =
        ThrustHistory::full_throttle(&crate::endo::problem::EndoInput::from_mission(&two)).unwrap();
    assert_eq!(
        EndoModel::new(&crate::endo::problem::EndoInput::from_mission(&m), h2).unwrap_err(),
        EndoModelError::HistoryMismatch {
            segment: 1,
            count: 3
        }
    );
    let mut vac = mission();
    vac.vehicle.segments[0].atmospheric = false;
    assert_eq!(
        ThrustHistory::full_throttle(&crate::endo::problem::EndoInput::from_mission(&vac))
            .unwrap_err(),
        EndoModelError::NoAtmosphericSegment
    );
}
