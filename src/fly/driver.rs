//! The closed-loop driver: guidance cycles of re-planning and truth flight (module docs
//! of [`super`] give the rules).

use super::cutoff::{CycleSteering, EnergyCutoff};
use super::error::FlyError;
use super::plan::GuidancePlan;
use super::record::{CutoffReason, CycleRecord, FlightEvent, FlightEventKind};
use super::replanner::{FlightState, Replanner};
use crate::mission::{CutoffRule, Mission};
use crate::truth::{
    start_state, EventKind, Phase, Sample, TruthEvent, TruthModel, TruthSettings, TruthState,
};
use std::time::Instant;

/// Most guidance cycles of one flight (a guard against a plan that never ends).
pub const MAX_CYCLES: usize = 100_000;

/// A flown closed-loop ascent.
#[derive(Debug, Clone)]
pub struct Flight {
    /// Truth samples at every multiple of the sample interval and at every event, in
    /// strictly increasing time (of two samples at one time, the later one is kept).
    pub samples: Vec<Sample>,
    pub events: Vec<FlightEvent>,
    pub cycles: Vec<CycleRecord>,
    pub final_state: TruthState,
    pub cutoff: CutoffReason,
    /// The cut-off rule in force: `Time` also when the mission asked for `Energy` but the
    /// target does not fix a*.
    pub cutoff_rule: CutoffRule,
    /// When re-planning stopped.
    pub endgame_t_s: Option<f64>,
    /// The plan flown at the end.
    pub last_plan: GuidancePlan,
}

/// Progress of one stretch of flight.
enum Stretch {
    Continue,
    Done(CutoffReason),
}

struct Flier<'a> {
    mission: &'a Mission,
    model: TruthModel,
    now: FlightState,
    cutoff: Option<EnergyCutoff>,
    last_segment: usize,
    samples: Vec<Sample>,
    events: Vec<FlightEvent>,
    cycle: usize,
}

/// Fly `mission` in closed loop: at every cycle the first of `replanners` that handles
/// the state re-plans.
pub fn fly(mission: &Mission, replanners: &mut [Box<dyn Replanner>]) -> Result<Flight, FlyError> {
    let g = &mission.guidance;
    let settings = TruthSettings {
        q_limit: mission.endo.q_limit,
        ..TruthSettings::default()
    };
    let model = TruthModel::from_mission(mission, settings).map_err(FlyError::Model)?;
    let cutoff = match g.cutoff {
        CutoffRule::Energy => EnergyCutoff::for_mission(mission),
        CutoffRule::Time => None,
    };
    let mut f = Flier {
        mission,
        model,
        now: FlightState {
            state: start_state(mission),
            coasting: false,
        },
        cutoff,
        last_segment: mission.vehicle.segments.len().saturating_sub(1),
        samples: Vec::new(),
        events: Vec::new(),
        cycle: 0,
    };
    let t0 = f.now.state.t_s;
    let mut plan: Option<GuidancePlan> = None;
    let mut cycles = Vec::new();
    let mut endgame_t_s = None;
    for k in 0..MAX_CYCLES {
        f.cycle = k;
        let t = f.now.state.t_s;
        if endgame_t_s.is_none() {
            if let Some(p) = &plan {
                if p.final_t_s() - t <= g.endgame_s {
                    endgame_t_s = Some(t);
                    f.event(FlightEventKind::EndGame);
                }
            }
        }
        if endgame_t_s.is_none() {
            let has_plan = plan.is_some();
            if let Some(r) = replanners.iter_mut().find(|r| r.handles(&f.now, has_plan)) {
                let clock = Instant::now();
                let result = r.replan(&f.now, plan.as_ref());
                let solve_ms = clock.elapsed().as_secs_f64() * 1e3;
                let (stats, converged) = match result {
                    Ok(rp) => {
                        plan = Some(rp.plan);
                        (rp.stats, true)
                    }
                    Err(fail) if plan.is_none() => {
                        return Err(FlyError::NoPlan {
                            cycle: k,
                            t_s: t,
                            solver: r.name().to_string(),
                            message: fail.message,
                        })
                    }
                    Err(fail) => (fail.stats, false),
                };
                cycles.push(CycleRecord {
                    cycle: k,
                    time_s: t,
                    phase: f.phase_name(),
                    solver: r.name().to_string(),
                    iterations: stats.iterations,
                    residual: stats.residual,
                    solve_ms,
                    converged,
                    endo_iterations: stats.endo_iterations,
                    ams_iterations: stats.ams_iterations,
                    t_go_s: plan.as_ref().map_or(f64::NAN, |p| p.final_t_s() - t),
                });
            }
        }
        let Some(p) = plan.as_ref() else {
            // Only before the first plan: a failed first solve returned above.
            return Err(FlyError::NoPlan {
                cycle: k,
                t_s: t,
                solver: "none".into(),
                message: "no re-planner handles the start state".into(),
            });
        };
        let t_next = t0 + (k + 1) as f64 * g.cycle_s;
        if let Stretch::Done(reason) = f.fly_to(t_next, p)? {
            return Ok(Flight {
                samples: f.samples,
                events: f.events,
                cycles,
                final_state: f.now.state,
                cutoff: reason,
                cutoff_rule: if f.cutoff.is_some() {
                    CutoffRule::Energy
                } else {
                    CutoffRule::Time
                },
                endgame_t_s,
                last_plan: p.clone(),
            });
        }
    }
    Err(FlyError::TooLong {
        cycles: MAX_CYCLES,
        t_s: f.now.state.t_s,
    })
}

/// Closer to a cycle boundary than this (s), the boundary counts as reached.
const BOUNDARY_TOL_S: f64 = 1e-9;

impl Flier<'_> {
    fn event(&mut self, kind: FlightEventKind) {
        self.event_at(self.now.state.t_s, kind);
    }

    fn event_at(&mut self, t_s: f64, kind: FlightEventKind) {
        self.events.push(FlightEvent { t_s, kind });
    }

    fn phase_name(&self) -> String {
        let segs = &self.mission.vehicle.segments;
        match segs.get(self.now.state.segment) {
            Some(_) if self.now.coasting => "coast".into(),
            Some(s) => s.name.clone(),
            None => "spent".into(),
        }
    }

    fn truth_error(&self, source: crate::truth::TruthError) -> FlyError {
        FlyError::Truth {
            cycle: self.cycle,
            t_s: self.now.state.t_s,
            source,
        }
    }

    /// Fly the plan from the current state to `t_next`, or to the final cut-off.
    fn fly_to(&mut self, t_next: f64, plan: &GuidancePlan) -> Result<Stretch, FlyError> {
        while t_next - self.now.state.t_s > BOUNDARY_TOL_S {
            let t = self.now.state.t_s;
            let seg = self.now.state.segment;
            if seg >= self.mission.vehicle.segments.len() {
                return Ok(Stretch::Done(CutoffReason::Depletion));
            }
            if self.now.coasting {
                let t_ign = plan.coast_before(seg).unwrap_or(t);
                if t_ign - t > BOUNDARY_TOL_S {
                    let until = t_ign.min(t_next);
                    self.run(Phase::Coast { until_t_s: until }, plan)?;
                    if until < t_ign {
                        continue;
                    }
                }
                self.now.coasting = false;
                self.event(FlightEventKind::Ignition { segment: seg });
                continue;
            }
            let last = seg == self.last_segment;
            let mut stop = t_next;
            let timed = last && self.cutoff.is_none();
            if timed {
                if plan.final_t_s() - t <= BOUNDARY_TOL_S {
                    return Ok(self.cut_off(seg, CutoffReason::Time));
                }
                stop = stop.min(plan.final_t_s());
            }
            let events = self.run(
                Phase::Burn {
                    segment: seg,
                    cutoff_t_s: Some(stop),
                },
                plan,
            )?;
            for TruthEvent { t_s, kind, .. } in events {
                match kind {
                    EventKind::Burnout { segment } => {
                        self.event_at(t_s, FlightEventKind::Burnout { segment });
                        if segment == self.last_segment {
                            return Ok(self.cut_off(segment, CutoffReason::Depletion));
                        }
                    }
                    EventKind::Jettison { segment, mass_kg } => {
                        self.event_at(t_s, FlightEventKind::Jettison { segment, mass_kg })
                    }
                    EventKind::CutoffCondition { segment } => {
                        return Ok(self.cut_off(segment, CutoffReason::Energy))
                    }
                    EventKind::Cutoff { segment } if timed && stop == plan.final_t_s() => {
                        return Ok(self.cut_off(segment, CutoffReason::Time))
                    }
                    EventKind::Cutoff { .. } | EventKind::CoastEnd => {}
                }
            }
            let next = self.now.state.segment;
            if next != seg {
                if plan.coast_before(next).is_some() {
                    self.now.coasting = true;
                    self.event(FlightEventKind::CoastStart { segment: next });
                } else {
                    self.event(FlightEventKind::Ignition { segment: next });
                }
            }
        }
        Ok(Stretch::Continue)
    }

    fn cut_off(&mut self, segment: usize, reason: CutoffReason) -> Stretch {
        self.event(FlightEventKind::Cutoff { segment, reason });
        Stretch::Done(reason)
    }

    /// Fly one phase; keep its samples and return the truth's events.
    fn run(&mut self, phase: Phase, plan: &GuidancePlan) -> Result<Vec<TruthEvent>, FlyError> {
        let mut steering = CycleSteering {
            plan: &*plan.steering,
            cutoff: self.cutoff,
            cutoff_segment: self.last_segment,
        };
        let traj = self
            .model
            .fly(&self.now.state, &[phase], &mut steering)
            .map_err(|e| self.truth_error(e))?;
        for s in traj.samples {
            if self.samples.last().is_some_and(|l| l.t_s >= s.t_s) {
                self.samples.pop();
            }
            self.samples.push(s);
        }
        self.now.state = traj.final_state;
        Ok(traj.events)
    }
}
