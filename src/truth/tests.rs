//! The truth simulator on a non-planar atmospheric ascent in both aerodynamic frames.

use super::*;
use crate::mission::{load_mission, Mission};
use crate::model::frames::AeroFrame;
use crate::model::planet::Planet;
use nalgebra::Vector3;
use std::path::Path;

/// Mission 3 (i = 51.6 deg: Earth rotation puts ~290 m/s of cross-range into V_r).
fn mission() -> Mission {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/ch6-m3.toml");
    load_mission(&path, &[]).expect("shipped mission loads")
}

/// Stage 1 as vertical rise (10 s), pitch-over (to 25 s) and the rest.
fn schedule() -> [Phase; 3] {
    [10.0, 25.0]
        .map(Some)
        .iter()
        .chain(&[None])
        .map(|&cutoff_t_s| Phase::Burn {
            segment: 0,
            cutoff_t_s,
        })
        .collect::<Vec<_>>()
        .try_into()
        .expect("three phases")
}

/// A gravity turn out of the launch plane: a 4 deg kick towards Z_G turned 30 deg towards
/// Y_G, then 1_b along V_r (closed form). Its body axis every second is the table flown
/// below.
fn gravity_turn_table(model: &TruthModel, m: &Mission) -> SteeringTable {
    let up0 = start_state(m).position_m.normalize();
    let down = up0.cross(&model.y_g);
    let kick_dir = down * 30f64.to_radians().cos() + model.y_g * 30f64.to_radians().sin();
    let omega = Planet::default().omega_vec();
    let mut law = |t: f64, s: &TruthState| {
        let up = s.position_m.normalize();
        let axis = if t <= 10.0 {
            up
        } else if t <= 25.0 {
            let across = (kick_dir - up * up.dot(&kick_dir)).normalize();
            let th = (4.0 * (t - 10.0) / 15.0).to_radians();
            up * th.cos() + across * th.sin()
        } else {
            s.velocity_mps - omega.cross(&s.position_m)
        };
        Command {
            body_axis_eci: axis,
            throttle: 1.0,
        }
    };
    let traj = model
        .fly(&start_state(m), &schedule(), &mut law)
        .expect("gravity turn flies");
    let mut rows: Vec<(f64, Vector3<f64>, f64)> = Vec::new();
    for s in &traj.samples {
        if rows.last().is_none_or(|r| s.t_s > r.0) {
            rows.push((s.t_s, s.ub, 1.0));
        }
    }
    SteeringTable::new(&rows).expect("table")
}

/// The gravity turn's body-axis table flown open loop: V_r stays close to 1_b with up to
/// 13 deg of cross-range (measured |1_Vr.Y_G| up to 0.23; asserted > 0.05), so 1_b keeps
/// crossing V_r off the plane of V_r and u = unit(Y_G x 1_Vr), the zero-sideslip switching
/// surface. Heads-up (smooth) needs 970 steps (546 accepted, 424 rejected at the kinks of
/// the linearly interpolated 1 s table); bound 2000. Zero sideslip (the force jumps there
/// and the flow slides along the surface) exhausts the integrator's 100 000 steps (at
/// t = 24.4 s, measured); accepted too: at least 10 times the heads-up count.
#[test]
fn non_planar_table_flight_does_not_chatter() {
    let m = mission();
    let settings = TruthSettings {
        q_limit: false,
        ..TruthSettings::default()
    };
    let hu = TruthModel::from_mission(&m, settings).expect("model");
    assert_eq!(hu.aero_frame, AeroFrame::HeadsUp);
    let table = gravity_turn_table(&hu, &m);
    let mut law = |t: f64, _s: &TruthState| table.at(t);
    let traj = hu
        .fly(&start_state(&m), &schedule(), &mut law)
        .expect("heads-up flight");
    let steps = traj.stats.accepted + traj.stats.rejected;
    assert!(steps < 2000, "heads-up: {steps} steps");
    // The flight really is off the launch plane and close to V_r.
    let worst_cross = traj
        .samples
        .iter()
        .filter(|s| s.t_s > 40.0)
        .map(|s| {
            let vrel = s.v_mps - Planet::default().omega_vec().cross(&s.r_m);
            (vrel.dot(&hu.y_g) / vrel.norm()).abs()
        })
        .fold(0.0, f64::max);
    assert!(
        worst_cross > 0.05,
        "cross-range part of 1_Vr only {worst_cross}"
    );
    let zs = hu.clone().with_aero_frame(AeroFrame::ZeroSideslip);
    match zs.fly(&start_state(&m), &schedule(), &mut law) {
        Ok(t) => {
            let zs_steps = t.stats.accepted + t.stats.rejected;
            assert!(
                zs_steps > 10 * steps,
                "zero sideslip: {zs_steps} vs {steps}"
            );
        }
        Err(e) => assert!(e.to_string().contains("steps"), "{e}"),
    }
}

/// A truth state and a mission start state carry the same fields: the round trip is exact.
#[test]
fn truth_state_and_start_state_round_trip() {
    let s = TruthState {
        t_s: 164.25,
        position_m: Vector3::new(5.6e6, -9.2e5, 3.03e6),
        velocity_mps: Vector3::new(1.0e3, 2.0e3, 5.0e2),
        mass_kg: 41_000.0,
        segment: 1,
        segment_propellant_used_kg: 12.5,
    };
    assert_eq!(TruthState::from_start(&s.to_start()), s);
}
