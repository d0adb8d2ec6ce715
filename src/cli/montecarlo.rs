//! `ascent montecarlo MISSION --runs N [--seed S] [-j N] [--shard K/N|auto] [--resume]
//! [--max-seconds S] [--set K=V]... -o DIR [--quiet]` and `ascent merge DIR... -o OUT`.

use super::say;
use crate::app::montecarlo::campaign::{run_campaign, CampaignOptions, CampaignSummary};
use crate::app::montecarlo::merge::merge;
use crate::app::montecarlo::shard::{self, Shard};
use crate::error::{Error, InputError};
use crate::mission::load_mission;
use clap::Args;
use std::path::PathBuf;
use std::time::Duration;

/// Fly a dispersion campaign: each run draws its truth from the mission's `[dispersions]`
/// (from the seed and its index only) and flies `fly`'s closed loop with the guidance on
/// the nominal mission; one row per run in DIR/rows.jsonl and DIR/rows.csv (appended as
/// each completes), then DIR/summary.json, stats.md, stats.csv, histograms.svg and
/// worst_runs.svg (docs/campaigns.md). Exit 0 when every run reached the orbit, 3 when
/// any did not (everything written), 2 bad input, 1 a run-time failure (i/o).
#[derive(Debug, Args)]
pub struct MonteCarloArgs {
    /// The mission file (TOML; see docs/mission-format.md, "[dispersions]").
    pub mission: PathBuf,
    /// Runs of the whole campaign (indices 0..N).
    #[arg(long = "runs", value_name = "N")]
    pub runs: u64,
    #[arg(long = "seed", value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Runs flown at once (threads); default: the available cores.
    #[arg(short = 'j', long = "jobs", value_name = "N")]
    pub jobs: Option<usize>,
    /// Fly only shard K of N (runs i with i mod N = K), or `auto` from a job array
    /// (SLURM_ARRAY_TASK_ID/_MIN/_MAX/_COUNT, JOB_COMPLETION_INDEX or
    /// AWS_BATCH_JOB_ARRAY_INDEX with ASCENT_SHARD_COUNT).
    #[arg(long = "shard", value_name = "K/N|auto")]
    pub shard: Option<String>,
    /// Continue the campaign in DIR: skip the runs already recorded.
    #[arg(long = "resume")]
    pub resume: bool,
    /// Wall-clock cap of one run (s), checked at each guidance cycle; a run past it is
    /// recorded as `time_cap`.
    #[arg(long = "max-seconds", value_name = "S", default_value_t = 300.0)]
    pub max_seconds: f64,
    /// Override a mission key by its dotted path; may be repeated.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output directory.
    #[arg(short = 'o', long = "out")]
    pub out: PathBuf,
    /// No progress bar and no summary lines.
    #[arg(short = 'q', long = "quiet")]
    pub quiet: bool,
}

/// Merge the directories of a campaign's shards into one (refusing shards of another
/// mission, seed, run count or version; missing and duplicate run indices are reported).
/// Exit 0 when complete and every run reached the orbit, 3 when a run did not, 1 when
/// runs are missing (everything written either way), 2 bad input.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard directories written by `ascent montecarlo --shard`.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    #[arg(short = 'o', long = "out")]
    pub out: PathBuf,
    #[arg(short = 'q', long = "quiet")]
    pub quiet: bool,
}

fn parse_shard(arg: &Option<String>) -> Result<Shard, Error> {
    match arg.as_deref() {
        None => Ok(Shard::WHOLE),
        Some("auto") => shard::from_env(&|k| std::env::var(k).ok()),
        Some(s) => shard::parse(s),
    }
}

pub fn run(args: &MonteCarloArgs) -> Result<(), Error> {
    let bad = |field: &str, msg: &str| Error::Input(InputError::new("montecarlo", field, msg));
    if args.runs == 0 {
        return Err(bad("--runs", "expected a whole number >= 1"));
    }
    if !(args.max_seconds > 0.0 && args.max_seconds.is_finite()) {
        return Err(bad("--max-seconds", "expected a number of seconds > 0"));
    }
    if args.jobs == Some(0) {
        return Err(bad("--jobs", "expected a whole number >= 1"));
    }
    let shard = parse_shard(&args.shard)?;
    let mission = load_mission(&args.mission, &args.set)?;
    let opts = CampaignOptions {
        runs: args.runs,
        seed: args.seed,
        jobs: args
            .jobs
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
        shard,
        resume: args.resume,
        max_run: Some(Duration::from_secs_f64(args.max_seconds)),
        quiet: args.quiet,
    };
    let s = run_campaign(&mission, &opts, &args.out)?;
    report(&s, &args.out, args.quiet)?;
    verdict(&s)
}

pub fn run_merge(args: &MergeArgs) -> Result<(), Error> {
    let s = merge(&args.dirs, &args.out)?;
    if !s.duplicate_runs.is_empty() {
        eprintln!(
            "warning: {} run(s) recorded in more than one shard (first copy kept): {}",
            s.duplicate_runs.len(),
            list(&s.duplicate_runs)
        );
    }
    report(&s, &args.out, args.quiet)?;
    if !s.missing_runs.is_empty() {
        return Err(Error::Other(format!(
            "{}: campaign incomplete: {} of {} runs missing: {} (merged output written to {})",
            s.manifest.mission,
            s.missing_runs.len(),
            s.manifest.runs,
            list(&s.missing_runs),
            args.out.display()
        )));
    }
    verdict(&s)
}

/// "0, 4, 8, ... (12 in all)" for long lists.
fn list(v: &[u64]) -> String {
    let head: Vec<String> = v.iter().take(20).map(|i| i.to_string()).collect();
    if v.len() > 20 {
        format!("{}, ... ({} in all)", head.join(", "), v.len())
    } else {
        head.join(", ")
    }
}

fn report(s: &CampaignSummary, out: &std::path::Path, quiet: bool) -> Result<(), Error> {
    if quiet {
        return Ok(());
    }
    say!(
        "{}: {}; wall {:.1} s",
        s.manifest.mission,
        s.stats.success_sentence(),
        s.wall_s
    );
    say!(
        "wrote {0}/rows.jsonl, rows.csv, summary.json, stats.md, stats.csv, histograms.svg, worst_runs.svg",
        out.display()
    );
    Ok(())
}

fn verdict(s: &CampaignSummary) -> Result<(), Error> {
    let st = &s.stats;
    if st.orbit_reached == st.runs {
        Ok(())
    } else {
        Err(Error::OrbitMissed(format!(
            "{}: {} of {} runs did not reach the orbit",
            s.manifest.mission,
            st.runs - st.orbit_reached,
            st.runs
        )))
    }
}
