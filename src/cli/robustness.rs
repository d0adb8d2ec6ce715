//! `ascent robustness MISSION [--solver fd|fpi|both] [--guesses FILE|builtin] [--guess ID]...
//! [--max-seconds S] [--jobs N] [--set K=V]... [--format csv|jsonl|markdown] [-o FILE] [--quiet]`.

use crate::app::progress::progress;
use crate::app::robustness::{
    builtin_guesses, cases, render, run_case_guarded, run_case_in_child, run_matrix, Format, Worker,
};
use crate::error::{Error, InputError};
use crate::mission::{load_guesses, load_mission, EndoSolver, Mission, RobustnessGuess};
use crate::output::write_atomic;
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Which atmospheric solvers to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SolverChoice {
    Fd,
    Fpi,
    Both,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormatChoice {
    Csv,
    Jsonl,
    #[value(alias = "md")]
    Markdown,
}

/// Cold-start robustness (Sec. 7.3, Tables 7.2-7.4): plan the mission from lift-off from
/// each initial guess with each solver, in parallel, and print the work/fail matrix (one
/// row per guess and solver; docs/output-format.md). Failed and timed-out cases are rows,
/// not errors: the exit status is 0 when the matrix was produced, 2 on bad input.
#[derive(Debug, Args)]
pub struct RobustnessArgs {
    /// The mission file (TOML; see docs/mission-format.md).
    pub mission: PathBuf,
    #[arg(long = "solver", value_enum, default_value = "both")]
    pub solver: SolverChoice,
    /// Where the guesses come from: the mission's own `[[robustness.guesses]]` (default),
    /// the `[[robustness.guesses]]` of another TOML file, or `builtin` (Table 7.2, 7.3 or
    /// 7.4 for missions named ch7-m1, ch7-m2, ch7-m3).
    #[arg(long = "guesses", value_name = "FILE|builtin")]
    pub guesses: Option<String>,
    /// Run only the guess with this id; may be repeated.
    #[arg(long = "guess", value_name = "ID")]
    pub guess: Vec<u32>,
    /// Wall-clock cap per case (s): each case runs in its own process, stopped at the cap
    /// (a `timeout` row). 0: no cap, the cases run in this process.
    #[arg(long = "max-seconds", value_name = "S", default_value_t = 60.0)]
    pub max_seconds: f64,
    /// Cases run at once (default: the number of CPUs).
    #[arg(short = 'j', long = "jobs", value_name = "N")]
    pub jobs: Option<usize>,
    /// Override a mission key for every case, e.g. `--set endo.q_limit=false`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    #[arg(long = "format", value_enum, default_value = "csv")]
    pub format: FormatChoice,
    /// Output file; standard output if absent.
    #[arg(short = 'o', long = "out")]
    pub out: Option<PathBuf>,
    /// No progress bar (it is shown on standard error only when that is a terminal).
    #[arg(short = 'q', long = "quiet")]
    pub quiet: bool,
    /// Internal: run as one case's worker process, ending when the parent's pipe on
    /// standard input closes.
    #[arg(long = "worker", hide = true)]
    pub worker: bool,
}

/// The guesses named by `--guesses` (or the mission's), filtered by `--guess`.
fn guesses(args: &RobustnessArgs, mission: &Mission) -> Result<Vec<RobustnessGuess>, Error> {
    let all = match args.guesses.as_deref() {
        None => mission.robustness.clone(),
        Some("builtin") => builtin_guesses(&mission.name).ok_or_else(|| {
            InputError::new(
                "--guesses",
                "builtin",
                format!(
                    "built-in guesses exist for missions named ch7-m1, ch7-m2 and ch7-m3 (Tables 7.2-7.4), not for '{}'",
                    mission.name
                ),
            )
        })?,
        Some(file) => load_guesses(Path::new(file), mission)?,
    };
    if all.is_empty() {
        let from = args
            .guesses
            .clone()
            .unwrap_or_else(|| args.mission.display().to_string());
        return Err(InputError::new(
            from,
            "robustness.guesses",
            "expected at least one [[robustness.guesses]] entry (or --guesses FILE|builtin)",
        )
        .into());
    }
    if let Some(id) = args
        .guess
        .iter()
        .find(|id| !all.iter().any(|g| g.id == **id))
    {
        let ids: Vec<String> = all.iter().map(|g| g.id.to_string()).collect();
        return Err(InputError::new(
            "--guess",
            id.to_string(),
            format!("expected one of the guess ids {}", ids.join(", ")),
        )
        .into());
    }
    Ok(all
        .into_iter()
        .filter(|g| args.guess.is_empty() || args.guess.contains(&g.id))
        .collect())
}

/// The command line of one case's worker process (the case's `--guess` and `--solver`
/// are appended by [`run_case_in_child`]).
fn worker_args(args: &RobustnessArgs) -> Vec<String> {
    let mut w: Vec<String> = vec![
        "robustness".into(),
        args.mission.display().to_string(),
        "--max-seconds".into(),
        "0".into(),
        "--jobs".into(),
        "1".into(),
        "--format".into(),
        "jsonl".into(),
        "--quiet".into(),
        "--worker".into(),
    ];
    if let Some(g) = &args.guesses {
        w.extend(["--guesses".into(), g.clone()]);
    }
    for s in &args.set {
        w.extend(["--set".into(), s.clone()]);
    }
    w
}

pub fn run(args: &RobustnessArgs) -> Result<(), Error> {
    if args.worker {
        crate::app::isolate::exit_when_parent_dies();
    }
    let mission = load_mission(&args.mission, &args.set)?;
    let guesses = guesses(args, &mission)?;
    if !(args.max_seconds.is_finite() && args.max_seconds >= 0.0) {
        return Err(InputError::new(
            "--max-seconds",
            "",
            format!("expected a time >= 0 s, got {}", args.max_seconds),
        )
        .into());
    }
    let jobs = match args.jobs {
        Some(0) => {
            return Err(InputError::new("--jobs", "", "expected at least 1 job, got 0").into())
        }
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let solvers = match args.solver {
        SolverChoice::Fd => vec![EndoSolver::Fd],
        SolverChoice::Fpi => vec![EndoSolver::Fpi],
        SolverChoice::Both => vec![EndoSolver::Fpi, EndoSolver::Fd],
    };
    let cases = cases(&guesses, &solvers);
    let bar = progress(cases.len() as u64, args.quiet);
    let tick = || bar.inc();
    let rows = if args.max_seconds == 0.0 {
        // Condition drops placed once for all cases (each child process places its own).
        let mission = crate::app::plan::placed(&mission)?;
        run_matrix(&cases, jobs, |c| run_case_guarded(&mission, c), &tick)?
    } else {
        let worker = Worker {
            exe: std::env::current_exe().map_err(|source| Error::Io {
                path: "the ascent executable".into(),
                source,
            })?,
            args: worker_args(args),
            cap: Some(Duration::from_secs_f64(args.max_seconds)),
        };
        run_matrix(
            &cases,
            jobs,
            |c| run_case_in_child(&worker, &mission.name, c),
            &tick,
        )?
    };
    bar.finish();
    let format = match args.format {
        FormatChoice::Csv => Format::Csv,
        FormatChoice::Jsonl => Format::Jsonl,
        FormatChoice::Markdown => Format::Markdown,
    };
    let bytes = render(&rows, format)?;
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
