//! `ascent` binary: parse the command line, dispatch, map errors to exit codes
//! (see [`ascent::error::Error::exit_code`]: 2 bad input, 1 failure).

use ascent::cli::{check, completions, export, fly, plan, plot, robustness, sweep, Cli, Command};
use clap::Parser;

fn main() {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Check(args) => check::run(args),
        Command::Plan(args) => plan::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Fly(args) => fly::run(args),
        Command::Robustness(args) => robustness::run(args),
        Command::Export(args) => export::run(args),
        Command::Completions(args) => completions::run_completions(args),
        Command::Man(args) => completions::run_man(args),
        Command::Schema(args) => completions::run_schema(args),
    };
    if let Err(e) = result {
        if e.is_broken_pipe() {
            return;
        }
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}
