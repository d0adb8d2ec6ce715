//! `ascent merge DIR... -o OUT`: join shard directories into one campaign. Every shard
//! must be of the same campaign (mission hash, seed, run count, version); the merged
//! rows are the union by run index, sorted, with missing and duplicate indices reported.

use super::campaign::{
    read_manifest, read_rows, write_rows, write_statistics, CampaignSummary, Manifest,
};
use super::shard::Shard;
use super::stats::CampaignStats;
use crate::error::{Error, InputError};
use crate::output::campaign_row::RunRow;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Merge `dirs` into `out`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<CampaignSummary, Error> {
    let clock = Instant::now();
    let Some(first) = dirs.first() else {
        return Err(Error::Input(InputError::new(
            "merge",
            "DIR",
            "expected at least one campaign directory",
        )));
    };
    let base = read_manifest(first)?;
    let mut rows: BTreeMap<u64, RunRow> = BTreeMap::new();
    let mut duplicates = Vec::new();
    for d in dirs {
        let m = read_manifest(d)?;
        let differs = |what: &str, a: String, b: String| {
            Error::Input(InputError::new(
                d.join("campaign.json").display().to_string(),
                what,
                format!(
                    "another campaign than {}: {what} {b} there, {a} in {}",
                    first.display(),
                    first.display()
                ),
            ))
        };
        if m.mission_hash != base.mission_hash {
            return Err(differs(
                "mission_hash",
                base.mission_hash.clone(),
                m.mission_hash,
            ));
        }
        if m.seed != base.seed {
            return Err(differs("seed", base.seed.to_string(), m.seed.to_string()));
        }
        if m.runs != base.runs {
            return Err(differs("runs", base.runs.to_string(), m.runs.to_string()));
        }
        if m.version != base.version {
            return Err(differs("version", base.version.clone(), m.version));
        }
        for r in read_rows(&d.join("rows.jsonl"))? {
            if r.run >= base.runs {
                continue;
            }
            match rows.entry(r.run) {
                std::collections::btree_map::Entry::Occupied(_) => duplicates.push(r.run),
                std::collections::btree_map::Entry::Vacant(v) => {
                    v.insert(r);
                }
            }
        }
    }
    duplicates.sort_unstable();
    duplicates.dedup();
    let missing: Vec<u64> = (0..base.runs).filter(|i| !rows.contains_key(i)).collect();
    let rows: Vec<RunRow> = rows.into_values().collect();
    let manifest = Manifest {
        shard: Shard::WHOLE,
        ..base
    };
    std::fs::create_dir_all(out).map_err(|source| Error::Io {
        path: out.display().to_string(),
        source,
    })?;
    let json = serde_json::to_vec_pretty(&manifest).map_err(|e| Error::Other(e.to_string()))?;
    crate::output::write_atomic(&out.join("campaign.json"), &json)?;
    write_rows(out, &manifest.drawn, &rows)?;
    let summary = CampaignSummary {
        stats: CampaignStats::of(&rows),
        manifest,
        missing_runs: missing,
        duplicate_runs: duplicates,
        wall_s: clock.elapsed().as_secs_f64(),
        flown_now: 0,
        jobs: 0,
    };
    write_statistics(out, &summary, &rows)?;
    Ok(summary)
}
