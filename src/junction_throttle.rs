//! The path constraints inside the plan (issue: the q-limit acts in the planner's own
//! dynamics): the throttle flown along the planned atmospheric trajectory under the
//! dynamic-pressure law (Eqs. 3.39-3.42) and the axial limit (Eq. 3.37), fed back as the
//! prescribed throttle history of the next plan until it settles. The first stage then
//! burns longer: tau_1 follows from the throttle (MODEL.md).
//!
//! The law is evaluated by the truth model's own throttle code with nominal settings
//! (no off-nominal scales, no wind), so the plan and the flight use one implementation.

use crate::endo::bvp::split;
use crate::endo::model::ThrustHistory;
use crate::junction::{
    plan_from_liftoff, plan_with_history, AscentPlan, JunctionError, JunctionOptions,
};
use crate::mission::{Mission, TruthOptions};
use crate::truth::{guidance_y_axis, Command, TruthModel, TruthSettings, TruthState};
use nalgebra::Vector3;

/// Largest change of the throttle samples at convergence.
pub const THROTTLE_TOLERANCE: f64 = 1e-7;
/// Most re-plans with an updated throttle history.
pub const MAX_THROTTLE_UPDATES: usize = 60;
/// Largest change of any throttle sample in one update: the history moves towards what
/// the laws give in steps (a continuation), so each re-plan starts near the last one.
pub const MAX_THROTTLE_STEP: f64 = 0.1;

/// Throttle samples (tau_i, eta_i) the laws give along a plan's atmospheric nodes.
pub fn throttle_samples(
    mission: &Mission,
    plan: &AscentPlan,
) -> Result<(Vec<f64>, Vec<f64>), JunctionError> {
    let nominal = TruthOptions {
        thrust_scale: 1.0,
        mass_flow_scale: 1.0,
        density_scale: 1.0,
        aero_scale: 1.0,
        wind: None,
        ..mission.truth.clone()
    };
    let y_g = guidance_y_axis(mission).map_err(|e| JunctionError::Model(e.to_string()))?;
    let law = TruthModel::new(
        mission.planet,
        mission.atmosphere,
        mission.vehicle.clone(),
        nominal,
        y_g,
        TruthSettings::default(),
    )
    .map_err(|e| JunctionError::Model(e.to_string()))?
    .with_aero_frame(mission.aero_frame);
    let sc = plan.model.scales();
    let hist = plan.model.history();
    let h = plan.boundary.h();
    let eta0 = mission.vehicle.limits.nominal;
    let mut taus = Vec::with_capacity(plan.nodes.len());
    let mut etas = Vec::with_capacity(plan.nodes.len());
    for (i, y) in plan.nodes.iter().enumerate() {
        let tau = i as f64 * h;
        let (x, _) = split(y);
        let (ub, _) = plan.model.body_axis(tau, y);
        let seg = hist.segment(tau);
        let state = TruthState {
            t_s: sc.time_s(tau),
            position_m: sc.pos_m(&Vector3::new(x[0], x[1], x[2])),
            velocity_mps: sc.vel_mps(&Vector3::new(x[3], x[4], x[5])),
            mass_kg: hist.mass_kg(tau),
            segment: seg,
            segment_propellant_used_kg: 0.0,
        };
        let flow = law
            .flow(
                Some(seg),
                Some(&Command {
                    body_axis_eci: ub,
                    throttle: eta0,
                }),
                &state,
            )
            .map_err(|e| JunctionError::Model(e.to_string()))?;
        taus.push(tau);
        etas.push(flow.throttle.clamp(1e-6, 1.0));
    }
    Ok((taus, etas))
}

/// Plan from lift-off with the path constraints inside the plan (when `endo.q_limit`),
/// re-planning with the throttle the laws give until it changes by less than
/// [`THROTTLE_TOLERANCE`]. Returns the plan and the number of throttle updates.
pub fn plan_with_path_constraints(
    mission: &Mission,
    opts: &JunctionOptions,
) -> Result<(AscentPlan, usize), JunctionError> {
    let mut plan = plan_from_liftoff(mission, opts)?;
    if !mission.endo.q_limit {
        return Ok((plan, 0));
    }
    let mut last: Option<Vec<f64>> = None;
    for k in 0..MAX_THROTTLE_UPDATES {
        let (taus, etas) = throttle_samples(mission, &plan)?;
        let change = last.as_ref().map_or(f64::INFINITY, |l| {
            l.iter()
                .zip(&etas)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        });
        if change < THROTTLE_TOLERANCE
            || (last.is_none() && etas.iter().all(|&e| e >= mission.vehicle.limits.nominal))
        {
            return Ok((plan, k));
        }
        // The throttle the current plan flies at its nodes, moved towards the laws' value.
        let flown: Vec<f64> = taus
            .iter()
            .map(|&t| plan.model.history().throttle(t))
            .collect();
        let stepped: Vec<f64> = flown
            .iter()
            .zip(&etas)
            .map(|(&f, &e)| f + (e - f).clamp(-MAX_THROTTLE_STEP, MAX_THROTTLE_STEP))
            .collect();
        let (hist, _) = ThrustHistory::from_samples(mission, &taus, &stepped)
            .map_err(|e| JunctionError::Model(e.to_string()))?;
        plan = plan_with_history(mission, hist, opts, Some(&plan))?;
        last = Some(etas);
    }
    Err(JunctionError::Model(format!(
        "the planned throttle history did not settle in {MAX_THROTTLE_UPDATES} updates"
    )))
}
