//! `ascent sweep MISSION --over KEY=START:STOP:STEP [--format csv|jsonl] [-o FILE]
//! [--plot FILE.svg] [--quiet]`.

use crate::app::progress::progress;
use crate::app::sweep::{parse_over, render, render_row, sweep_streaming};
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
/// m(tau_f), solve ms). Every value is validated before anything is solved. Rows stream
/// to standard output in order as they complete. Failed cases are rows that say so; the
/// exit status is 0 only when every case converged, else 1 (every row still written).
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
    // Every value is checked before anything is solved: bad input exits 2 at once.
    let cases = values
        .iter()
        .map(|&v| {
            let mut ov = args.set.clone();
            ov.push(format!("{key}={v}"));
            load_mission(&args.mission, &ov).map(|m| (v, m))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let jsonl = args.format == Format::Jsonl;
    let bar = progress(values.len() as u64, args.quiet);
    let mut stdout = std::io::stdout().lock();
    let mut closed = false;
    let mut failure: Option<Error> = None;
    let streamed = args.out.is_none();
    let mut first = true;
    let rows = sweep_streaming(&key, &cases, &|| bar.inc(), |row| {
        if !streamed {
            return true;
        }
        let written = render_row(row, jsonl, first).and_then(|bytes| {
            stdout
                .write_all(&bytes)
                .and_then(|()| stdout.flush())
                .map_err(|source| Error::Io {
                    path: "stdout".into(),
                    source,
                })
        });
        first = false;
        match written {
            Ok(()) => true,
            Err(e) if e.is_broken_pipe() => {
                closed = true;
                false
            }
            Err(e) => {
                failure = Some(e);
                false
            }
        }
    });
    bar.finish();
    if closed {
        // The reader has gone (`| head`): end quietly, as cat does.
        return Ok(());
    }
    if let Some(e) = failure {
        return Err(e);
    }
    if let Some(p) = &args.out {
        write_atomic(p, &render(&rows, jsonl)?)?;
    }
    if let Some(p) = &args.plot {
        let name = args.mission.file_stem().map_or_else(
            || args.mission.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        write_atomic(p, render_sweep(&name, &rows)?.as_bytes())?;
    }
    let failed = rows.iter().filter(|r| !r.converged).count();
    if failed > 0 {
        return Err(Error::Other(format!(
            "sweep: {failed} of {} cases did not converge (every row is written; the failed rows say why)",
            rows.len()
        )));
    }
    Ok(())
}
