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
        let e = &t.errors;
        let mut line = format!(
            "truth check (inverse-square gravity, open loop): m(tau_f) {:.3} kg",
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
        println!("{line}");
    }
    println!(
        "wrote {}/summary.json and {}/profile.csv",
        args.out.display(),
        args.out.display()
    );
    Ok(())
}
