//! `ascent plan MISSION [-o DIR] [--set K=V ...]`.

use crate::app::plan::{plan, write};
use crate::error::Error;
use crate::mission::load_mission;
use clap::Args;
use std::path::PathBuf;

/// Solve the ascent and write DIR/summary.json and DIR/profile.csv
/// (docs/output-format.md). A solver that does not converge prints its residual norm and
/// iteration count, writes nothing and exits 1.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// The mission file (TOML; see docs/mission-format.md).
    pub mission: PathBuf,
    /// Output directory (created if missing).
    #[arg(short = 'o', long = "out", default_value = "out")]
    pub out: PathBuf,
    /// Override a mission key by its dotted path, e.g. `--set target.insertion_altitude_km=285.2`;
    /// may be repeated.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

pub fn run(args: &PlanArgs) -> Result<(), Error> {
    let mission = load_mission(&args.mission, &args.set)?;
    let out = plan(&mission)?;
    write(&out, &args.out)?;
    let s = &out.summary;
    let ams = &s.solvers[0];
    println!(
        "{}: converged ({} iterations, |S| = {:.2e}, {:.2} ms); coast {:.2} s, stage-3 burn {:.2} s, tau_f {:.2} s, m(tau_f) {:.3} kg",
        s.mission, ams.iterations, ams.residual_norm, ams.wall_ms, s.coast_s, s.stage3_burn_s, s.events.final_s, s.final_mass_kg
    );
    if let Some(t) = &s.truth_check {
        println!(
            "truth check (inverse-square gravity, open loop): m(tau_f) {:.3} kg, dr {:.1} m, dV {:.3} m/s, dgamma {:.4} deg, di {:.5} deg",
            t.final_mass_kg, t.errors.dr_m, t.errors.dv_mps, t.errors.dgamma_deg, t.errors.di_deg
        );
    }
    println!(
        "wrote {}/summary.json and {}/profile.csv",
        args.out.display(),
        args.out.display()
    );
    Ok(())
}
