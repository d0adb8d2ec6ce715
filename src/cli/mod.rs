//! The `ascent` command line (clap derive). Each subcommand has its own module with an
//! argument struct and a `run` function returning [`crate::error::Error`]; `main` only
//! parses, dispatches and maps errors to exit codes (0 ok, 1 failure, 2 bad input).

pub mod check;
pub mod fly;
pub mod montecarlo;
pub mod plan;
pub mod plot;
pub mod robustness;
pub mod sweep;

use clap::{Parser, Subcommand};

/// Propellant-optimal launch-vehicle ascent planning after "A fixed-point framework for
/// launch vehicle ascent guidance".
///
/// Exit status: 0 success, 1 a solver failed to converge (or another run-time failure),
/// 2 bad input (mission or vehicle file, command-line value), 3 the orbit was not reached
/// (`fly`, `montecarlo`; outputs written).
#[derive(Debug, Parser)]
#[command(
    name = "ascent",
    version,
    about,
    long_about = None,
    after_help = "Exit status: 0 success; 1 a solver did not converge (or another run-time failure); \
                  2 bad input (mission or vehicle file, command-line value); 3 the orbit was not reached \
                  (a `fly` outside its insertion tolerances, a `montecarlo` with any unsuccessful run; outputs written)."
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
    /// Fly a dispersion campaign (Monte Carlo) of closed-loop flights, in parallel or as
    /// one shard of a job array; rows, statistics and plots in a directory.
    Montecarlo(montecarlo::MonteCarloArgs),
    /// Merge the shard directories of one campaign into its rows and statistics.
    Merge(montecarlo::MergeArgs),
}
