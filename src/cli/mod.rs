//! The `ascent` command line (clap derive). Each subcommand has its own module with an
//! argument struct and a `run` function returning [`crate::error::Error`]; `main` only
//! parses, dispatches and maps errors to exit codes ([`EXIT_STATUSES`]).

pub mod check;
pub mod completions;
pub mod export;
pub mod fly;
pub mod montecarlo;
pub mod plan;
pub mod plot;
pub mod robustness;
pub mod sweep;

use clap::{Parser, Subcommand};

/// `println!` for the commands' reports: a write error (standard output closed, as under
/// `| head`) comes back as an [`crate::error::Error::Io`] that `main` ends quietly on,
/// instead of the panic of `println!`.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*).map_err(|source| crate::error::Error::Io {
            path: "standard output".into(),
            source,
        })?;
    }};
}
pub(crate) use say;

/// Every exit status of `ascent` and its meaning: the one table that README.md,
/// docs/guide.md and `ascent --help` show (`tests/cli_exit_status.rs` checks that they
/// agree with it).
pub const EXIT_STATUSES: &[(i32, &str)] = &[
    (
        0,
        "success (also when the reader of standard output goes away, e.g. `ascent sweep` piped into `head`)",
    ),
    (
        1,
        "a solver or the guidance did not converge (the message gives the residual and the iteration count), a `sweep` with a case that did not converge (every row is still written), or another run-time failure",
    ),
    (
        2,
        "bad input: a mission or vehicle file, a `--set`, a command-line value, an output destination that cannot be written, or a run directory given to `plot`; nothing is solved or written",
    ),
    (
        3,
        "the orbit was not reached: a `fly` whose insertion is outside the target tolerances, or a `montecarlo` campaign with any run that did not reach it (its outputs are written)",
    ),
];

/// The `--help` footer: [`EXIT_STATUSES`] as a list.
pub fn exit_status_help() -> String {
    let mut s = String::from("Exit status:\n");
    for (code, meaning) in EXIT_STATUSES {
        s.push_str(&format!("  {code}  {meaning}\n"));
    }
    s
}

/// Propellant-optimal launch-vehicle ascent planning after "A fixed-point framework for
/// launch vehicle ascent guidance".
#[derive(Debug, Parser)]
#[command(
    name = "ascent",
    version,
    about,
    long_about = None,
    after_help = exit_status_help()
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Validate a mission file and print the resolved mission in words.
    Check(check::CheckArgs),
    /// Solve the ascent and write summary.json and profile.csv.
    Plan(plan::PlanArgs),
    /// Plan once per value of a mission key, in parallel; one row per case.
    Sweep(sweep::SweepArgs),
    /// Draw the outputs of `plan` as one SVG sheet of profiles (several runs overlaid).
    Plot(plot::PlotArgs),
    /// Fly the mission in closed loop against the truth model; write summary.json,
    /// cycles.csv and profile.csv.
    Fly(fly::FlyArgs),
    /// Plan from lift-off from each initial guess (Tables 7.2-7.4) with each solver, in
    /// parallel with a time cap per case; print the work/fail matrix.
    Robustness(robustness::RobustnessArgs),
    /// Write a plan or fly output directory as a CCSDS OEM (or OPM) in GCRF, EME2000 or
    /// the Earth-fixed frame.
    Export(export::ExportArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions(completions::CompletionsArgs),
    /// Print the manual page (roff), or write one page per subcommand with -o DIR.
    Man(completions::ManArgs),
    /// Print the JSON Schema of a JSON output (plan, fly and campaign summaries, campaign rows and manifest).
    Schema(completions::SchemaArgs),
    /// Fly a dispersion campaign (Monte Carlo) of closed-loop flights, in parallel or as
    /// one shard of a job array; rows, statistics and plots in a directory.
    Montecarlo(montecarlo::MonteCarloArgs),
    /// Merge the shard directories of one campaign into its rows and statistics.
    Merge(montecarlo::MergeArgs),
}
