//! `ascent sweep MISSION --over KEY=START:STOP:STEP [--format csv|jsonl] [-o FILE]
//! [--plot FILE.svg] [--quiet]`.

use crate::app::progress::progress;
use crate::app::sweep::{parse_over, render, sweep};
use crate::error::{Error, InputError};
use crate::mission::load_mission;
use crate::output::plot::render_sweep;
use crate::output::write_atomic;
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::PathBuf;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Csv,
    Jsonl,
}

/// Run one plan per value of a mission key, in parallel over the cores, and write one
/// row per case (value, converged, tau_1, tau_meco - tau_1, coast, stage-3 burn, tau_f,
/// m(tau_f), solve ms). Failed cases are rows that say so.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The mission file (TOML; see docs/mission-format.md).
    pub mission: PathBuf,
    /// The key and range, e.g. `target.insertion_altitude_km=185.2:485.2:100` (STOP included).
    #[arg(long = "over", value_name = "KEY=START:STOP:STEP")]
    pub over: String,
    #[arg(long = "format", value_enum, default_value = "csv")]
    pub format: Format,
    /// Output file; standard output if absent.
    #[arg(short = 'o', long = "out")]
    pub out: Option<PathBuf>,
    /// Further overrides applied to every case.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Also draw final mass, coast time and stage-3 burn against the swept value (SVG).
    #[arg(long = "plot", value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// No progress bar (it is shown on standard error only when that is a terminal).
    #[arg(short = 'q', long = "quiet")]
    pub quiet: bool,
}

pub fn run(args: &SweepArgs) -> Result<(), Error> {
    let (key, values) = parse_over(&args.over).map_err(|m| InputError::new("--over", "", m))?;
    // Validate the mission and the key once before fanning out, so bad input exits 2.
    let mut first = args.set.clone();
    first.push(format!("{key}={}", values[0]));
    load_mission(&args.mission, &first)?;
    let load = |v: f64| {
        let mut ov = args.set.clone();
        ov.push(format!("{key}={v}"));
        load_mission(&args.mission, &ov).map_err(Error::from)
    };
    let bar = progress(values.len() as u64, args.quiet);
    let rows = sweep(&key, &values, load, &|| bar.inc());
    bar.finish();
    let bytes = render(&rows, args.format == Format::Jsonl)?;
    if let Some(p) = &args.plot {
        let name = args.mission.file_stem().map_or_else(
            || args.mission.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        write_atomic(p, render_sweep(&name, &rows)?.as_bytes())?;
    }
    match &args.out {
        Some(p) => write_atomic(p, &bytes),
        None => std::io::stdout()
            .write_all(&bytes)
            .map_err(|source| Error::Io {
                path: "stdout".into(),
                source,
            }),
    }
}
