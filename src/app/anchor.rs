//! The flown junction state (`endo.junction_state = "flown"`, the default): a lift-off
//! plan's vacuum arcs re-solved from the state its atmospheric steering actually reaches.
//!
//! The junction iteration of Sec. 5.1 joins the vacuum arcs to the atmospheric grid's
//! x(tau_1), which carries the grid's own second-order error (Delta III at 100 nodes:
//! 19 m and 0.24 m/s from the flown state; the q-limited missions 2-3 m and 0.04-0.06 m/s).
//! On an eccentric target that error is the whole truth-check miss (Delta III, e = 0.73:
//! 1 mm/s at tau_1 is 29 m of semi-major axis). So the plan's atmospheric steering (the
//! body axis of the optimality condition, Eq. 3.32, at the profile's samples) is flown by
//! the truth simulator ([`super::steering_flight`]) to the end of the atmospheric phase,
//! the vacuum arcs are solved again from that state by AMS (warm from the junction's
//! vacuum solution), and the atmospheric rows of the profile become the flown states. The
//! plan then is what the vehicle flies: its open-loop truth check sees only the vacuum
//! model's error. The re-solved arcs leave the junction's costate continuity (Eq. 5.4)
//! violated by the costate change of a state change of that size, a second-order loss of
//! optimality (docs/model.md, Sec. 11).

use super::steering_flight::{atmospheric_schedule, SteeringFlight};
use crate::error::Error;
use crate::mission::Mission;
use crate::truth::observables::ProfileRow;
use crate::truth::{start_state, Sample};
use crate::vacuum::plan::{self as vplan, VacuumPlan, VacuumStart};
use crate::vacuum::profile::{SteeringPoint, SAME_INSTANT_S};
use crate::vacuum::VacuumInput;

/// The anchored plan: its vacuum arcs from the flown x(tau_1) and the flown atmospheric
/// rows (one per row of the grid's profile, same times and phases).
pub struct Anchored {
    pub vacuum: VacuumPlan,
    pub rows: Vec<ProfileRow>,
    /// The flown staging times inside the atmospheric phase (s).
    pub staging_s: Vec<f64>,
}

/// Fly `steering` (the atmospheric profile's body axes on [0, tau_1]) and re-solve the
/// vacuum arcs of `junction` (the junction iteration's vacuum plan) from where it ends.
pub fn anchor(
    mission: &Mission,
    input: &VacuumInput,
    junction: &VacuumPlan,
    rows: &[ProfileRow],
    steering: &[SteeringPoint],
) -> Result<Anchored, Error> {
    let flight = SteeringFlight::new(mission, steering, &[])?;
    let traj = flight.fly(&start_state(mission), &atmospheric_schedule(mission))?;
    let f = &traj.final_state;
    let planned = &junction.setup.start;
    if f.segment != planned.segment {
        return Err(Error::Other(format!(
            "flown junction state: the atmospheric flight ended in segment {} at {:.3} s, \
             the plan's vacuum arcs start in segment {} at {:.3} s",
            f.segment, f.t_s, planned.segment, planned.time_s
        )));
    }
    let vacuum = resolve(mission, input, junction, &f.to_start())?;
    let segments = &flight.model().vehicle.segments;
    let name = |k: usize| segments[k].name.as_str();
    let rows = rows
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let s = flown_sample(&traj.samples, rows, i, name).ok_or_else(|| {
                Error::Other(format!(
                    "flown junction state: no truth sample at the profile row t = {:.6} s ({})",
                    row.t_s, row.phase
                ))
            })?;
            Ok(input.rows.row(
                s.t_s, &row.phase, &s.r_m, &s.v_mps, s.mass_kg, s.throttle, s.thrust_n, &s.ub,
            ))
        })
        .collect::<Result<Vec<_>, Error>>()?;
    let staging_s = staging_times(&traj.samples);
    Ok(Anchored {
        vacuum,
        rows,
        staging_s,
    })
}

/// AMS from `start`, warm from the junction's vacuum solution (its gravity references
/// kept); cold where the warm start fails.
fn resolve(
    mission: &Mission,
    input: &VacuumInput,
    junction: &VacuumPlan,
    start: &VacuumStart,
) -> Result<VacuumPlan, Error> {
    let failed = |source| Error::Vacuum {
        mission: format!(
            "{} (vacuum arcs from the flown junction state)",
            mission.name
        ),
        source: Box::new(source),
    };
    let mut s = vplan::setup(input, start, input.options.coast).map_err(failed)?;
    for (a, b) in s.problem.arcs.iter_mut().zip(&junction.setup.problem.arcs) {
        a.set_gravity(b.gravity().clone());
    }
    let (plan, ok) = vplan::solve_from(s, junction.z.clone(), &input.options);
    if ok {
        Ok(plan)
    } else {
        vplan::solve_cold(input, start).map_err(failed)
    }
}

/// The truth sample of profile row `i`. A segment that burns to depletion ends at a
/// slightly different time in the truth (it flies its own throttle law, not the grid's),
/// so the first row of each later phase (the grid's staging row) takes the segment's first
/// flown sample and the last row (tau_1) the flight's last, at the flown times; a row
/// ending a phase at the grid's staging time, where the truth has no sample, takes the
/// segment's last flown sample. Any other
/// row takes the sample at its time: of the samples at that instant (a phase boundary has
/// two), the one in the row's segment, else the first.
fn flown_sample<'a>(
    samples: &'a [Sample],
    rows: &[ProfileRow],
    i: usize,
    name: impl Fn(usize) -> &'a str,
) -> Option<&'a Sample> {
    let row = &rows[i];
    let in_phase = |s: &&Sample| s.segment.is_some_and(|k| name(k) == row.phase);
    if i + 1 == rows.len() {
        return samples.last();
    }
    if i > 0 && rows[i - 1].phase != row.phase {
        if let Some(s) = samples.iter().find(in_phase) {
            return Some(s);
        }
    }
    let at: Vec<&Sample> = samples
        .iter()
        .filter(|s| (s.t_s - row.t_s).abs() <= SAME_INSTANT_S)
        .collect();
    at.iter()
        .copied()
        .find(in_phase)
        .or(at.first().copied())
        .or_else(|| {
            // The grid's own end of a segment (its staging time, under a throttle not the
            // truth's): the segment's last flown sample.
            (rows[i + 1].phase != row.phase)
                .then(|| samples.iter().rev().find(in_phase))
                .flatten()
        })
}

/// The times at which the flight leaves each burning segment for the next one.
fn staging_times(samples: &[Sample]) -> Vec<f64> {
    samples
        .windows(2)
        .filter(|w| {
            w[0].segment.is_some() && w[1].segment.is_some() && w[0].segment != w[1].segment
        })
        .map(|w| w[1].t_s)
        .collect()
}
