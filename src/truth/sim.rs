//! The flight-schedule driver: flies a sequence of burns and coasts from a start state,
//! driving the integrator step by step, and records samples and events.

use super::error::TruthError;
use super::model::TruthModel;
use super::state::{EventKind, Phase, Sample, Trajectory, TruthEvent, TruthState};
use super::steering::Steering;
use super::system::{PhaseSystem, StateScale, EVENT_CUTOFF, EVENT_DEPLETION, EVENT_IMPACT};
use crate::mission::{Mission, Start};
use crate::model::units::Scales;
use crate::numerics::integrate::{Dopri5, IntegrateError, Options, Stats, StopReason};

/// Event-location tolerance (s) for burnout: the root finder's bracket width.
pub const EVENT_TOL_S: f64 = 1e-12;

/// The state a mission starts from: on the pad at t = 0 at rest on the rotating Earth
/// (`Start::Liftoff`), or the given state.
pub fn start_state(mission: &Mission) -> TruthState {
    match &mission.start {
        Start::Liftoff => TruthState {
            t_s: 0.0,
            position_m: mission.site.position_m(&mission.planet),
            velocity_mps: mission.site.velocity_mps(&mission.planet),
            mass_kg: mission.vehicle.liftoff_mass_kg,
            segment: 0,
            segment_propellant_used_kg: 0.0,
        },
        Start::State(s) => TruthState::from_start(s),
    }
}

/// How a phase ended.
enum End {
    Depleted,
    Stopped,
    /// The steering's cut-off condition.
    Condition,
}

struct Recorder {
    samples: Vec<Sample>,
    events: Vec<TruthEvent>,
    stats: Stats,
}

impl TruthModel {
    /// Fly `schedule` from `start` under `steering`. Integration tolerances are
    /// `truth.rel_tol` and `truth.abs_tol` on the scaled state of [`super::system`]
    /// (the mission defaults are 1e-10 and 1e-12: 1e-12 R0 = 6 um in position).
    pub fn fly(
        &self,
        start: &TruthState,
        schedule: &[Phase],
        steering: &mut dyn Steering,
    ) -> Result<Trajectory, TruthError> {
        self.check_start(start)?;
        let scale = StateScale::new(&Scales::new(&self.planet), start.mass_kg);
        let mut st = start.clone();
        let mut rec = Recorder {
            samples: Vec::new(),
            events: Vec::new(),
            stats: Stats::default(),
        };
        let count = self.vehicle.segments.len();
        for (p, phase) in schedule.iter().enumerate() {
            steering.phase_started(p, phase, &st);
            match *phase {
                Phase::Burn {
                    segment,
                    cutoff_t_s,
                } => {
                    if segment >= count {
                        return Err(TruthError::NoSuchSegment {
                            phase: p,
                            segment,
                            count,
                        });
                    }
                    if segment == st.segment + 1 && st.segment_propellant_used_kg > 0.0 {
                        // Moving on from a cut-off segment: it drops its jettison mass now.
                        self.jettison(p, &mut st, &mut rec);
                    } else if segment != st.segment {
                        return Err(TruthError::SegmentOrder {
                            phase: p,
                            segment,
                            expected: st.segment,
                        });
                    }
                    if let Some(tc) = cutoff_t_s {
                        if tc.is_nan() || tc < st.t_s {
                            return Err(TruthError::EndBeforeStart {
                                phase: p,
                                end_t_s: tc,
                                t_s: st.t_s,
                            });
                        }
                    }
                    let left = self.vehicle.segments[segment].propellant_kg
                        - st.segment_propellant_used_kg;
                    let end = if left > 0.0 {
                        self.run(
                            p,
                            Some(segment),
                            cutoff_t_s,
                            scale,
                            &mut st,
                            steering,
                            &mut rec,
                        )?
                    } else {
                        End::Depleted
                    };
                    match end {
                        End::Depleted => {
                            rec.events.push(TruthEvent {
                                t_s: st.t_s,
                                phase: p,
                                kind: EventKind::Burnout { segment },
                            });
                            self.jettison(p, &mut st, &mut rec);
                        }
                        End::Stopped => rec.events.push(TruthEvent {
                            t_s: st.t_s,
                            phase: p,
                            kind: EventKind::Cutoff { segment },
                        }),
                        End::Condition => rec.events.push(TruthEvent {
                            t_s: st.t_s,
                            phase: p,
                            kind: EventKind::CutoffCondition { segment },
                        }),
                    }
                }
                Phase::Coast { until_t_s } => {
                    if until_t_s.is_nan() || until_t_s < st.t_s {
                        return Err(TruthError::EndBeforeStart {
                            phase: p,
                            end_t_s: until_t_s,
                            t_s: st.t_s,
                        });
                    }
                    self.run(p, None, Some(until_t_s), scale, &mut st, steering, &mut rec)?;
                    rec.events.push(TruthEvent {
                        t_s: st.t_s,
                        phase: p,
                        kind: EventKind::CoastEnd,
                    });
                }
            }
        }
        Ok(Trajectory {
            samples: rec.samples,
            events: rec.events,
            final_state: st,
            stats: rec.stats,
        })
    }

    fn check_start(&self, s: &TruthState) -> Result<(), TruthError> {
        let bad = |field, value, expected| {
            Err(TruthError::BadStart {
                field,
                value,
                expected,
            })
        };
        if !s.t_s.is_finite() {
            return bad("t_s", s.t_s, "finite");
        }
        if !(s.mass_kg > 0.0 && s.mass_kg.is_finite()) {
            return bad("mass_kg", s.mass_kg, "range (0, inf)");
        }
        let r = s.position_m.norm();
        if !(r > 0.0 && r.is_finite() && s.velocity_mps.norm().is_finite()) {
            return bad(
                "position_m",
                r,
                "a finite non-zero position and a finite velocity",
            );
        }
        if s.segment > self.vehicle.segments.len() {
            return bad(
                "segment",
                s.segment as f64,
                "at most the number of segments",
            );
        }
        if !(s.segment_propellant_used_kg >= 0.0 && s.segment_propellant_used_kg.is_finite()) {
            return bad(
                "segment_propellant_used_kg",
                s.segment_propellant_used_kg,
                "range [0, inf)",
            );
        }
        Ok(())
    }

    /// Drop the current segment's jettison mass and move on to the next segment.
    fn jettison(&self, phase: usize, st: &mut TruthState, rec: &mut Recorder) {
        let segment = st.segment;
        let mass_kg = self.vehicle.segments[segment].jettison_kg;
        st.mass_kg -= mass_kg;
        st.segment += 1;
        st.segment_propellant_used_kg = 0.0;
        rec.events.push(TruthEvent {
            t_s: st.t_s,
            phase,
            kind: EventKind::Jettison { segment, mass_kg },
        });
    }

    /// Integrate one phase from `st` to `t_end` (or depletion), sampling on the multiples
    /// of the sample interval and at both ends; `st` becomes the end state.
    #[allow(clippy::too_many_arguments)]
    fn run(
        &self,
        phase: usize,
        segment: Option<usize>,
        t_end: Option<f64>,
        scale: StateScale,
        st: &mut TruthState,
        steering: &mut dyn Steering,
        rec: &mut Recorder,
    ) -> Result<End, TruthError> {
        let mut sys = PhaseSystem {
            model: self,
            steering,
            phase,
            segment,
            scale,
            state_segment: st.segment,
            used0_kg: st.segment_propellant_used_kg,
            m0_kg: st.mass_kg,
            fault: None,
        };
        let opts = Options {
            max_step: self.settings.max_step_s,
            event_tol: EVENT_TOL_S,
            ..Options::with_tolerances(self.truth.rel_tol, self.truth.abs_tol)
        };
        let fail = |e: IntegrateError, sys: &mut PhaseSystem| {
            sys.fault
                .take()
                .unwrap_or(TruthError::Integrate { phase, source: e })
        };
        let y0 = scale.encode(st);
        let mut ode = match Dopri5::new(opts, &mut sys, st.t_s, y0) {
            Ok(ode) => ode,
            Err(e) => return Err(fail(e, &mut sys)),
        };
        // The next stop: the phase's end or the next steering breakpoint before it.
        let stop_after = |t: f64| match (self.next_breakpoint_s(t), t_end) {
            (Some(b), Some(te)) => Some(b.min(te)),
            (b, te) => b.or(te),
        };
        if let Some(ts) = stop_after(st.t_s) {
            ode.set_stop_time(ts)
                .map_err(|source| TruthError::Integrate { phase, source })?;
        }
        rec.samples.push(sys.sample(st.t_s, &y0)?);
        let dt = self.settings.sample_interval_s;
        let mut k = (st.t_s / dt).floor() + 1.0;
        let end = loop {
            let reason = match ode.step(&mut sys) {
                Ok(r) => r,
                Err(e) => return Err(fail(e, &mut sys)),
            };
            if let Some((_, t1)) = ode.last_step() {
                while k * dt < t1 {
                    let y = ode
                        .dense_output(k * dt)
                        .map_err(|source| TruthError::Integrate { phase, source })?;
                    rec.samples.push(sys.sample(k * dt, &y)?);
                    k += 1.0;
                }
            }
            match reason {
                StopReason::Step => {}
                StopReason::Event {
                    index: EVENT_DEPLETION,
                    ..
                } => break End::Depleted,
                StopReason::Event {
                    index: EVENT_CUTOFF,
                    ..
                } => break End::Condition,
                StopReason::Event {
                    index: EVENT_IMPACT,
                    t,
                    ..
                } => return Err(TruthError::Impact { phase, t_s: t }),
                StopReason::Event { .. } => {}
                StopReason::TStop if t_end.is_some_and(|te| ode.t() >= te) => break End::Stopped,
                StopReason::TStop => {
                    // A steering breakpoint: go on to the next stop.
                    if let Some(ts) = stop_after(ode.t()) {
                        ode.set_stop_time(ts)
                            .map_err(|source| TruthError::Integrate { phase, source })?;
                    }
                }
            }
        };
        let (t, y) = (ode.t(), *ode.y());
        *st = sys.state(t, &y);
        rec.samples.push(sys.sample(t, &y)?);
        let s = ode.stats();
        rec.stats.evaluations += s.evaluations;
        rec.stats.accepted += s.accepted;
        rec.stats.rejected += s.rejected;
        rec.stats.event_evaluations += s.event_evaluations;
        Ok(end)
    }
}
