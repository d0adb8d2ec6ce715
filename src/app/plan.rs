//! `ascent plan`: solve the ascent, write summary.json and profile.csv.

use crate::error::Error;
use crate::mission::{JunctionState, Mission, Start};
use crate::output::dir::write_unit;
use crate::output::profile;
use crate::output::summary::{Events, FrameInfo, Insertion, Peaks, SolverStats, Summary};
use crate::solver::Reported;
use crate::vacuum::plan::{solve_cold, VacuumPlan, VacuumStart};
use crate::vacuum::profile::{sample, SteeringPoint};
use crate::vacuum::shooting::Arc;
use crate::vacuum::VacuumInput;
use nalgebra::Vector3;
use std::path::Path;

/// Sampling interval of profile.csv (s); every arc end is a row too.
pub const PROFILE_STEP_S: f64 = 1.0;

/// A finished plan: its summary, profile rows and steering history.
#[derive(Debug, Clone)]
pub struct PlanOutput {
    pub summary: Summary,
    pub rows: Vec<profile::ProfileRow>,
    pub steering: Vec<SteeringPoint>,
    pub vacuum: VacuumPlan,
    /// The mission as planned: with its condition drops placed ([`super::drops`]).
    pub placed_mission: Mission,
}

/// The vacuum start of a mission that starts from a given state.
pub fn vacuum_start(mission: &Mission) -> Result<VacuumStart, Error> {
    match &mission.start {
        Start::State(s) => Ok(s.clone()),
        Start::Liftoff => Err(Error::Other(format!(
            "{}: planning from lift-off needs the atmospheric solver (FPI/FD), which this build does not have yet; \
             give a [start] state to plan the vacuum ascent",
            mission.file.display()
        ))),
    }
}

/// Solve a mission and build its outputs (nothing is written).
pub fn plan(mission: &Mission) -> Result<PlanOutput, Error> {
    let started = std::time::Instant::now();
    let placed = super::drops::plan_with_condition_drops(
        mission,
        |m| {
            if m.start == Start::Liftoff {
                plan_liftoff(m)
            } else {
                plan_vacuum(m)
            }
        },
        |out| &out.rows,
    )?;
    let mut out = placed.out;
    if !placed.drops.is_empty() {
        out.summary.solvers.push(SolverStats {
            name: "condition drops".into(),
            converged: true,
            iterations: placed.plans,
            residual_norm: placed.gap_s,
            wall_ms: started.elapsed().as_secs_f64() * 1e3,
        });
    }
    out.summary.events.condition_drops = placed.drops;
    out.placed_mission = placed.mission;
    out.summary.total_wall_ms = started.elapsed().as_secs_f64() * 1e3;
    Ok(out)
}

/// `mission` with its condition drops placed by the fixed point on its plan ([`plan`],
/// [`super::drops`]);
/// the mission itself when it has none. `fly`, `robustness` and `montecarlo` fly the
/// placed vehicle: in a closed-loop flight the drop happens where the pad plan placed it
/// (its segment's propellant), and the flight summary reports where that was.
pub fn placed(mission: &Mission) -> Result<Mission, Error> {
    if !mission.vehicle.has_unplaced_drops() {
        return Ok(mission.clone());
    }
    Ok(plan(mission)?.placed_mission)
}

/// A vacuum-only plan from the mission's `[start]` state (AMS, Sec. 5.3).
fn plan_vacuum(mission: &Mission) -> Result<PlanOutput, Error> {
    let start = vacuum_start(mission)?;
    let input = VacuumInput::from_mission(mission);
    let vac = solve_cold(&input, &start).map_err(|source| Error::Vacuum {
        mission: mission.name.clone(),
        source: Box::new(source),
    })?;
    let (rows, steering) = sample(&vac, &input, PROFILE_STEP_S);
    let mut summary = summarize(mission, &vac, &rows);
    summary.truth_check = Some(super::truth_check::truth_check(
        mission,
        &vac,
        &[],
        &steering,
        None,
    )?);
    Ok(PlanOutput {
        summary,
        rows,
        steering,
        vacuum: vac,
        placed_mission: mission.clone(),
    })
}

/// The whole ascent from lift-off: atmospheric solver + AMS joined by Sec. 5.1, with the
/// path constraints inside the plan when `endo.q_limit` is on.
pub fn plan_liftoff(mission: &Mission) -> Result<PlanOutput, Error> {
    let input = crate::junction::JunctionInput::from_mission(mission);
    let (ap, updates) =
        crate::junction::throttle::plan_with_path_constraints(&input, &input.options).map_err(
            |source| Error::Junction {
                mission: mission.name.clone(),
                source: Box::new(source),
            },
        )?;
    let (mut rows, mut steering) = crate::junction::sampling::sample(&ap, &input, PROFILE_STEP_S);
    let grid_tau1 = &ap.vacuum.setup.start;
    let (vacuum, staging_s) = match mission.endo.junction_state {
        JunctionState::Flown => {
            let anchored =
                super::anchor::anchor(mission, &input.vacuum, &ap.vacuum, &rows, &steering)?;
            rows = anchored.rows;
            (anchored.vacuum, anchored.staging_s)
        }
        JunctionState::Grid => {
            let sc = ap.model.scales();
            let staging_s = crate::junction::staging_events(&ap.model)
                .iter()
                .map(|&tau| sc.time_s(tau))
                .collect();
            (ap.vacuum.clone(), staging_s)
        }
    };
    let (vrows, vsteer) = sample(&vacuum, &input.vacuum, PROFILE_STEP_S);
    // The truth check flies each part's own steering up to tau_1.
    let truth_check =
        super::truth_check::truth_check(mission, &vacuum, &steering, &vsteer, Some(grid_tau1))?;
    // The vacuum profile starts at tau_1, which the atmospheric profile already holds.
    rows.pop();
    steering.pop();
    rows.extend(vrows);
    steering.extend(vsteer);
    let mut summary = summarize(mission, &vacuum, &rows);
    summary.events.staging_s = staging_s;
    summary.truth_check = Some(truth_check);
    // A returned plan converged: each solver's last solve did (their reports sum the work of
    // every junction iteration, whose intermediate solves may stop early by design).
    let converged = |r: &crate::solver::SolveReport| SolverStats {
        converged: true,
        ..SolverStats::from(r)
    };
    summary.solvers = vec![
        converged(&ap.endo_work),
        converged(&ap.vacuum_work),
        SolverStats {
            iterations: ap.junction_work.iterations + updates,
            ..converged(&ap.junction_work)
        },
    ];
    Ok(PlanOutput {
        summary,
        rows,
        steering,
        vacuum,
        placed_mission: mission.clone(),
    })
}

fn summarize(mission: &Mission, vac: &VacuumPlan, rows: &[profile::ProfileRow]) -> Summary {
    let pb = &vac.setup.problem;
    let durs = vac.durations_s();
    let t0 = vac.setup.start.time_s;
    let n = pb.arcs.len();
    let coast_idx = pb.arcs.iter().position(|a| matches!(a, Arc::Coast { .. }));
    let mut ends = Vec::with_capacity(n);
    let mut t = t0;
    for d in &durs {
        t += d;
        ends.push(t);
    }
    let last = rows.last().cloned();
    let (r, v, mass) = last
        .as_ref()
        .map(|l| {
            (
                Vector3::new(l.x_m, l.y_m, l.z_m),
                Vector3::new(l.vx_mps, l.vy_mps, l.vz_mps),
                l.mass_kg,
            )
        })
        .unwrap_or((Vector3::zeros(), Vector3::zeros(), f64::NAN));
    let insertion = Insertion::from_rv(&r, &v, &mission.planet);
    let errors = insertion.errors(&mission.target, &mission.planet);
    // The last burn's first arc (a drop may have split the burn).
    let last_burn = mission.vehicle.last_burn_start();
    let first_last = vac
        .setup
        .arc_segments
        .iter()
        .position(|s| s.is_some_and(|k| k >= last_burn))
        .unwrap_or(n - 1);
    let before = first_last.checked_sub(1 + usize::from(coast_idx.is_some()));
    let meco = before.map(|k| ends[k]);
    Summary {
        mission: mission.name.clone(),
        converged: vac.report.converged(),
        solvers: vec![SolverStats::from(&vac.report.solve_report())],
        events: Events {
            tau1_s: Some(t0),
            meco_s: meco,
            oms_s: coast_idx.map(|k| ends[k]),
            final_s: ends[n - 1],
            staging_s: Vec::new(),
            condition_drops: Vec::new(),
        },
        coast_s: coast_idx.map_or(0.0, |k| durs[k]),
        stage3_burn_s: durs[first_last..].iter().sum(),
        final_mass_kg: mass,
        insertion,
        errors,
        peaks: Peaks {
            q_pa: rows.iter().map(|r| r.q_pa).fold(0.0, f64::max),
            axial_accel_g: rows.iter().map(|r| r.axial_accel_g).fold(0.0, f64::max),
        },
        gravity_reference_radius_m: vac.setup.reference_radii_m(),
        total_wall_ms: 0.0,
        truth_check: None,
        frame: FrameInfo::new(&mission.planet, mission.epoch.as_ref()),
    }
}

/// The files `plan` writes into its output directory.
pub const PLAN_FILES: &[&str] = &["summary.json", "profile.csv"];

/// Write `DIR/summary.json` and `DIR/profile.csv` as one unit
/// ([`crate::output::dir::write_unit`]: an earlier run's files of ours go).
pub fn write(out: &PlanOutput, dir: &Path) -> Result<(), Error> {
    let json = serde_json::to_vec_pretty(&out.summary).map_err(|e| Error::Output(e.to_string()))?;
    let csv = profile::to_csv(&out.rows).map_err(|e| Error::Output(e.to_string()))?;
    write_unit(dir, &[("summary.json", json), ("profile.csv", csv)])
}
