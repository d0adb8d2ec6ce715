//! A campaign directory: `campaign.json` (what it is), `rows.jsonl` and `rows.csv` (one
//! line per finished run, appended and flushed as each run completes), and, when the
//! runs are done, `summary.json`, `stats.md`, `stats.csv`, `histograms.svg` and
//! `worst_runs.svg` (docs/campaigns.md).

use super::draw::value_names;
use super::run::fly_run;
use super::shard::Shard;
use super::stats::CampaignStats;
use crate::error::{Error, InputError};
use crate::mission::Mission;
use crate::output::campaign_row::{csv_header, csv_record, RunRow};
use crate::output::write_atomic;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// What a campaign directory holds: enough to refuse merging it with another campaign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Manifest {
    /// `ascent` version that flew it.
    pub version: String,
    pub mission: String,
    /// FNV-1a 64 of the resolved mission as JSON without its file path, in hex: two
    /// campaigns with equal hashes fly the same mission, dispersions and options.
    pub mission_hash: String,
    pub seed: u64,
    /// Runs of the whole campaign (0..runs), of which this shard flies its share.
    pub runs: u64,
    pub shard: Shard,
    /// Names of the drawn values (the `drawn.*` columns of rows.csv).
    pub drawn: Vec<String>,
}

/// FNV-1a 64 over bytes.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// [`Manifest::mission_hash`] of a mission.
pub fn mission_hash(mission: &Mission) -> String {
    let mut v = serde_json::to_value(mission).unwrap_or(serde_json::Value::Null);
    if let Some(o) = v.as_object_mut() {
        o.remove("file");
    }
    format!("{:016x}", fnv1a(v.to_string().as_bytes()))
}

/// A campaign to fly.
#[derive(Debug, Clone)]
pub struct CampaignOptions {
    pub runs: u64,
    pub seed: u64,
    pub jobs: usize,
    pub shard: Shard,
    pub resume: bool,
    /// Wall-clock cap of one run.
    pub max_run: Option<Duration>,
    pub quiet: bool,
}

/// The outcome of flying (or merging) a campaign.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct CampaignSummary {
    #[serde(flatten)]
    pub manifest: Manifest,
    pub stats: CampaignStats,
    /// Runs of this directory's share that are absent (an interrupted shard, a missing
    /// shard in a merge).
    pub missing_runs: Vec<u64>,
    /// Runs found more than once in a merge (the first copy is kept).
    pub duplicate_runs: Vec<u64>,
    /// Wall time of this invocation (s).
    pub wall_s: f64,
    /// Runs flown by this invocation (a resume skips the recorded ones).
    pub flown_now: u64,
    pub jobs: usize,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Read rows.jsonl: every complete line (an interrupted write leaves at most a partial
/// last line, which is dropped).
pub fn read_rows(path: &Path) -> Result<Vec<RunRow>, Error> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io(path)(e)),
    };
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    let mut rows = Vec::with_capacity(lines.len());
    for (k, line) in lines.iter().enumerate() {
        match serde_json::from_str::<RunRow>(line) {
            Ok(r) => rows.push(r),
            Err(_) if k + 1 == lines.len() && !text.ends_with('\n') => {}
            Err(e) => {
                return Err(Error::Input(InputError::new(
                    path.display().to_string(),
                    format!("line {}", k + 1),
                    format!("not a run row: {e}"),
                )))
            }
        }
    }
    Ok(rows)
}

/// Read campaign.json.
pub fn read_manifest(dir: &Path) -> Result<Manifest, Error> {
    let path = dir.join("campaign.json");
    let bytes = std::fs::read(&path).map_err(io(&path))?;
    serde_json::from_slice(&bytes).map_err(|e| {
        Error::Input(InputError::new(
            path.display().to_string(),
            "",
            format!("not a campaign manifest: {e}"),
        ))
    })
}

fn csv_line(fields: &[String]) -> Result<Vec<u8>, Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(fields)
        .map_err(|e| Error::Other(e.to_string()))?;
    w.into_inner().map_err(|e| Error::Other(e.to_string()))
}

/// rows.jsonl and rows.csv for `rows` (sorted), written whole.
pub fn write_rows(dir: &Path, names: &[String], rows: &[RunRow]) -> Result<(), Error> {
    let mut jsonl = Vec::new();
    let mut csv = csv_line(&csv_header(names))?;
    for r in rows {
        jsonl.extend(serde_json::to_vec(r).map_err(|e| Error::Other(e.to_string()))?);
        jsonl.push(b'\n');
        csv.extend(csv_line(&csv_record(r))?);
    }
    write_atomic(&dir.join("rows.jsonl"), &jsonl)?;
    write_atomic(&dir.join("rows.csv"), &csv)
}

/// Appends rows to both files, flushing each.
struct Appender {
    jsonl: std::fs::File,
    csv: std::fs::File,
    dir: PathBuf,
}

impl Appender {
    fn open(dir: &Path) -> Result<Self, Error> {
        let open = |name: &str| {
            let p = dir.join(name);
            std::fs::OpenOptions::new()
                .append(true)
                .open(&p)
                .map_err(io(&p))
        };
        Ok(Self {
            jsonl: open("rows.jsonl")?,
            csv: open("rows.csv")?,
            dir: dir.to_path_buf(),
        })
    }

    fn append(&mut self, row: &RunRow) -> Result<(), Error> {
        let mut line = serde_json::to_vec(row).map_err(|e| Error::Other(e.to_string()))?;
        line.push(b'\n');
        let p = self.dir.join("rows.jsonl");
        self.jsonl.write_all(&line).map_err(io(&p))?;
        self.jsonl.flush().map_err(io(&p))?;
        let p = self.dir.join("rows.csv");
        self.csv
            .write_all(&csv_line(&csv_record(row))?)
            .map_err(io(&p))?;
        self.csv.flush().map_err(io(&p))
    }
}

/// Fly a campaign (its shard) into `dir` and write its statistics.
pub fn run_campaign(
    mission: &Mission,
    opts: &CampaignOptions,
    dir: &Path,
) -> Result<CampaignSummary, Error> {
    let clock = Instant::now();
    // Condition drops (a fairing at an altitude) are placed once, by the nominal plan.
    let mission = &crate::app::plan::placed(mission)?;
    let names = value_names(&mission.dispersions, mission);
    let manifest = Manifest {
        version: env!("CARGO_PKG_VERSION").to_string(),
        mission: mission.name.clone(),
        mission_hash: mission_hash(mission),
        seed: opts.seed,
        runs: opts.runs,
        shard: opts.shard,
        drawn: names.clone(),
    };
    let bad_dir = |msg: String| Error::Input(InputError::new(dir.display().to_string(), "-o", msg));
    let existing = dir.join("campaign.json").exists();
    let mut done = Vec::new();
    if existing {
        let old = read_manifest(dir)?;
        if !opts.resume {
            return Err(bad_dir(
                "already holds a campaign: give --resume to continue it, or another directory"
                    .into(),
            ));
        }
        if old != manifest {
            return Err(bad_dir(format!(
                "holds another campaign (mission {} hash {}, seed {}, {} runs, shard {}/{}, version {}); it cannot be resumed as this one",
                old.mission, old.mission_hash, old.seed, old.runs, old.shard.index, old.shard.count, old.version
            )));
        }
        done = read_rows(&dir.join("rows.jsonl"))?;
        done.retain(|r| r.run < opts.runs && opts.shard.owns(r.run));
        done.sort_by_key(|r| r.run);
        done.dedup_by_key(|r| r.run);
    } else {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let json = serde_json::to_vec_pretty(&manifest).map_err(|e| Error::Other(e.to_string()))?;
        write_atomic(&dir.join("campaign.json"), &json)?;
    }
    // Both row files are rewritten from the rows read (dropping a partial last line).
    write_rows(dir, &names, &done)?;
    let have: std::collections::HashSet<u64> = done.iter().map(|r| r.run).collect();
    let pending: Vec<u64> = (0..opts.runs)
        .filter(|&i| opts.shard.owns(i) && !have.contains(&i))
        .collect();
    let bar = crate::app::progress::progress(pending.len() as u64, opts.quiet);
    let appender = Mutex::new(Appender::open(dir)?);
    let new_rows = Mutex::new(Vec::new());
    let first_error: Mutex<Option<Error>> = Mutex::new(None);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.max(1))
        .build()
        .map_err(|e| Error::Other(format!("thread pool: {e}")))?;
    pool.install(|| {
        pending.par_iter().with_max_len(1).for_each(|&i| {
            if first_error.lock().map_or(true, |e| e.is_some()) {
                return;
            }
            let row = fly_run(mission, opts.seed, i, opts.max_run);
            let written = appender
                .lock()
                .map_err(|_| Error::Other("row writer poisoned".into()))
                .and_then(|mut a| a.append(&row));
            match written {
                Ok(()) => {
                    if let Ok(mut v) = new_rows.lock() {
                        v.push(row);
                    }
                }
                Err(e) => {
                    if let Ok(mut slot) = first_error.lock() {
                        slot.get_or_insert(e);
                    }
                }
            }
            bar.inc();
        })
    });
    bar.finish();
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    let mut rows = done;
    let flown_now = new_rows.lock().map_or(0, |v| v.len()) as u64;
    rows.extend(new_rows.into_inner().unwrap_or_default());
    rows.sort_by_key(|r| r.run);
    // Sorted by run for the reader; the appended files had completion order.
    write_rows(dir, &names, &rows)?;
    let missing = (0..opts.runs)
        .filter(|&i| opts.shard.owns(i) && rows.binary_search_by_key(&i, |r| r.run).is_err())
        .collect();
    let summary = CampaignSummary {
        stats: CampaignStats::of(&rows),
        manifest,
        missing_runs: missing,
        duplicate_runs: Vec::new(),
        wall_s: clock.elapsed().as_secs_f64(),
        flown_now,
        jobs: opts.jobs,
    };
    write_statistics(dir, &summary, &rows)?;
    Ok(summary)
}

/// summary.json, stats.md, stats.csv and the plots.
pub fn write_statistics(dir: &Path, s: &CampaignSummary, rows: &[RunRow]) -> Result<(), Error> {
    let json = serde_json::to_vec_pretty(s).map_err(|e| Error::Other(e.to_string()))?;
    let m = &s.manifest;
    let title = format!(
        "{}: {} runs (seed {}{})",
        m.mission,
        s.stats.runs,
        m.seed,
        if m.shard.count > 1 {
            format!(", shard {}/{}", m.shard.index, m.shard.count)
        } else {
            String::new()
        }
    );
    let histograms = crate::output::plot::campaign::render_histograms(&title, rows)?;
    let worst = crate::output::plot::campaign::render_worst(&title, rows)?;
    write_atomic(&dir.join("stats.md"), s.stats.markdown(&title).as_bytes())?;
    write_atomic(&dir.join("stats.csv"), s.stats.csv().as_bytes())?;
    write_atomic(&dir.join("histograms.svg"), histograms.as_bytes())?;
    write_atomic(&dir.join("worst_runs.svg"), worst.as_bytes())?;
    write_atomic(&dir.join("summary.json"), &json)
}
