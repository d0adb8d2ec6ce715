//! Issue 16: a campaign on a real Slurm. With `ASCENT_SLURM_TEST=1` (set by `.ci/run`)
//! `tests/slurm/run.sh` installs Slurm and munge when absent, brings up a one-node cluster
//! on localhost, submits a 4-task job array of a small campaign and its merge job
//! (`--dependency=afterok`), waits, and stops the daemons; this test then checks that the
//! merged rows equal a single-process campaign's (and validate against the schemas). It fails (does not skip) when the
//! variable is set and Slurm cannot be brought up. Without the variable it is skipped.

mod common;
use ascent::app::montecarlo::campaign::read_rows;
use ascent::output::campaign_row::RunRow;
use std::path::PathBuf;
use std::process::Command;

#[test]
fn a_slurm_job_array_merges_to_the_single_process_rows() {
    if std::env::var("ASCENT_SLURM_TEST").as_deref() != Ok("1") {
        eprintln!("skipped: set ASCENT_SLURM_TEST=1 to bring up a local Slurm (root, apt) and run the job-array test");
        return;
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let bin = env!("CARGO_BIN_EXE_ascent");
    let out = std::env::temp_dir().join(format!("ascent-test-slurm-{}", std::process::id()));
    let (runs, seed) = ("8", "5");
    let st = Command::new(root.join("tests/slurm/run.sh"))
        .arg(bin)
        .arg(&out)
        .args([runs, seed])
        .output()
        .expect("tests/slurm/run.sh could not be started");
    assert!(
        st.status.success(),
        "Slurm test failed ({}):\n{}\n{}",
        st.status,
        String::from_utf8_lossy(&st.stdout),
        String::from_utf8_lossy(&st.stderr)
    );
    let merged = read_rows(&out.join("merged/rows.jsonl")).unwrap();
    let single = out.join("single");
    let st = Command::new(bin)
        .arg("montecarlo")
        .arg(root.join("examples/slurm/ch6-m1-dispersed.toml"))
        .args(["--runs", runs, "--seed", seed, "-j", "2", "-q", "-o"])
        .arg(&single)
        .output()
        .unwrap();
    assert!(matches!(st.status.code(), Some(0 | 3)), "{st:?}");
    let one = read_rows(&single.join("rows.jsonl")).unwrap();
    let strip = |v: &[RunRow]| v.iter().map(RunRow::without_wall).collect::<Vec<_>>();
    assert_eq!(merged.len(), 8);
    assert_eq!(strip(&merged), strip(&one));
    for k in 0..4 {
        let shard = read_rows(&out.join(format!("shard-{k}/rows.jsonl"))).unwrap();
        assert_eq!(
            shard.iter().map(|r| r.run).collect::<Vec<_>>(),
            vec![k, k + 4]
        );
        common::assert_campaign_valid(&out.join(format!("shard-{k}")));
    }
    // What the Slurm jobs wrote validates against docs/schemas/.
    assert_eq!(common::assert_campaign_valid(&out.join("merged")), 8);
    let _ = std::fs::remove_dir_all(&out);
}
