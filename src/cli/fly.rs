//! `ascent fly MISSION [-o DIR] [--set K=V ...] [--quiet]`.

use super::say;
use crate::app::fly::{fly_with_progress, write, FLY_FILES};
use crate::error::Error;
use crate::mission::load_mission;
use crate::output::dir::{check_destination, default_dir};
use clap::Args;
use std::path::PathBuf;

/// Fly the mission in closed loop against the truth model (re-planning every
/// `guidance.cycle_s`) and write DIR/summary.json, DIR/cycles.csv and DIR/profile.csv
/// (docs/output-format.md). Exits 1, writing nothing, when no plan could be made at the
/// first cycle or the truth simulation fails; failed later cycles are counted in the
/// summary and the flight goes on. Exits 3 (outputs written, one line on stderr with the
/// largest error) when the insertion is outside `[guidance.insertion_tolerance]`.
#[derive(Debug, Args)]
pub struct FlyArgs {
    /// The mission file (TOML; see docs/mission-format.md).
    pub mission: PathBuf,
    /// Output directory (created if missing; default `out/<mission name>`). It is
    /// checked before flying; afterwards it holds exactly this flight's files (an earlier
    /// run's plot.svg is removed; other files are left alone).
    #[arg(short = 'o', long = "out")]
    pub out: Option<PathBuf>,
    /// Override a mission key by its dotted path, e.g. `--set truth.thrust_scale=0.97`;
    /// may be repeated.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Print nothing on success, and no progress bar (shown on stderr only when it is a
    /// terminal).
    #[arg(short = 'q', long = "quiet")]
    pub quiet: bool,
}

pub fn run(args: &FlyArgs) -> Result<(), Error> {
    let mission = load_mission(&args.mission, &args.set)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| default_dir(&mission.name));
    check_destination(&dir, FLY_FILES)?;
    let out = fly_with_progress(&mission, args.quiet)?;
    write(&out, &dir)?;
    let missed = missed_orbit(&out.summary);
    if args.quiet {
        return missed;
    }
    let s = &out.summary;
    let (e, c) = (&s.errors, &s.cycles);
    if e.delta_r_m.is_nan() {
        // A target that leaves the insertion point free (kind elements without "fpa"):
        // the errors of the elements it constrains.
        let errors: Vec<String> = s
            .outcome
            .checks
            .iter()
            .map(|k| format!("{} {:.3e}", k.name, k.error))
            .collect();
        say!(
            "{}: cut-off at {:.3} s ({:?}), m(tau_f) {:.3} kg; {}",
            s.mission,
            s.cutoff.t_s,
            s.cutoff.reason,
            s.final_mass_kg,
            errors.join(", ")
        );
    } else {
        say!(
        "{}: cut-off at {:.3} s ({:?}), m(tau_f) {:.3} kg; dr {:.3e} m, dV {:.3e} m/s, dgamma {:.3e} deg, di {:.3e} deg, de {:.3e}{}",
        s.mission,
        s.cutoff.t_s,
        s.cutoff.reason,
        s.final_mass_kg,
        e.delta_r_m,
        e.delta_v_mps,
        e.delta_gamma_deg,
        e.delta_i_deg,
        e.delta_e,
        e.delta_omega_deg
            .map_or(String::new(), |o| format!(", dOmega {o:.3e} deg"))
        );
    }
    say!(
        "{} cycles, {} failed; solve median {:.3} ms, worst {:.3} ms",
        c.count,
        c.failures,
        c.median_solve_ms,
        c.worst_solve_ms
    );
    say!(
        "wrote {0}/summary.json, {0}/cycles.csv and {0}/profile.csv",
        dir.display()
    );
    missed
}

/// Exit 3 with one line naming the largest error when the insertion is outside the
/// tolerances ([`crate::output::outcome`]).
fn missed_orbit(s: &crate::output::flight::FlightSummary) -> Result<(), Error> {
    let o = &s.outcome;
    if o.orbit_reached {
        return Ok(());
    }
    Err(Error::OrbitMissed(format!(
        "{}: orbit not reached: largest error {}; cut-off {:?} at {:.3} s, {} failed cycles",
        s.mission,
        o.largest_error
            .as_ref()
            .map_or("none".to_string(), |c| c.describe()),
        o.cutoff_reason,
        s.cutoff.t_s,
        o.failed_cycles
    )))
}
