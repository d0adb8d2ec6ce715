//! One run of a campaign: draw, fly, classify. Every way a run can end is a row: a
//! guidance failure, a truth crash, the time cap or a panic inside the solvers.

use super::draw::draw_truth;
use crate::fly::{fly_truth, replanners, FlyError};
use crate::mission::Mission;
use crate::output::campaign_row::{RunOutcome, RunRow};
use crate::output::flight::FlightSummary;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

/// Run `run` of the campaign (seed, mission) with a wall-clock cap.
pub fn fly_run(mission: &Mission, seed: u64, run: u64, cap: Option<Duration>) -> RunRow {
    let clock = Instant::now();
    let draw = draw_truth(mission, &mission.dispersions, seed, run);
    let deadline = cap.map(|c| clock + c);
    let flown = catch_unwind(AssertUnwindSafe(|| {
        let mut rp = replanners(mission);
        fly_truth(mission, &draw.truth, &mut rp, deadline)
    }));
    let mut row = RunRow {
        run,
        outcome: RunOutcome::GuidanceFailure,
        reason: String::new(),
        drawn: draw.values,
        delta_r_m: None,
        delta_v_mps: None,
        delta_gamma_deg: None,
        delta_i_deg: None,
        delta_e: None,
        delta_omega_deg: None,
        final_mass_kg: None,
        reserve_kg: None,
        peak_q_pa: None,
        peak_axial_g: None,
        cutoff: None,
        cutoff_t_s: None,
        cycles: None,
        failed_cycles: None,
        wall_s: 0.0,
    };
    match flown {
        Ok(Ok(flight)) => {
            let s = FlightSummary::flown(mission, &draw.truth.vehicle, &flight);
            let o = &s.outcome;
            row.outcome = if o.orbit_reached {
                RunOutcome::OrbitReached
            } else {
                RunOutcome::Missed
            };
            if !o.orbit_reached {
                row.reason = o
                    .largest_error
                    .as_ref()
                    .map_or(String::new(), |c| format!("largest error {}", c.describe()));
            }
            let e = &s.errors;
            row.delta_r_m = Some(e.delta_r_m);
            row.delta_v_mps = Some(e.delta_v_mps);
            row.delta_gamma_deg = Some(e.delta_gamma_deg);
            row.delta_i_deg = Some(e.delta_i_deg);
            row.delta_e = Some(e.delta_e);
            row.delta_omega_deg = e.delta_omega_deg;
            row.final_mass_kg = Some(s.final_mass_kg);
            row.reserve_kg = Some(o.reserve_kg);
            row.peak_q_pa = Some(s.peaks.q_pa);
            row.peak_axial_g = Some(s.peaks.axial_accel_g);
            row.cutoff = serde_json::to_value(o.cutoff_reason)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string));
            row.cutoff_t_s = Some(s.cutoff.t_s);
            row.cycles = Some(s.cycles.count);
            row.failed_cycles = Some(o.failed_cycles);
        }
        Ok(Err(e)) => {
            row.outcome = match e {
                FlyError::NoPlan { .. } => RunOutcome::GuidanceFailure,
                FlyError::TimeCap { .. } => RunOutcome::TimeCap,
                FlyError::Truth { .. } | FlyError::Model(_) | FlyError::TooLong { .. } => {
                    RunOutcome::FlightFailure
                }
            };
            row.reason = e.to_string();
        }
        Err(panic) => {
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown".into());
            row.outcome = RunOutcome::GuidanceFailure;
            row.reason = format!("panic: {msg}");
        }
    }
    row.wall_s = clock.elapsed().as_secs_f64();
    row
}
