//! Truth simulator on a shipped mission: Sec. 6.3 Mission 3 (`missions/ch6-m3.toml`, the
//! generic vehicle with the Appendix B aerodynamics) from the pad through stage 1 under a
//! gravity turn with the dynamic-pressure law.
//!
//! The steering: vertical rise for 3 s, pitch-over to 4 deg by 15 s, then a gravity turn
//! at the trim angle of attack (C_N = 0: C_N0 < 0 in Appendix B, so a zero-alpha gravity
//! turn is pushed down into the ground). The short rise and the brisk pitch-over make the
//! body axis cross V_r quickly: the zero-sideslip 1_n flips sign where 1_b crosses V_r off the
//! (1_Vr, u) plane, and with C_N0 != 0 a slow crossing becomes a sliding mode in which the
//! integrator chatters (10 s of vertical rise exhausts 100 000 steps).

mod truth_support;

use ascent::mission::guidance_y_axis;
use ascent::mission::load_mission;
use ascent::truth::{start_state, EventKind, TruthModel, TruthSettings};
use std::path::Path;
use truth_support::*;

const Q_MAX_PA: f64 = 18_194.0;
const KICK_DEG: f64 = 4.0;

#[test]
fn mission_3_stage_1_respects_q_max() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/ch6-m3.toml");
    let mission = load_mission(&path, &[]).unwrap();
    let start = start_state(&mission);
    assert_eq!(
        (start.t_s, start.segment, start.mass_kg),
        (0.0, 0, 122_176.39)
    );
    assert_eq!(start.position_m, mission.site.position_m(&mission.planet));
    // Y_G is a unit vector normal to the local vertical at the site (Eq. 3.17).
    let y_g = guidance_y_axis(&mission).unwrap();
    assert!(
        (y_g.norm() - 1.0).abs() < 1e-15 && y_g.dot(&start.position_m.normalize()).abs() < 1e-15
    );
    let (mut peaks, mut stats) = (Vec::new(), Vec::new());
    for q_limit in [false, true] {
        let model = TruthModel::from_mission(
            &mission,
            TruthSettings {
                q_limit,
                ..Default::default()
            },
        )
        .unwrap();
        let mut steering = GravityTurn {
            rise_s: 3.0,
            kick_end_s: 15.0,
            trim: Some((mission.vehicle.aero.clone(), mission.atmosphere)),
            ..GravityTurn::new(KICK_DEG, y_g)
        };
        let traj = model
            .fly(&start, &steering.schedule(), &mut steering)
            .unwrap();
        stats.push(traj.stats);
        let peak = traj.samples.iter().map(|s| s.q_pa).fold(0.0, f64::max);
        let burnout = traj
            .events
            .iter()
            .find(|e| matches!(e.kind, EventKind::Burnout { segment: 0 }))
            .unwrap();
        let last = traj.samples.last().unwrap();
        peaks.push((
            peak,
            burnout.t_s,
            last.altitude_m,
            last.fpa_deg,
            last.speed_mps,
        ));
    }
    let (free, limited) = (peaks[0], peaks[1]);
    assert!(
        free.0 > 1.1 * Q_MAX_PA,
        "the unconstrained ascent exceeds q_max: {free:?}"
    );
    assert!((free.1 - 43_008.0 / 275.0).abs() < 1e-9, "{free:?}");
    assert!(
        limited.0 <= 1.005 * Q_MAX_PA && limited.0 > 0.98 * Q_MAX_PA,
        "{limited:?}"
    );
    assert!(
        limited.1 > free.1 + 1.0,
        "the throttled stage burns longer: {limited:?}"
    );
    // No chattering: a few hundred steps per flight.
    assert!(
        stats.iter().all(|s| s.accepted + s.rejected < 1_000),
        "{stats:?}"
    );
}
