//! The path constraints inside the plan (issue: the q-limit acts in the planner's own
//! dynamics): the throttle flown along the planned atmospheric trajectory under the
//! dynamic-pressure law (Eqs. 3.39-3.42) and the axial limit (Eq. 3.37), fed back as the
//! prescribed throttle history of the next plan until it settles. The first stage then
//! burns longer: tau_1 follows from the throttle (docs/model.md, Sec. 6).
//!
//! The law is evaluated by the truth model's own throttle code with nominal settings
//! (no off-nominal scales, no wind), so the plan and the flight use one implementation.

use crate::endo::bvp::Half;
use crate::endo::problem::ThrustHistory;
use crate::junction::homotopy::COARSE_NODES;
use crate::junction::{
    plan_from_liftoff, plan_in_flight, plan_with_history, AscentPlan, InFlightStart, JunctionError,
    JunctionInput, JunctionOptions,
};
use crate::mission::guidance_y_axis;
use crate::mission::{Mission, TruthOptions};
use crate::model::atmosphere::Atmosphere;
use crate::model::frames::{AeroFrame, FrameError};
use crate::model::planet::Planet;
use crate::model::vehicle::Vehicle;
use crate::solver::diagnostics;
use crate::truth::{
    start_state, Command, Phase, SteeringTable, TruthModel, TruthSettings, TruthState,
};
use nalgebra::Vector3;

/// Largest change of the throttle samples at convergence. The throttle flights (truth
/// model at `truth.rel_tol` = 1e-10) put a noise floor of about 2e-7 under the change
/// (ch7-m1 guess 1 with FD stagnated at 1.2-2.7e-7 for five updates with 1e-7); settling
/// to 1e-6 instead moves m(tau_f) by 2e-5 kg and tau_1 by 6e-6 s (Missions 3 and 5 at
/// 185.2 km, against 1e-7) and saves one re-plan on most missions.
pub const THROTTLE_TOLERANCE: f64 = 1e-6;
/// Sample interval (s) of the throttle flights. The plan's throttle is piecewise linear
/// through the samples, so they must follow the transient after the q limit's onset
/// (q' = (q_max - q) / delta, delta = 1 s: the throttle falls from 1 to 0.7 in ~4 s) and
/// put the kinks where the limit starts and ends within a fraction of a second. Mission 3
/// at 185.2 km with FD (100 nodes, mean throttle per interval), open-loop truth check at
/// tau_1 and at insertion: 1 s: 27 m / 0.30 m/s, dr -261 m; 0.5 s: 6.5 m / 0.082 m/s,
/// dr -41 m; 0.25 s: 2.7 m / 0.048 m/s, dr 1.1 m, dV 0.032 m/s; 0.1 and 0.05 s the same
/// within 5 m and 3 mm/s (what is left is the grid's own error: 2.2 m / 0.021 m/s at
/// 400 nodes).
pub const THROTTLE_SAMPLE_INTERVAL_S: f64 = 0.25;
/// Most re-plans with an updated throttle history.
pub const MAX_THROTTLE_UPDATES: usize = 60;
/// Largest change of any throttle sample in one update: the history moves towards what
/// the laws give in steps (a continuation), so each re-plan starts near the last one.
/// A re-plan that fails is retried from the last plan with half the step, down to
/// [`MIN_THROTTLE_STEP`]; a success doubles it again, up to this. 0.3 measured best of
/// 0.1, 0.3 and 1 (no limit) on Missions 3-5 at 185.2 and 485.2 km (FD Newton iterations
/// of the whole plan: 587, 483, 495).
pub const MAX_THROTTLE_STEP: f64 = 0.3;
/// Smallest throttle step before the continuation gives up.
pub const MIN_THROTTLE_STEP: f64 = 0.1 / 64.0;
/// Junction tolerance of an intermediate re-plan per unit of the throttle step it follows
/// (never below the mission's tolerance): a plan whose throttle history is about to move
/// by d needs its junction closed only to ~0.1 d, so the throttle and junction fixed
/// points converge together instead of one inside the other. The plan returned at
/// convergence is re-solved to the mission's tolerance if it was looser, so the result is
/// the same to that tolerance. Measured on Missions 3-5 at 185.2 and 485.2 km (FD Newton
/// iterations of the six plans): 1e-3: 455, 1e-2: 384, 1e-1: 363, 1: 355 with more
/// throttle flights; final masses within 1e-5 kg of each other.
pub const REPLAN_TOLERANCE_PER_THROTTLE_STEP: f64 = 3e-2;
/// The atmospheric solves of an intermediate re-plan stop at this fraction of its junction
/// tolerance ([`JunctionOptions::endo_floor`]); the plan returned is re-solved at the
/// mission's tolerances. Mission 3 at 185.2 km: FD 373M -> 365M instructions, FPI
/// 1.01e9 -> 0.85e9; the 48 robustness cases take the same 216 throttle updates (1e-2:
/// 240, as the looser plans' error reaches the throttle samples).
pub const ENDO_FLOOR_PER_JUNCTION_TOLERANCE: f64 = 1e-3;

/// The truth model that evaluates the throttle laws, from the mission once: its planet,
/// atmosphere, vehicle, guidance frame and aerodynamic frame, with nominal settings (no
/// off-nominal scale, no density profile, no wind) and the mission's `[truth]`
/// integration tolerances.
#[derive(Debug, Clone)]
pub struct ThrottleLaw {
    planet: Planet,
    atmosphere: Atmosphere,
    vehicle: Vehicle,
    nominal: TruthOptions,
    y_g: Result<Vector3<f64>, FrameError>,
    aero_frame: AeroFrame,
    /// The state the throttle flights from lift-off start at ([`start_state`]).
    start: TruthState,
}

impl ThrottleLaw {
    /// The law of `mission`.
    pub fn from_mission(mission: &Mission) -> Self {
        Self {
            planet: mission.planet,
            atmosphere: mission.atmosphere,
            vehicle: mission.vehicle.clone(),
            nominal: mission.truth.nominal(),
            y_g: guidance_y_axis(mission),
            aero_frame: mission.aero_frame,
            start: start_state(mission),
        }
    }

    /// The mission's `truth.rel_tol`.
    pub fn rel_tol(&self) -> f64 {
        self.nominal.rel_tol
    }

    /// The truth model of the law, integrated to the relative tolerance `rel_tol`.
    fn model(&self, rel_tol: f64) -> Result<TruthModel, JunctionError> {
        let nominal = TruthOptions {
            rel_tol,
            ..self.nominal.clone()
        };
        let y_g = self.y_g?;
        Ok(TruthModel::new(
            self.planet,
            self.atmosphere,
            self.vehicle.clone(),
            nominal,
            y_g,
            TruthSettings {
                sample_interval_s: THROTTLE_SAMPLE_INTERVAL_S,
                ..TruthSettings::default()
            },
        )?
        .with_aero_frame(self.aero_frame))
    }
}

/// Throttle samples (tau_i, eta_i) the laws give when the plan's atmospheric steering is
/// flown: the truth model with nominal settings (no off-nominal scales, no wind) flies the
/// plan's body axis from lift-off to the end of the atmospheric segments with the q and
/// axial laws acting, and the throttle it flies is sampled every
/// [`THROTTLE_SAMPLE_INTERVAL_S`] and at the events.
/// (Evaluating the laws at the plan's own nodes instead does not settle: the q law's gain
/// 1/delta turns a small q error of the plan into a full throttle swing.) The flight's
/// relative tolerance is `rel_tol` (the mission's `truth.rel_tol`, or
/// [`LOOSE_FLIGHT_REL_TOL`] early in the throttle fixed point).
pub fn throttle_samples(
    input: &JunctionInput,
    plan: &AscentPlan,
    rel_tol: f64,
) -> Result<(Vec<f64>, Vec<f64>), JunctionError> {
    throttle_samples_from(input, plan, &input.law.start, rel_tol)
}

/// Relative tolerance of the throttle flights while the throttle is still far from settled
/// (no change measured yet, or the last one above [`LOOSE_FLIGHT_CHANGE`]): their samples
/// only set the next step. At 1e-8 (mission default 1e-10) a flight of Mission 3 needs
/// half the right-hand sides. Their samples differ from those of a flight at 1e-10 by up
/// to ~3e-6 (ch7-m3 guess 9 with FPI), so with a threshold of 1e-4 a loose flight's error
/// survived into the last update and cost an extra one on all eight ch7-m3 FPI cases;
/// at 1e-2 the robustness cases take the same 216 updates as with tight flights only.
pub const LOOSE_FLIGHT_REL_TOL: f64 = 1e-8;
/// A throttle change above which the next flight runs at [`LOOSE_FLIGHT_REL_TOL`].
pub const LOOSE_FLIGHT_CHANGE: f64 = 1e-2;

/// [`throttle_samples`] with the flight starting from `from` (an in-flight re-plan: the
/// current state, on the plan's grid from its tau0).
pub fn throttle_samples_from(
    input: &JunctionInput,
    plan: &AscentPlan,
    from: &TruthState,
    rel_tol: f64,
) -> Result<(Vec<f64>, Vec<f64>), JunctionError> {
    let law = input.law.model(rel_tol)?;
    let vehicle = &input.endo.vehicle;
    let sc = plan.model.scales();
    let law = law.with_breakpoints(
        (0..plan.nodes.len())
            .map(|i| sc.time_s(plan.boundary.tau(i)))
            .collect(),
    );
    let rows: Vec<(f64, Vector3<f64>, f64)> = plan
        .nodes
        .iter()
        .enumerate()
        .map(|(i, y)| {
            let tau = plan.boundary.tau(i);
            (sc.time_s(tau), plan.model.body_axis(tau, y).0, 1.0)
        })
        .collect();
    let table = SteeringTable::new(&rows)?;
    let eta0 = vehicle.limits.nominal;
    let mut steer = |t: f64, _s: &TruthState| Command {
        throttle: eta0,
        ..table.at(t)
    };
    let phases: Vec<Phase> = (from.segment..vehicle.first_vacuum_segment())
        .map(|segment| Phase::Burn {
            segment,
            cutoff_t_s: None,
        })
        .collect();
    let flight = law.fly(from, &phases, &mut steer)?;
    diagnostics().event("throttle", format_args!("flight: {:?}", flight.stats));
    let mut taus: Vec<f64> = Vec::with_capacity(flight.samples.len());
    let mut etas: Vec<f64> = Vec::with_capacity(flight.samples.len());
    for s in &flight.samples {
        let tau = sc.time_nd(s.t_s);
        if taus.last().is_some_and(|&t| tau <= t + 1e-12) || s.segment.is_none() {
            continue;
        }
        taus.push(tau);
        etas.push(s.throttle.clamp(1e-6, 1.0));
    }
    Ok((taus, etas))
}

/// Plan from lift-off with the path constraints inside the plan (when `endo.q_limit`),
/// re-planning with the throttle the laws give until it changes by less than
/// [`THROTTLE_TOLERANCE`]. Returns the plan and the number of throttle updates.
pub fn plan_with_path_constraints(
    input: &JunctionInput,
    opts: &JunctionOptions,
) -> Result<(AscentPlan, usize), JunctionError> {
    if !input.q_limit {
        return Ok((plan_from_liftoff(input, opts)?, 0));
    }
    // The full-throttle plan only gives the first throttle samples, and the first update
    // moves them by up to MAX_THROTTLE_STEP: its junction is closed to that step's
    // tolerance, and it is solved on the coarse grid of the mesh continuation
    // (COARSE_NODES intervals; the grid moves x(tau_1) by far less than that tolerance:
    // Mission 3's first junction jump is 7.535e-2 at 40 intervals, 7.541e-2 at 100). The
    // cold start's direct solve converges there where on the mission's grid it may stall
    // first (Mission 3 at 185.2 km with FD: 11 iterations at 40 intervals against a failed
    // direct attempt and the mesh continuation at 100; the whole plan 35 % fewer
    // instructions); the first update starts the mission's grid from it.
    let first = JunctionOptions {
        tolerance: opts
            .tolerance
            .max(REPLAN_TOLERANCE_PER_THROTTLE_STEP * MAX_THROTTLE_STEP),
        ..*opts
    };
    let coarse_nodes = COARSE_NODES.min(input.endo.nodes / 2);
    let plan = if coarse_nodes >= 2 {
        let mut coarse = input.clone();
        coarse.endo.nodes = coarse_nodes;
        plan_from_liftoff(&coarse, &first)?
    } else {
        plan_from_liftoff(input, &first)?
    };
    settle(input, opts, plan, first.tolerance)
}

/// [`plan_with_path_constraints`] from a full-throttle plan already made
/// ([`plan_from_liftoff`] with `opts`), so a caller that needs that plan as well (the
/// cold-start matrix of `ascent robustness`) does not solve it twice.
pub fn constrain_cold_plan(
    input: &JunctionInput,
    opts: &JunctionOptions,
    cold: AscentPlan,
) -> Result<(AscentPlan, usize), JunctionError> {
    if !input.q_limit {
        return Ok((cold, 0));
    }
    settle(input, opts, cold, opts.tolerance)
}

/// Re-plan the rest of the ascent from the in-flight state `now` (Sec. 6.3), before tau_1,
/// warm-started from `flown` (the plan being flown): the throttle history re-based on the
/// flight ([`ThrustHistory::rebased`]: the masses are the flight's). With the path
/// constraints inside the plan, the throttle after `now` is what the laws give flying
/// `flown`'s steering from `now` (one update per guidance cycle: the cycles carry the
/// throttle fixed point on, so a cycle re-plans once instead of iterating it to
/// [`THROTTLE_TOLERANCE`]). Returns the plan and the number of throttle updates (0 or 1).
pub fn replan_in_flight(
    input: &JunctionInput,
    opts: &JunctionOptions,
    flown: &AscentPlan,
    now: &TruthState,
) -> Result<(AscentPlan, usize), JunctionError> {
    let sc = flown.model.scales();
    let tau0 = sc.time_nd(now.t_s);
    let r = sc.pos_nd(&now.position_m);
    let v = sc.vel_nd(&now.velocity_mps);
    let start = InFlightStart {
        tau0,
        x0: Half::from_column_slice(&[r.x, r.y, r.z, v.x, v.y, v.z]),
    };
    let hist = flown.model.history();
    let (later, updates): (Vec<(f64, f64)>, usize) = if input.q_limit {
        let (taus, etas) = throttle_samples_from(input, flown, now, input.law.rel_tol())?;
        (taus.into_iter().zip(etas).collect(), 1)
    } else {
        let (t, e) = hist.samples();
        (t.iter().copied().zip(e.iter().copied()).collect(), 0)
    };
    let eta_now = later
        .iter()
        .find(|(t, _)| *t >= tau0 - 1e-12)
        .map_or(hist.throttle(tau0), |&(_, e)| e);
    let (history, _) = rebase(input, now, tau0, eta_now, &later)?;
    let plan = plan_in_flight(input, history, opts, flown, &start)?;
    Ok((plan, updates))
}

fn rebase(
    input: &JunctionInput,
    now: &TruthState,
    tau0: f64,
    eta_now: f64,
    later: &[(f64, f64)],
) -> Result<(ThrustHistory, f64), JunctionError> {
    ThrustHistory::rebased(
        &input.endo,
        tau0,
        now.segment,
        now.segment_propellant_used_kg,
        eta_now,
        later,
    )
    .map_err(JunctionError::from)
}

/// The throttle fixed point from lift-off: fly `plan`'s steering under the laws, step the
/// prescribed throttle towards what they give, re-plan, until it settles.
/// `plan_tolerance` is the junction tolerance `plan` was solved to; intermediate re-plans
/// are solved to [`REPLAN_TOLERANCE_PER_THROTTLE_STEP`] times the throttle step (never
/// below `last`, the tolerance of the plan returned).
fn settle(
    input: &JunctionInput,
    opts: &JunctionOptions,
    mut plan: AscentPlan,
    mut plan_tolerance: f64,
) -> Result<(AscentPlan, usize), JunctionError> {
    // Below the mission's tolerance if need be: the throttle samples move by far more than
    // the error of x(tau_1) (the q law's gain), so settling them to THROTTLE_TOLERANCE
    // needs plans closed to a fraction of it.
    let last = JunctionOptions {
        tolerance: opts
            .tolerance
            .min(REPLAN_TOLERANCE_PER_THROTTLE_STEP * THROTTLE_TOLERANCE),
        ..*opts
    };
    let mut updated = false;
    let mut max_step = MAX_THROTTLE_STEP;
    let mut last_change = f64::INFINITY;
    let mut k = 0;
    while k < MAX_THROTTLE_UPDATES {
        let loose_flight = last_change > LOOSE_FLIGHT_CHANGE;
        let rel_tol = if loose_flight {
            input.law.rel_tol().max(LOOSE_FLIGHT_REL_TOL)
        } else {
            input.law.rel_tol()
        };
        let (taus, etas) = throttle_samples(input, &plan, rel_tol)?;
        // The throttle the plan flew, at the new samples.
        let flown: Vec<f64> = taus
            .iter()
            .map(|&t| plan.model.history().throttle(t))
            .collect();
        let change = if updated {
            flown
                .iter()
                .zip(&etas)
                .map(|(f, e)| (f - e).abs())
                .fold(0.0, f64::max)
        } else {
            f64::INFINITY
        };
        let settled = change < THROTTLE_TOLERANCE
            || (!updated && etas.iter().all(|&e| e >= input.endo.vehicle.limits.nominal));
        // A loose flight does not decide convergence: fly again at the mission's tolerance.
        if settled && loose_flight {
            last_change = 0.0;
            continue;
        }
        last_change = change;
        if settled {
            if plan_tolerance > last.tolerance {
                let hist = plan.model.history().clone();
                plan = plan_with_history(input, hist, &last, Some(&plan))?;
            }
            return Ok((plan, k));
        }
        // The flown throttle moved towards the laws' value.
        let stepped: Vec<f64> = flown
            .iter()
            .zip(&etas)
            .map(|(&f, &e)| f + (e - f).clamp(-max_step, max_step))
            .collect();
        let applied = flown
            .iter()
            .zip(&stepped)
            .map(|(f, s)| (s - f).abs())
            .fold(0.0, f64::max);
        let (hist, _) = ThrustHistory::from_samples(&input.endo, &taus, &stepped)?;
        let tolerance = last
            .tolerance
            .max(REPLAN_TOLERANCE_PER_THROTTLE_STEP * applied);
        let loose = JunctionOptions {
            tolerance,
            endo_floor: ENDO_FLOOR_PER_JUNCTION_TOLERANCE * tolerance,
            ..*opts
        };
        k += 1;
        diagnostics().iteration("throttle", k, change);
        diagnostics().event(
            "throttle",
            format_args!(
                "update {k}: change {change:.3e}, step {max_step:.4}, junction tolerance {:.1e}",
                loose.tolerance
            ),
        );
        match plan_with_history(input, hist, &loose, Some(&plan)) {
            Ok(next) => {
                plan = next;
                plan_tolerance = loose.tolerance;
                updated = true;
                max_step = (2.0 * max_step).min(MAX_THROTTLE_STEP);
            }
            Err(e) if max_step / 2.0 < MIN_THROTTLE_STEP => {
                return Err(JunctionError::ThrottleUpdate {
                    update: k,
                    step: max_step,
                    source: Box::new(e),
                })
            }
            Err(_) => max_step /= 2.0,
        }
    }
    Err(JunctionError::ThrottleNotSettled {
        updates: MAX_THROTTLE_UPDATES,
    })
}
