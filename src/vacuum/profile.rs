//! Sampling a solved vacuum plan: states from the analytical arcs (Eqs. 5.66-5.72) at
//! every `step_s` seconds and at every arc end, converted to SI.

use super::costate;
use super::input::VacuumInput;
use super::plan::VacuumPlan;
use super::shooting::Arc;
use crate::truth::observables::ProfileRow;
use nalgebra::Vector3;

/// Two sampled instants closer than this (s) are the same instant.
pub const SAME_INSTANT_S: f64 = 1e-9;

/// One commanded point of the planned steering: time (s), unit body axis (ECI), throttle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeringPoint {
    pub t_s: f64,
    pub body_axis: Vector3<f64>,
    pub throttle: f64,
}

/// Rows of profile.csv and the steering history of the plan.
pub fn sample(
    plan: &VacuumPlan,
    input: &VacuumInput,
    step_s: f64,
) -> (Vec<ProfileRow>, Vec<SteeringPoint>) {
    let setup = &plan.setup;
    let (sc, pb) = (&setup.scales, &setup.problem);
    let ctx = &input.rows;
    let durs = pb.durations(&plan.z);
    let mut rows = Vec::new();
    let mut steer: Vec<SteeringPoint> = Vec::new();
    let mut t0_s = setup.start.time_s;
    let g0 = sc.accel_mps2;
    for (k, arc) in pb.arcs.iter().enumerate() {
        let (x, p) = pb.arc_start(&plan.z, k);
        let d_s = sc.time_s(durs[k]);
        // Samples at the multiples of step_s inside the arc and at its end; a multiple
        // within SAME_INSTANT_S of the end is the end (a whole-second arc whose duration
        // came back from solver units as 110.00000000000001 s has one end, not two).
        let n = (d_s / step_s - SAME_INSTANT_S / step_s).ceil().max(1.0) as usize;
        let phase = match setup.arc_segments[k] {
            Some(s) => input.vehicle.segments[s].name.clone(),
            None => "coast".to_string(),
        };
        for i in 0..=n {
            if k > 0 && i == 0 && !rows.is_empty() {
                continue; // the previous arc's end already holds this instant
            }
            let tl_s = if i == n { d_s } else { i as f64 * step_s };
            let tl = sc.time_nd(tl_s);
            let Ok(end) = pb.propagate_arc(k, &x, &p, tl) else {
                continue;
            };
            let r = sc.pos_m(&Vector3::new(end.x[0], end.x[1], end.x[2]));
            let v = sc.vel_mps(&Vector3::new(end.x[3], end.x[4], end.x[5]));
            let ub = costate::p_v(&end.p).normalize();
            let (mass, throttle, thrust_n) = match arc {
                Arc::Burn { thrust, .. } => {
                    let eta = thrust.throttle(tl);
                    (thrust.mass(tl), eta, eta * thrust.force_kg * g0)
                }
                Arc::Coast { .. } => (coast_mass(pb, k, &durs), 0.0, 0.0),
            };
            let row = ctx.row(t0_s + tl_s, &phase, &r, &v, mass, throttle, thrust_n, &ub);
            let point = SteeringPoint {
                t_s: t0_s + tl_s,
                body_axis: ub,
                throttle,
            };
            // An arc of (nearly) zero length ends where it starts: its end replaces the
            // previous sample, so the times stay strictly increasing.
            match steer.last() {
                Some(last) if point.t_s <= last.t_s + SAME_INSTANT_S => {
                    *rows.last_mut().expect("rows and steering in step") = row;
                    *steer.last_mut().expect("non-empty") = point;
                }
                _ => {
                    rows.push(row);
                    steer.push(point);
                }
            }
        }
        t0_s += d_s;
    }
    (rows, steer)
}

/// Mass during a coast: the end mass of the burn before it.
fn coast_mass(pb: &super::shooting::Problem, k: usize, durs: &[f64]) -> f64 {
    match k.checked_sub(1).map(|j| (&pb.arcs[j], durs[j])) {
        Some((Arc::Burn { thrust, .. }, d)) => thrust.mass(d),
        _ => f64::NAN,
    }
}
