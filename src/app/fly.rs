//! `ascent fly`: the closed-loop flight, written as summary.json, cycles.csv and
//! profile.csv.

use crate::error::Error;
use crate::fly::{cycles_csv, Flight, Replanner};
use crate::mission::Mission;
use crate::output::dir::write_unit;
use crate::output::flight::FlightSummary;
use crate::output::profile::{self, ProfileRow};
use crate::truth::observables::RowContext;
use crate::truth::Sample;
use std::path::Path;

/// A finished flight and its outputs (nothing is written).
#[derive(Debug, Clone)]
pub struct FlyOutput {
    pub summary: FlightSummary,
    pub rows: Vec<ProfileRow>,
    pub flight: Flight,
}

/// Fly a mission in closed loop with its own re-planners ([`crate::fly::replanners`]).
/// A vehicle with condition drops (a fairing at an altitude) flies them where the pad plan
/// places them ([`crate::app::plan::placed`]).
pub fn fly(mission: &Mission) -> Result<FlyOutput, Error> {
    let mission = &super::plan::placed(mission)?;
    fly_with(mission, &mut crate::fly::replanners(mission))
}

/// [`fly`] with a progress bar of the guidance cycles on stderr (a terminal only, not with
/// `quiet`; [`crate::app::progress`]): its length is the newest plan's time to go in cycles.
pub fn fly_with_progress(mission: &Mission, quiet: bool) -> Result<FlyOutput, Error> {
    let mission = &super::plan::placed(mission)?;
    let bar = crate::app::progress::progress_in(0, quiet, "cycles");
    let mut wrapped: Vec<Box<dyn Replanner>> = crate::fly::replanners(mission)
        .into_iter()
        .map(|inner| {
            Box::new(Counted {
                inner,
                bar: bar.clone(),
                cycle_s: mission.guidance.cycle_s,
            }) as Box<dyn Replanner>
        })
        .collect();
    let out = fly_with(mission, &mut wrapped);
    bar.finish();
    out
}

/// A re-planner that advances a progress bar at each re-plan.
struct Counted {
    inner: Box<dyn Replanner>,
    bar: crate::app::progress::Progress,
    cycle_s: f64,
}

impl Replanner for Counted {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn handles(&self, now: &crate::fly::FlightState, has_plan: bool) -> bool {
        self.inner.handles(now, has_plan)
    }
    fn replan(
        &mut self,
        now: &crate::fly::FlightState,
        last: Option<&crate::fly::GuidancePlan>,
    ) -> Result<crate::fly::Replan, crate::fly::ReplanFailure> {
        let r = self.inner.replan(now, last);
        if let Ok(p) = &r {
            let cycle = (now.state.t_s / self.cycle_s).round() as u64;
            let to_go = ((p.plan.final_t_s() - now.state.t_s) / self.cycle_s)
                .ceil()
                .max(0.0);
            self.bar.set_length(cycle + to_go as u64 + 1);
        }
        self.bar.inc();
        r
    }
}

/// Fly with the given re-planners (the first that handles a state re-plans).
pub fn fly_with(
    mission: &Mission,
    replanners: &mut [Box<dyn Replanner>],
) -> Result<FlyOutput, Error> {
    let flight = crate::fly::fly(mission, replanners).map_err(|source| Error::Fly {
        mission: mission.name.clone(),
        source: Box::new(source),
    })?;
    let ctx = RowContext::new(mission);
    let rows: Vec<ProfileRow> = flight
        .samples
        .iter()
        .map(|s| row(&ctx, mission, s))
        .collect();
    let mut summary = FlightSummary::new(mission, &flight);
    summary.events.condition_drops = flown_drops(mission, &flight, &rows);
    Ok(FlyOutput {
        summary,
        rows,
        flight,
    })
}

/// The condition drops where the flight dropped them (the jettison at the end of each
/// one's placed segment).
fn flown_drops(
    mission: &Mission,
    flight: &Flight,
    rows: &[ProfileRow],
) -> Vec<crate::output::summary::DropEvent> {
    use crate::fly::FlightEventKind;
    mission
        .vehicle
        .condition_drops
        .iter()
        .filter_map(|d| {
            let k = d.placed_segment?;
            let t = flight.events.iter().find_map(|e| match e.kind {
                FlightEventKind::Jettison { segment, .. } if segment == k => Some(e.t_s),
                _ => None,
            })?;
            Some(super::drops::drop_event(rows, d, t))
        })
        .collect()
}

/// A profile row from a truth sample: the planner's row of that state, with the
/// quantities the truth knows better (relative speed with the wind, q and Mach with the
/// off-nominal density, the angle of attack flown, the thrust acceleration) taken from
/// the sample.
fn row(ctx: &RowContext, mission: &Mission, s: &Sample) -> ProfileRow {
    let phase = match s.segment {
        Some(k) => mission.vehicle.segments[k].name.as_str(),
        None => "coast",
    };
    ProfileRow {
        vrel_mps: s.vrel_mps,
        alpha_deg: s.alpha_deg,
        q_pa: s.q_pa,
        axial_accel_g: s.axial_accel_g,
        mach: s.mach,
        ..ctx.row(
            s.t_s, phase, &s.r_m, &s.v_mps, s.mass_kg, s.throttle, s.thrust_n, &s.ub,
        )
    }
}

/// The files `fly` writes into its output directory.
pub const FLY_FILES: &[&str] = &["summary.json", "cycles.csv", "profile.csv"];

/// Write `DIR/summary.json`, `DIR/cycles.csv` and `DIR/profile.csv` as one unit
/// ([`crate::output::dir::write_unit`]: an earlier run's files of ours go).
pub fn write(out: &FlyOutput, dir: &Path) -> Result<(), Error> {
    let other = |e: &dyn std::fmt::Display| Error::Other(e.to_string());
    let json = serde_json::to_vec_pretty(&out.summary).map_err(|e| other(&e))?;
    let cycles = cycles_csv(&out.flight.cycles).map_err(|e| other(&e))?;
    let csv = profile::to_csv(&out.rows).map_err(|e| other(&e))?;
    write_unit(
        dir,
        &[
            ("summary.json", json),
            ("cycles.csv", cycles),
            ("profile.csv", csv),
        ],
    )
}
