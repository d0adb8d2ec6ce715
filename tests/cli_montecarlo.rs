//! `ascent montecarlo` and `ascent merge` (issue 16): with every sigma zero each run is
//! the nominal `fly`; shards merge to the rows of the unsplit campaign; resume keeps the
//! finished runs; failures are rows; merge refuses another campaign and reports gaps.

mod common;
use common::cli::{ascent, tmpdir};

use ascent::app::montecarlo::campaign::read_rows;
use ascent::app::montecarlo::run::fly_run;
use ascent::output::campaign_row::{RunOutcome, RunRow};
use std::path::Path;

/// Every kind of dispersion with zero spread.
const ZERO: &[&str] = &[
    "dispersions.segments.all.thrust={dist=\"normal\",sigma=0}",
    "dispersions.segments.all.mass_flow={dist=\"truncated_normal\",sigma=0,low=-0.1,high=0.1}",
    "dispersions.segments.all.propellant={dist=\"uniform\",low=0,high=0}",
    "dispersions.segments.all.jettison={dist=\"normal\",sigma=0}",
    "dispersions.start_mass_kg={dist=\"normal\",sigma=0}",
    "dispersions.axial_coefficient={dist=\"normal\",sigma=0}",
    "dispersions.normal_coefficient={dist=\"normal\",sigma=0}",
    "dispersions.density.bias={dist=\"normal\",sigma=0}",
    "dispersions.density.sigma=0",
    "dispersions.wind.speed_mps={dist=\"uniform\",low=0,high=0}",
    "dispersions.wind.peak_altitude_m=12000",
    "dispersions.wind.width_m=5000",
    "dispersions.wind.turbulence_sigma_mps=0",
];

fn assert_same_as_fly(row: &RunRow, fly: &ascent::output::flight::FlightSummary, tag: &str) {
    assert_eq!(row.outcome, RunOutcome::OrbitReached, "{tag}: {row:?}");
    let e = &fly.errors;
    assert_eq!(row.final_mass_kg, Some(fly.final_mass_kg), "{tag}");
    assert_eq!(row.delta_r_m, Some(e.delta_r_m), "{tag}");
    assert_eq!(row.delta_v_mps, Some(e.delta_v_mps), "{tag}");
    assert_eq!(row.delta_gamma_deg, Some(e.delta_gamma_deg), "{tag}");
    assert_eq!(row.delta_i_deg, Some(e.delta_i_deg), "{tag}");
    assert_eq!(row.delta_e, Some(e.delta_e), "{tag}");
    assert_eq!(row.delta_omega_deg, e.delta_omega_deg, "{tag}");
    assert_eq!(row.reserve_kg, Some(fly.outcome.reserve_kg), "{tag}");
    assert_eq!(row.cycles, Some(fly.cycles.count), "{tag}");
    assert_eq!(row.peak_q_pa, Some(fly.peaks.q_pa), "{tag}");
}

/// Must show: with every sigma zero each run equals `ascent fly` of the nominal mission
/// (final mass and errors identical to the bit), vacuum (with a zero start covariance)
/// and from lift-off (density, wind and aerodynamic dispersions in play).
#[test]
fn zero_sigma_runs_equal_the_nominal_flight() {
    let mut vac: Vec<&str> = ZERO.to_vec();
    let cov = format!(
        "dispersions.start.covariance=[{}]",
        ["[0,0,0,0,0,0]"; 6].join(",")
    );
    vac.push(&cov);
    let nominal = common::mission("ch6-m1", &[]);
    let fly = ascent::app::fly::fly(&nominal).unwrap().summary;
    let dispersed = common::mission("ch6-m1", &vac);
    assert!(!dispersed.dispersions.is_empty());
    for run in 0..3 {
        let row = fly_run(&dispersed, 42, run, None);
        assert_eq!(row.drawn.len(), 3 * 4 + 3 + 2 + 3 + 6, "{:?}", row.drawn);
        assert_same_as_fly(&row, &fly, &format!("ch6-m1 run {run}"));
    }
    let set = ["endo.solver=fd"];
    let nominal = common::mission("ch6-m6", &set);
    let fly = ascent::app::fly::fly(&nominal).unwrap().summary;
    let mut lift: Vec<&str> = ZERO.to_vec();
    lift.extend(set);
    let dispersed = common::mission("ch6-m6", &lift);
    let row = fly_run(&dispersed, 7, 3, None);
    assert_same_as_fly(&row, &fly, "ch6-m6 run 3");
}

fn run_cli(args: &[&str], dir: &Path) -> std::process::Output {
    ascent().args(args).arg("-o").arg(dir).output().unwrap()
}

const VACUUM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/missions/ch6-m1.toml");
const THRUST: &str = "dispersions.segments.all.thrust={dist=\"normal\",sigma=0.02}";
const FLOW: &str = "dispersions.segments.stage3.mass_flow={dist=\"uniform\",low=-0.01,high=0.01}";
const COV: &str = "dispersions.start.covariance=[[100,0,0,0,0,0],[0,100,0,0,0,0],[0,0,100,0,0,0],[0,0,0,0.01,0,0],[0,0,0,0,0.01,0],[0,0,0,0,0,0.01]]";

fn campaign(extra: &[&str], dir: &Path) -> std::process::Output {
    let mut a = vec![
        "montecarlo",
        VACUUM,
        "--runs",
        "8",
        "--seed",
        "11",
        "-q",
        "--set",
        THRUST,
        "--set",
        FLOW,
        "--set",
        COV,
    ];
    a.extend_from_slice(extra);
    run_cli(&a, dir)
}

fn walled(rows: &[RunRow]) -> Vec<RunRow> {
    rows.iter().map(RunRow::without_wall).collect()
}

/// Must show: 4 shards merged give the rows of the unsharded campaign; --shard auto reads
/// a Slurm array; merge refuses another seed and reports missing and duplicate runs.
#[test]
fn shards_merge_to_the_unsharded_rows() {
    let whole = tmpdir("whole");
    let st = campaign(&["-j", "2"], &whole);
    assert_eq!(st.status.code(), Some(0), "{st:?}");
    let rows = read_rows(&whole.join("rows.jsonl")).unwrap();
    assert_eq!(
        rows.iter().map(|r| r.run).collect::<Vec<_>>(),
        (0..8).collect::<Vec<_>>()
    );
    assert!(rows.iter().all(|r| r.outcome == RunOutcome::OrbitReached));
    // campaign.json, each row and summary.json validate against docs/schemas/.
    assert_eq!(common::assert_campaign_valid(&whole), 8);
    // The draws differ between runs (the truth really is dispersed).
    assert!(rows[0].drawn != rows[1].drawn);
    let mut shards = Vec::new();
    for k in 0..4 {
        let d = tmpdir(&format!("shard{k}"));
        let st = if k == 2 {
            // One shard from a Slurm array's variables (ids 10..13).
            let mut c = ascent();
            c.args([
                "montecarlo",
                VACUUM,
                "--runs",
                "8",
                "--seed",
                "11",
                "-q",
                "--set",
                THRUST,
                "--set",
                FLOW,
                "--set",
                COV,
                "-j",
                "1",
                "--shard",
                "auto",
                "-o",
            ])
            .arg(&d)
            .env("SLURM_ARRAY_TASK_ID", "12")
            .env("SLURM_ARRAY_TASK_MIN", "10")
            .env("SLURM_ARRAY_TASK_MAX", "13")
            .env("SLURM_ARRAY_TASK_COUNT", "4");
            c.output().unwrap()
        } else {
            campaign(&["-j", "1", "--shard", &format!("{k}/4")], &d)
        };
        assert_eq!(st.status.code(), Some(0), "shard {k}: {st:?}");
        let r = read_rows(&d.join("rows.jsonl")).unwrap();
        assert_eq!(
            r.iter().map(|r| r.run).collect::<Vec<_>>(),
            vec![k, k + 4],
            "shard {k}"
        );
        shards.push(d);
    }
    let merged = tmpdir("merged");
    let mut a = vec!["merge".to_string(), "-q".to_string()];
    a.extend(shards.iter().map(|d| d.display().to_string()));
    let st = ascent().args(&a).arg("-o").arg(&merged).output().unwrap();
    assert_eq!(st.status.code(), Some(0), "{st:?}");
    let m = read_rows(&merged.join("rows.jsonl")).unwrap();
    assert_eq!(walled(&m), walled(&rows));
    let csv = std::fs::read_to_string(merged.join("rows.csv")).unwrap();
    assert_eq!(csv.lines().count(), 9);
    assert!(csv.lines().next().unwrap().contains("drawn.stage2.thrust"));
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(merged.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["stats"]["orbit_reached"], 8);
    assert_eq!(s["missing_runs"].as_array().unwrap().len(), 0);
    assert_eq!(common::assert_campaign_valid(&merged), 8);
    for f in ["stats.md", "stats.csv", "histograms.svg", "worst_runs.svg"] {
        assert!(merged.join(f).is_file(), "{f}");
    }
    // Missing shard: reported, exit 1, output still written.
    let gap = tmpdir("gap");
    let st = ascent()
        .args(["merge", "-q"])
        .args(&shards[..3])
        .arg("-o")
        .arg(&gap)
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(1), "{st:?}");
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(err.contains("2 of 8 runs missing: 3, 7"), "{err}");
    // Duplicates: the same shard twice.
    let dup = tmpdir("dup");
    let st = ascent()
        .args(["merge", "-q"])
        .args([&shards[0], &shards[0], &shards[1], &shards[2], &shards[3]])
        .arg("-o")
        .arg(&dup)
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(0), "{st:?}");
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(
        err.contains("2 run(s) recorded in more than one shard") && err.contains("0, 4"),
        "{err}"
    );
    // Another seed: refused.
    let other = tmpdir("other-seed");
    let st = run_cli(
        &[
            "montecarlo",
            VACUUM,
            "--runs",
            "8",
            "--seed",
            "12",
            "-q",
            "--set",
            THRUST,
            "--set",
            FLOW,
            "--set",
            COV,
            "--shard",
            "3/4",
        ],
        &other,
    );
    assert_eq!(st.status.code(), Some(0));
    let st = ascent()
        .args(["merge", "-q"])
        .args([&shards[0], &shards[1], &shards[2], &other])
        .arg("-o")
        .arg(tmpdir("refused"))
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(2), "{st:?}");
    assert!(String::from_utf8_lossy(&st.stderr).contains("seed"));
}

/// --resume keeps the finished runs (a partial last line is dropped) and flies the rest;
/// the rows equal an uninterrupted campaign's. Without --resume a used directory is refused.
#[test]
fn resume_continues_an_interrupted_campaign() {
    let dir = tmpdir("resume");
    let st = campaign(&["-j", "2"], &dir);
    assert_eq!(st.status.code(), Some(0), "{st:?}");
    let full = read_rows(&dir.join("rows.jsonl")).unwrap();
    // Interrupt: keep 3 rows and half of the fourth.
    let text = std::fs::read_to_string(dir.join("rows.jsonl")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let cut = format!(
        "{}\n{}",
        lines[..3].join("\n"),
        &lines[3][..lines[3].len() / 2]
    );
    std::fs::write(dir.join("rows.jsonl"), cut).unwrap();
    let st = campaign(&["-j", "2"], &dir);
    assert_eq!(
        st.status.code(),
        Some(2),
        "refused without --resume: {st:?}"
    );
    let st = campaign(&["-j", "2", "--resume"], &dir);
    assert_eq!(st.status.code(), Some(0), "{st:?}");
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["flown_now"], 5);
    let resumed = read_rows(&dir.join("rows.jsonl")).unwrap();
    assert_eq!(walled(&resumed), walled(&full));
    // Kept rows keep their wall times: they were not flown again.
    assert_eq!(resumed[0].wall_s, full[0].wall_s);
    // Another seed in the same directory: refused.
    let st = run_cli(
        &[
            "montecarlo",
            VACUUM,
            "--runs",
            "8",
            "--seed",
            "3",
            "-q",
            "--resume",
        ],
        &dir,
    );
    assert_eq!(st.status.code(), Some(2), "{st:?}");
}

/// Failures are data: runs that run dry are `missed` rows with their errors, runs past the
/// time cap are `time_cap` rows; the campaign exits 3 with everything written.
#[test]
fn failed_runs_are_rows() {
    let dir = tmpdir("dry");
    let st = run_cli(
        &[
            "montecarlo",
            VACUUM,
            "--runs",
            "2",
            "-q",
            "--set",
            "dispersions.segments.all.thrust={dist=\"uniform\",low=-0.16,high=-0.14}",
        ],
        &dir,
    );
    assert_eq!(st.status.code(), Some(3), "{st:?}");
    let rows = read_rows(&dir.join("rows.jsonl")).unwrap();
    assert!(
        rows.iter().all(|r| r.outcome == RunOutcome::Missed),
        "{rows:?}"
    );
    assert!(rows
        .iter()
        .all(|r| r.reason.contains("largest error") && r.delta_r_m.unwrap() < -1e4));
    assert_eq!(rows[0].cutoff.as_deref(), Some("depletion"));
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["stats"]["missed"], 2);
    assert_eq!(s["stats"]["success_rate"], 0.0);
    assert_eq!(common::assert_campaign_valid(&dir), 2);
    let capped = tmpdir("cap");
    let st = run_cli(
        &[
            "montecarlo",
            VACUUM,
            "--runs",
            "2",
            "-q",
            "--max-seconds",
            "1e-6",
        ],
        &capped,
    );
    assert_eq!(st.status.code(), Some(3), "{st:?}");
    let rows = read_rows(&capped.join("rows.jsonl")).unwrap();
    assert!(
        rows.iter().all(|r| r.outcome == RunOutcome::TimeCap),
        "{rows:?}"
    );
    // Rows of runs that never reached cut-off (no errors, no mass) validate too.
    assert_eq!(common::assert_campaign_valid(&capped), 2);
}

#[test]
fn bad_dispersions_are_bad_input() {
    for (set, field) in [
        (
            "dispersions.segments.stage9.thrust={dist=\"normal\",sigma=0.01}",
            "dispersions.segments.stage9",
        ),
        (
            "dispersions.axial_coefficient={dist=\"normal\",sigma=-1}",
            "dispersions.axial_coefficient.sigma",
        ),
        (
            "dispersions.axial_coefficient={dist=\"uniform\",low=-2,high=0}",
            "dispersions.axial_coefficient",
        ),
        (
            "dispersions.start_mass_kg={dist=\"truncated_normal\",sigma=1,low=0,high=5}",
            "dispersions.start_mass_kg",
        ),
        (
            "dispersions.start.covariance=[[1]]",
            "dispersions.start.covariance",
        ),
    ] {
        let st = ascent()
            .args(["check", VACUUM, "--set", set])
            .output()
            .unwrap();
        assert_eq!(st.status.code(), Some(2), "{set}");
        let err = String::from_utf8_lossy(&st.stderr);
        assert!(err.contains(field), "{set}: {err}");
    }
    // A start covariance on a lift-off mission.
    let m6 = concat!(env!("CARGO_MANIFEST_DIR"), "/missions/ch6-m6.toml");
    let st = ascent().args(["check", m6, "--set", COV]).output().unwrap();
    assert_eq!(st.status.code(), Some(2));
    let st = run_cli(&["montecarlo", VACUUM, "--runs", "0"], &tmpdir("zero"));
    assert_eq!(st.status.code(), Some(2));
    let st = run_cli(
        &["montecarlo", VACUUM, "--runs", "2", "--shard", "4/4"],
        &tmpdir("badshard"),
    );
    assert_eq!(st.status.code(), Some(2));
}
