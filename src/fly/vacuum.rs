//! The vacuum re-planner: AMS (Sec. 5.3) from the current state, its arc sequence
//! shrinking as the flight goes on, warm-started from the plan being flown.
//!
//! The sequence from a state: a burn in progress keeps its remaining propellant (a fixed
//! burn of the rest of its load, or the free last burn within what is left); a coast in
//! progress becomes a free coast of the remaining time before the last burn; the arcs
//! already flown are gone ([`setup_from`]).
//!
//! Warm start ([`warm_start`]): each new arc takes the Schuler frequency and the duration
//! of the same arc of the last plan (the arc in progress its remaining duration), the
//! costate at the new start is the last plan's costate run on analytically to the current
//! time (Eq. 5.66), and single shooting over those durations ([`Problem::shoot`]) fills
//! the nodes, so every continuity residual starts at zero and Newton (Eqs. 5.85-5.87)
//! corrects the terminal ones. The terminal multipliers (kind `Elements`) carry over.

use super::plan::GuidancePlan;
use super::replanner::{FlightState, Replan, ReplanFailure, Replanner, SolveStats};
use crate::mission::Mission;
use crate::vacuum::plan::{setup, solve_cold, solve_from, PlanError, VacuumPlan, VacuumSetup};
use crate::vacuum::shooting::{Arc, Duration};
use crate::vacuum::VacuumInput;
use nalgebra::DVector;

/// The vacuum problem from a flight state.
pub fn setup_from(input: &VacuumInput, now: &FlightState) -> Result<VacuumSetup, PlanError> {
    let mut s = setup(input, &now.state.to_start(), input.options.coast)?;
    if now.coasting {
        let gravity = s.problem.arcs[0].gravity().clone();
        s.problem.arcs.insert(0, Arc::Coast { gravity });
        s.arc_segments.insert(0, None);
        s.problem.validate()?;
    }
    Ok(s)
}

/// Initial unknowns for `new` from the solved `old` plan (module docs), with `new`'s
/// Schuler frequencies and reference radii set from `old`. None when the sequences do not
/// match (the new one is not a tail of the old one) or the shooting fails.
pub fn warm_start(new: &mut VacuumSetup, old: &VacuumPlan) -> Option<DVector<f64>> {
    let (opb, npb) = (&old.setup.problem, &new.problem);
    let sc = old.setup.scales;
    let old_durs = opb.durations(&old.z);
    let offset = old
        .setup
        .arc_segments
        .iter()
        .position(|s| *s == new.arc_segments[0])?;
    let n = npb.arcs.len();
    if offset + n != opb.arcs.len() || old.setup.arc_segments[offset..] != new.arc_segments[..] {
        return None;
    }
    let start_nd: f64 = old_durs[..offset].iter().sum();
    let elapsed = sc.time_nd(new.start.time_s - old.setup.start.time_s) - start_nd;
    let (_, p_old) = opb.arc_start(&old.z, offset);
    let p0 = opb.arcs[offset].gravity().costate(&p_old, elapsed);
    let mut durs = Vec::with_capacity(n);
    for j in 0..n {
        let prev = old_durs[offset + j] - if j == 0 { elapsed } else { 0.0 };
        durs.push(match npb.arcs[j] {
            Arc::Burn {
                duration: Duration::Fixed(t),
                ..
            } => t,
            Arc::Burn {
                duration: Duration::Free { max },
                ..
            } => prev.clamp(1e-9_f64.min(max), max),
            Arc::Coast { .. } => prev.max(0.0),
        });
    }
    for j in 0..n {
        let g = opb.arcs[offset + j].gravity();
        // The arc in progress is seen from the elapsed time on.
        let g = if j == 0 { g.after(elapsed) } else { g.clone() };
        new.problem.arcs[j].set_gravity(g);
    }
    let mut z = new.problem.shoot(&p0, &durs).ok()?;
    let nu = opb.multipliers(&old.z);
    let m = new.problem.target.n_multipliers();
    if nu.len() == m && m > 0 {
        let o = z.len() - m;
        for (k, v) in nu.iter().enumerate() {
            z[o + k] = *v;
        }
    }
    Some(z)
}

/// The vacuum re-planner (AMS), for states in a vacuum segment.
#[derive(Debug, Clone)]
pub struct VacuumReplanner {
    /// The vacuum solver's input, built once for the flight.
    input: VacuumInput,
}

impl VacuumReplanner {
    pub fn new(mission: &Mission) -> Self {
        Self {
            input: VacuumInput::from_mission(mission),
        }
    }

    /// Solve from `now`: warm from `last`'s vacuum solution when there is one, else cold
    /// (the guess ladder of [`crate::vacuum::guess`]; not from inside a coast).
    pub fn solve(
        &self,
        now: &FlightState,
        last: Option<&VacuumPlan>,
    ) -> Result<VacuumPlan, ReplanFailure> {
        let input = &self.input;
        let fail = |iterations, residual, message: String| ReplanFailure {
            stats: SolveStats::vacuum(iterations, residual),
            message,
        };
        let mut s = setup_from(input, now).map_err(|e| fail(0, f64::NAN, e.to_string()))?;
        let z0 = last.and_then(|old| warm_start(&mut s, old));
        let Some(z0) = z0 else {
            if now.coasting || last.is_some() {
                return Err(fail(
                    0,
                    f64::NAN,
                    "no warm start: the arc sequence is not a tail of the last plan's".into(),
                ));
            }
            return solve_cold(input, &s.start).map_err(|e| {
                let (it, res) = match e {
                    PlanError::NotConverged {
                        iterations,
                        residual,
                        ..
                    } => (iterations, residual),
                    _ => (0, f64::NAN),
                };
                fail(it, res, e.to_string())
            });
        };
        let (plan, ok) = solve_from(s, z0, &input.options);
        if ok {
            Ok(plan)
        } else {
            let r = &plan.report;
            Err(fail(
                r.iterations,
                r.residual_norm,
                format!(
                    "AMS did not converge: {:?} after {} iterations, |S| = {:.3e} (tolerance {:.1e})",
                    r.termination, r.iterations, r.residual_norm, input.options.tolerance
                ),
            ))
        }
    }
}

impl Replanner for VacuumReplanner {
    fn name(&self) -> &str {
        "ams"
    }

    fn handles(&self, now: &FlightState, _has_plan: bool) -> bool {
        let vehicle = &self.input.vehicle;
        now.state.segment >= vehicle.first_vacuum_segment()
            && now.state.segment < vehicle.segments.len()
    }

    fn replan(
        &mut self,
        now: &FlightState,
        last: Option<&GuidancePlan>,
    ) -> Result<Replan, ReplanFailure> {
        let plan = self.solve(now, last.and_then(|p| p.vacuum.as_ref()))?;
        let stats = SolveStats::vacuum(plan.report.iterations, plan.report.residual_norm);
        Ok(Replan {
            plan: GuidancePlan::from_vacuum(plan, &self.input.vehicle),
            stats,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::truth::TruthState;
    use nalgebra::Vector3;

    fn mission() -> Mission {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/ch6-m1.toml");
        crate::mission::load_mission(&p, &[]).unwrap()
    }

    /// The flight state at the start of arc `k` of a solved plan, exactly on the plan.
    fn on_plan(plan: &VacuumPlan, k: usize, coasting: bool) -> FlightState {
        let s = &plan.setup;
        let (x, _) = s.problem.arc_start(&plan.z, k);
        let durs = s.problem.durations(&plan.z);
        let mass_kg = match &s.problem.arcs[k] {
            Arc::Burn { thrust, .. } => thrust.mass0_kg,
            Arc::Coast { .. } => match &s.problem.arcs[k + 1] {
                Arc::Burn { thrust, .. } => thrust.mass0_kg,
                Arc::Coast { .. } => unreachable!("no adjacent coasts"),
            },
        };
        FlightState {
            state: TruthState {
                t_s: s.start.time_s + s.scales.time_s(durs[..k].iter().sum()),
                position_m: s.scales.pos_m(&Vector3::new(x[0], x[1], x[2])),
                velocity_mps: s.scales.vel_mps(&Vector3::new(x[3], x[4], x[5])),
                mass_kg,
                segment: s.arc_segments[k].or(s.arc_segments[k + 1]).unwrap(),
                segment_propellant_used_kg: 0.0,
            },
            coasting,
        }
    }

    #[test]
    fn a_coast_in_progress_becomes_a_free_coast_before_the_last_burn() {
        let m = mission();
        let start = crate::app::plan::vacuum_start(&m).unwrap();
        let input = VacuumInput::from_mission(&m);
        let old = solve_cold(&input, &start).unwrap();
        assert_eq!(old.setup.arc_segments, [Some(1), None, Some(2)]);
        let now = on_plan(&old, 1, true);
        let mut s = setup_from(&input, &now).unwrap();
        assert_eq!(s.arc_segments, [None, Some(2)]);
        assert!(matches!(s.problem.arcs[0], Arc::Coast { .. }));
        // Warm-started exactly on the old plan, the residual is already at the old plan's
        // (|S| = 2.8e-11 there; continuity is exact by single shooting), and Newton
        // reproduces the old coast and burn to 1e-6 s.
        let z0 = warm_start(&mut s, &old).unwrap();
        let (res, _) = s.problem.evaluate(&z0, false).unwrap();
        assert!(res.norm() < 1e-9, "|S(z0)| = {:e}", res.norm());
        let (new, ok) = solve_from(s, z0, &input.options);
        assert!(ok && new.report.iterations <= 2, "{:?}", new.report);
        let (a, b) = (old.durations_s(), new.durations_s());
        assert!(
            (a[1] - b[0]).abs() < 1e-6 && (a[2] - b[1]).abs() < 1e-6,
            "{a:?} {b:?}"
        );
    }

    #[test]
    fn mid_burn_warm_start_keeps_the_remaining_propellant() {
        let m = mission();
        let start = crate::app::plan::vacuum_start(&m).unwrap();
        let input = VacuumInput::from_mission(&m);
        let old = solve_cold(&input, &start).unwrap();
        // 50 s into stage 2 on the plan: propagate arc 0 and book the propellant used.
        let (x0, p0) = old.setup.problem.arc_start(&old.z, 0);
        let tl = old.setup.scales.time_nd(50.0);
        let end = old.setup.problem.propagate_arc(0, &x0, &p0, tl).unwrap();
        let Arc::Burn { thrust, .. } = &old.setup.problem.arcs[0] else {
            unreachable!()
        };
        let sc = old.setup.scales;
        let mass_kg = thrust.mass(tl);
        let now = FlightState {
            state: TruthState {
                t_s: start.time_s + 50.0,
                position_m: sc.pos_m(&Vector3::new(end.x[0], end.x[1], end.x[2])),
                velocity_mps: sc.vel_mps(&Vector3::new(end.x[3], end.x[4], end.x[5])),
                mass_kg,
                segment: 1,
                segment_propellant_used_kg: start.mass_kg - mass_kg,
            },
            coasting: false,
        };
        let mut s = setup_from(&input, &now).unwrap();
        let d = s.problem.durations(&DVector::zeros(s.problem.n_unknowns()));
        // The remaining fixed burn: 208.195 - 50 s.
        assert!(
            (sc.time_s(d[0]) - (208.195 - 50.0)).abs() < 1e-3,
            "{}",
            sc.time_s(d[0])
        );
        // Nearly converged already: the burn's thrust integrals are Milne quadratures over
        // each arc (4 panels), so cutting arc 0 at 50 s moves them by ~1e-8 (measured
        // |S(z0)| = 1.1e-8). The arc in progress keeps its gravity model seen from the
        // elapsed time on (forcing, costate flow and sub-arcs along the same path), so
        // Newton and the re-taken model settle at once: 3 iterations in all (pinned; with
        // per-arc linear gravity, whose shorter arc 0 had another mean radius, 7).
        let z0 = warm_start(&mut s, &old).unwrap();
        let (res, _) = s.problem.evaluate(&z0, false).unwrap();
        assert!(res.norm() < 1e-7, "|S(z0)| = {:e}", res.norm());
        let (new, ok) = solve_from(s, z0, &input.options);
        assert!(ok, "{:?}", new.report);
        assert_eq!(new.report.iterations, 3);
    }

    #[test]
    fn a_sequence_that_is_not_a_tail_gets_no_warm_start() {
        let m = mission();
        let start = crate::app::plan::vacuum_start(&m).unwrap();
        let input = VacuumInput::from_mission(&m);
        let old = solve_cold(&input, &start).unwrap();
        let mut nocoast = input.clone();
        nocoast.options.coast = false;
        let mut s = setup_from(&nocoast, &on_plan(&old, 0, false)).unwrap();
        assert_eq!(s.arc_segments, [Some(1), Some(2)]);
        assert!(warm_start(&mut s, &old).is_none());
    }
}
