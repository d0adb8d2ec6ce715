//! `ascent plan MISSION [-o DIR] [--set K=V ...]`.

use super::say;
use crate::app::plan::{plan, write, PLAN_FILES};
use crate::error::Error;
use crate::mission::load_mission;
use crate::output::dir::{check_destination, default_dir};
use clap::Args;
use std::path::PathBuf;

/// Solve the ascent and write DIR/summary.json and DIR/profile.csv
/// (docs/output-format.md). A solver that does not converge prints its residual norm and
/// iteration count, writes nothing and exits 1.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// The mission file (TOML; see docs/mission-format.md).
    pub mission: PathBuf,
    /// Output directory (created if missing; default `out/<mission name>`). It is
    /// checked before solving; afterwards it holds exactly this plan's files (an earlier
    /// run's cycles.csv or plot.svg are removed; other files are left alone).
    #[arg(short = 'o', long = "out")]
    pub out: Option<PathBuf>,
    /// Override a mission key by its dotted path, e.g. `--set target.insertion_altitude_km=285.2`;
    /// may be repeated.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// Each solver's iterations and final residual under its own name: AMS's |S| of
/// Eq. 5.86, the atmospheric solver's (FD or FPI) residual, the junction's last jump
/// |x(tau_1)| of Eq. 5.1, the condition drops' plans and their last miss in time
/// ([`crate::app::drops`]); then the plan's total wall time.
pub fn solver_statistics(solvers: &[crate::output::summary::SolverStats], total_ms: f64) -> String {
    let mut parts: Vec<String> = solvers
        .iter()
        .map(|w| {
            if w.name == "condition drops" {
                return format!(
                    "condition drops placed in {} plans, |t_c - t_f| = {:.2e} s",
                    w.iterations, w.residual_norm
                );
            }
            let (label, residual) = match w.name.as_str() {
                "ams" => ("AMS".to_string(), "|S|"),
                "junction" => ("junction".to_string(), "jump |dx(tau_1)|"),
                other => (other.to_uppercase(), "residual"),
            };
            format!(
                "{label} {} iterations, {residual} = {:.2e}",
                w.iterations, w.residual_norm
            )
        })
        .collect();
    parts.push(format!("{total_ms:.2} ms"));
    parts.join("; ")
}

pub fn run(args: &PlanArgs) -> Result<(), Error> {
    let mission = load_mission(&args.mission, &args.set)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| default_dir(&mission.name));
    check_destination(&dir, PLAN_FILES)?;
    let out = plan(&mission)?;
    write(&out, &dir)?;
    let s = &out.summary;
    say!(
        "{}: converged ({}); coast {:.2} s, stage-3 burn {:.2} s, tau_f {:.2} s, m(tau_f) {:.3} kg",
        s.mission,
        solver_statistics(&s.solvers, s.total_wall_ms),
        s.coast_s,
        s.stage3_burn_s,
        s.events.final_s,
        s.final_mass_kg
    );
    if let Some(t) = &s.truth_check {
        let e = &t.errors;
        let mut line = format!(
            "truth check (the planned steering flown open loop under inverse-square gravity; the gap is the planner's \
             model error, which closed-loop `fly` removes): m(tau_f) {:.3} kg",
            t.final_mass_kg
        );
        if let (Some(dr), Some(dv), Some(dg)) = (e.dr_m, e.dv_mps, e.dgamma_deg) {
            line += &format!(", dr {dr:.1} m, dV {dv:.3} m/s, dgamma {dg:.4} deg");
        }
        if let Some(da) = e.da_m {
            line += &format!(", da {da:.1} m");
        }
        line += &format!(", de {:.2e}, di {:.5} deg", e.de, e.di_deg);
        if let Some(d) = e.draan_deg {
            line += &format!(", dRAAN {d:.5} deg");
        }
        if let Some(d) = e.dargp_deg {
            line += &format!(", dargp {d:.5} deg");
        }
        say!("{line}");
        if !t.within_tolerance {
            eprintln!(
                "warning: {}: the open-loop truth check misses [truth.check_tolerance]: largest error {} (the plan is written; closed-loop flight re-plans this away)",
                s.mission,
                t.largest_error.as_ref().map_or("none".to_string(), |c| c.describe())
            );
        }
    }
    say!(
        "wrote {}/summary.json and {}/profile.csv",
        dir.display(),
        dir.display()
    );
    Ok(())
}
