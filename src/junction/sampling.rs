//! Sampling the atmospheric part of a plan: the nodal solution of Eq. 5.5 interpolated
//! linearly in time to every second (and tau_1 and every staging time inside the
//! atmospheric phase), the body axis from the optimality
//! condition (Eq. 3.32) at each sample.

use super::{AscentPlan, JunctionInput};
use crate::endo::bvp::split;
use crate::truth::observables::ProfileRow;
use crate::vacuum::profile::{SteeringPoint, SAME_INSTANT_S};
use nalgebra::Vector3;

/// Rows and steering points on [tau0, tau_1] (tau0 = 0 from lift-off; the row at tau_1
/// included), at the multiples of `step_s` and at tau0.
pub fn sample(
    plan: &AscentPlan,
    input: &JunctionInput,
    step_s: f64,
) -> (Vec<ProfileRow>, Vec<SteeringPoint>) {
    let ctx = &input.vacuum.rows;
    let sc = plan.model.scales();
    let (tau0, tau1) = (plan.boundary.tau0, plan.boundary.tau1);
    let (t0_s, t1_s) = (sc.time_s(tau0), sc.time_s(tau1));
    let first = (t0_s / step_s).floor() as usize;
    // A multiple of step_s within SAME_INSTANT_S of tau_1 is tau_1 (one row, not two).
    let count = ((t1_s - SAME_INSTANT_S) / step_s).ceil() as usize;
    let mut times: Vec<f64> = (first..=count)
        .map(|k| {
            if k == count {
                t1_s
            } else {
                (k as f64 * step_s).max(t0_s)
            }
        })
        .collect();
    // A row at every staging inside the atmospheric phase (the grid has a node there).
    let events = crate::junction::staging_events(&plan.model);
    times.extend(
        events
            .iter()
            .map(|&tau| sc.time_s(tau))
            .filter(|&t| t > t0_s && t < t1_s),
    );
    times.sort_by(f64::total_cmp);
    times.dedup_by(|b, a| *b - *a <= SAME_INSTANT_S);
    let mut rows = Vec::with_capacity(times.len());
    let mut steer = Vec::with_capacity(times.len());
    // Each sample's optimal-axis search starts from the last sample's body axis.
    let mut seed: Option<Vector3<f64>> = None;
    for t_s in times {
        let tau = sc.time_nd(t_s);
        let y = plan.node_at(tau);
        let (x, _) = split(&y);
        let a = plan.model.aero_state_near(tau, &y, seed.as_ref());
        seed = Some(a.body_axis);
        let r = sc.pos_m(&Vector3::new(x[0], x[1], x[2]));
        let v = sc.vel_mps(&Vector3::new(x[3], x[4], x[5]));
        let thrust_n = a.thrust_g0 * a.mass_kg * sc.accel_mps2;
        let phase = &input.endo.vehicle.segments[a.segment].name;
        rows.push(ctx.row(
            t_s,
            phase,
            &r,
            &v,
            a.mass_kg,
            a.throttle,
            thrust_n,
            &a.body_axis,
        ));
        steer.push(SteeringPoint {
            t_s,
            body_axis: a.body_axis,
            throttle: a.throttle,
        });
    }
    (rows, steer)
}
