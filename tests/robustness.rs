//! Cold-start robustness (Sec. 7.3, Tables 7.2-7.4): the work/fail matrix of Ch. 7
//! Mission 1 with FD is kept here, and `ascent robustness` is checked end to end (time
//! cap, failure rows, bad input).

mod common;
use ascent::mission::EndoSolver;
use ascent::run::robustness::{
    builtin_guesses, cases, run_case_guarded, run_matrix, MatrixRow, Pass, Status, Verdict,
};
use std::process::Command;
use std::time::Instant;

/// Measured FD matrix of Mission 1 (mission as shipped: q-limit on), per guess:
/// (id, pass at tau_1, junction iterations of the cold plan, FD Newton iterations of the
/// cold plan, throttle updates). Every guess converges; Table 7.2 has FD working from 5
/// and 8 only.
const M1_FD: [(u32, Pass, usize, usize, usize); 8] = [
    (1, Pass::Ascending, 7, 29, 6),
    (2, Pass::Ascending, 7, 42, 6),
    (3, Pass::Ascending, 8, 37, 6),
    (4, Pass::Ascending, 8, 37, 6),
    (5, Pass::Descending, 8, 47, 6),
    (6, Pass::Ascending, 8, 38, 6),
    (7, Pass::Descending, 7, 32, 6),
    (8, Pass::Ascending, 8, 41, 6),
];

/// m(tau_f) of the two optima (kg): the free node admits a northbound and a southbound
/// launch, and the guess decides which one the junction iteration finds.
const M1_ASCENDING_KG: f64 = 39334.556;
const M1_DESCENDING_KG: f64 = 39361.812;

fn assert_same_optimum(rows: &[&MatrixRow], reference_kg: f64) {
    let masses: Vec<f64> = rows.iter().filter_map(|r| r.final_mass_kg).collect();
    assert_eq!(masses.len(), rows.len());
    let (lo, hi) = masses
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &m| {
            (a.min(m), b.max(m))
        });
    // 0.05 %: the same optimum reached from different guesses (Table 7.5 agrees to 0.013 %
    // closed loop); measured spread ~1e-9 relative.
    assert!(
        (hi - lo) / lo < 5e-4,
        "m(tau_f) spread {lo:.3}..{hi:.3} kg over guesses {:?}",
        rows.iter().map(|r| r.guess).collect::<Vec<_>>()
    );
    // Pinned to 0.01 kg (2.5e-7): a changed model or solver shows here.
    assert!(
        (lo - reference_kg).abs() < 0.01 && (hi - reference_kg).abs() < 0.01,
        "m(tau_f) {lo:.4}..{hi:.4} kg, pinned {reference_kg} kg"
    );
}

#[test]
fn regress_ch7_m1_fd_matrix() {
    let t = Instant::now();
    let m = common::mission("ch7-m1", &[]);
    let cs = cases(&m.robustness, &[EndoSolver::Fd]);
    assert_eq!(cs.len(), 8);
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let rows = run_matrix(&cs, jobs, |c| run_case_guarded(&m, c), &|| {}).unwrap();
    for (r, &(id, pass, junction, newton, updates)) in rows.iter().zip(&M1_FD) {
        assert_eq!(r.guess, id);
        assert_eq!(r.status, Status::Converged, "guess {id}: {:?}", r.detail);
        assert_eq!(
            (
                r.pass,
                r.junction_iterations,
                r.solver_iterations,
                r.throttle_updates
            ),
            (Some(pass), Some(junction), Some(newton), Some(updates)),
            "guess {id}: pass, junction iterations, FD iterations, throttle updates"
        );
    }
    let of = |p: Pass| {
        rows.iter()
            .filter(|r| r.pass == Some(p))
            .collect::<Vec<_>>()
    };
    assert_same_optimum(&of(Pass::Ascending), M1_ASCENDING_KG);
    assert_same_optimum(&of(Pass::Descending), M1_DESCENDING_KG);
    // The two optima are 0.069 % apart: not the same optimum, so not held to 0.05 %.
    assert!(((M1_DESCENDING_KG - M1_ASCENDING_KG) / M1_ASCENDING_KG - 6.93e-4).abs() < 1e-5);
    // Against Table 7.2: FD converges from all eight, the table from two (5 and 8).
    let table_works: Vec<u32> = rows
        .iter()
        .filter(|r| r.table == Some(Verdict::Works))
        .map(|r| r.guess)
        .collect();
    assert_eq!(table_works, [5, 8]);
    eprintln!("Mission 1 FD matrix: {:.1} s", t.elapsed().as_secs_f64());
}

/// m(tau_f) of the two optima without the q-limit (kg); FD and FPI both reach them.
const M1_NO_Q_ASCENDING_KG: f64 = 39232.860;
const M1_NO_Q_DESCENDING_KG: f64 = 39264.038;

/// The Mission 1 matrix without the q-limit (the cold plan is the whole plan): every
/// guess converges, each to its pass's optimum; the junction iterations of the cold
/// plan are those of `M1_FD` (the cold plan flies full throttle either way).
fn check_no_q_matrix(solver: EndoSolver, iterations: Option<[usize; 8]>) {
    let m = common::mission("ch7-m1", &["endo.q_limit=false"]);
    let cs = cases(&m.robustness, &[solver]);
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let rows = run_matrix(&cs, jobs, |c| run_case_guarded(&m, c), &|| {}).unwrap();
    for (k, (r, &(id, pass, junction, _, _))) in rows.iter().zip(&M1_FD).enumerate() {
        assert_eq!(r.status, Status::Converged, "guess {id}: {:?}", r.detail);
        assert_eq!(
            (r.guess, r.pass, r.junction_iterations, r.throttle_updates),
            (id, Some(pass), Some(junction), Some(0)),
            "guess {id}"
        );
        if let Some(its) = iterations {
            assert_eq!(
                r.solver_iterations,
                Some(its[k]),
                "guess {id}: solver iterations"
            );
        }
    }
    let of = |p: Pass| {
        rows.iter()
            .filter(|r| r.pass == Some(p))
            .collect::<Vec<_>>()
    };
    assert_same_optimum(&of(Pass::Ascending), M1_NO_Q_ASCENDING_KG);
    assert_same_optimum(&of(Pass::Descending), M1_NO_Q_DESCENDING_KG);
}

#[test]
fn regress_ch7_m1_fd_matrix_without_q_limit() {
    check_no_q_matrix(EndoSolver::Fd, Some([34, 43, 56, 47, 54, 44, 35, 50]));
}

/// FPI from lift-off takes 4-5 min of CPU per case here (the cold plan only; with the
/// q-limit each throttle re-plan adds to it), ~20 min for the matrix on 2 cores: run
/// with `cargo test --release --test robustness -- --ignored`. Measured: every guess
/// converges (Table 7.2: all but 6), to the FD optima within 1e-7 kg. The outer-iteration
/// counts are pinned so the FPI speed-up under way shows here.
#[test]
#[ignore = "FPI from lift-off: ~5 min CPU per case; run with --ignored"]
fn regress_ch7_m1_fpi_matrix_without_q_limit() {
    check_no_q_matrix(
        EndoSolver::Fpi,
        Some([2218, 2189, 1926, 1724, 1478, 1240, 661, 1091]),
    );
}

#[test]
fn mission_files_hold_the_builtin_tables() {
    for name in ["ch7-m1", "ch7-m2", "ch7-m3"] {
        let m = common::mission(name, &[]);
        assert_eq!(Some(m.robustness), builtin_guesses(name), "{name}");
    }
}

fn ascent(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ascent"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn rows_of(jsonl: &str) -> Vec<MatrixRow> {
    jsonl
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

#[test]
fn cli_failures_and_timeouts_are_rows() {
    // Mission 2 fixes the node; guess 5 ends on the southbound pass, from which the cold
    // AMS solve does not reach it: a failure in milliseconds, for both solvers.
    let (code, out, err) = ascent(&[
        "robustness",
        "missions/ch7-m2.toml",
        "--guess",
        "5",
        "--format",
        "jsonl",
    ]);
    assert_eq!(code, 0, "{err}");
    let rows = rows_of(&out);
    let summary: Vec<(u32, &str, Status)> = rows
        .iter()
        .map(|r| (r.guess, r.solver.as_str(), r.status))
        .collect();
    assert_eq!(
        summary,
        [(5, "fpi", Status::Failed), (5, "fd", Status::Failed)]
    );
    assert_eq!(
        rows[1].reason.as_deref(),
        Some("AMS failed at junction iteration 0")
    );
    assert!(rows[1]
        .detail
        .as_deref()
        .is_some_and(|d| d.contains("LineSearchFailed")));
    assert_eq!(rows[1].table, Some(Verdict::Fails));
    // A whole plan from guess 1 takes seconds (FD, with its throttle re-plans) to minutes
    // (FPI): a 50 ms cap stops both, and they are killed, not waited for.
    let t = Instant::now();
    let (code, out, err) = ascent(&[
        "robustness",
        "missions/ch7-m2.toml",
        "--guess",
        "1",
        "--max-seconds",
        "0.05",
        "--format",
        "jsonl",
    ]);
    assert_eq!(code, 0, "{err}");
    let rows = rows_of(&out);
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(r.status, Status::Timeout, "{r:?}");
        assert_eq!(r.reason.as_deref(), Some("stopped at the 0.05 s cap"));
        assert!(r.wall_ms >= 50.0 && r.final_mass_kg.is_none(), "{r:?}");
    }
    assert!(t.elapsed().as_secs_f64() < 20.0, "{:?}", t.elapsed());
}

#[test]
fn cli_bad_input_exits_2() {
    let cases: [(&[&str], &str); 4] = [
        (
            &["robustness", "missions/ch7-m1.toml", "--guess", "9"],
            "--guess: 9: expected one of the guess ids 1, 2, 3, 4, 5, 6, 7, 8",
        ),
        (
            &["robustness", "missions/ch6-m4.toml"],
            "robustness.guesses: expected at least one [[robustness.guesses]] entry",
        ),
        (
            &["robustness", "missions/ch6-m4.toml", "--guesses", "builtin"],
            "not for 'ch6-m4'",
        ),
        (
            &[
                "robustness",
                "missions/ch7-m1.toml",
                "--set",
                "robustness.guesses[2].gamma1_deg=90",
            ],
            "robustness.guesses[2].gamma1_deg: expected a flight-path angle in (-90, 90) deg, got 90",
        ),
    ];
    for (args, expected) in cases {
        let (code, out, err) = ascent(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?}: {out}");
        assert!(err.contains(expected), "{args:?}: {err}");
    }
}

#[test]
fn guess_files_are_located_like_mission_files() {
    let dir = std::env::temp_dir().join(format!("ascent-robustness-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("guesses.toml");
    std::fs::write(
        &file,
        "[[robustness.guesses]]\nid = 1\nr1_km = 50.0\nv1_mps = 2400.0\ngamma1_deg = 30.0\ninclination_deg = 47.0\n\n\
         [[robustness.guesses]]\nid = 1\nr1_km = 50.0\nv1_mps = 2400.0\ngamma1_deg = 30.0\ninclination_deg = 47.0\n",
    )
    .unwrap();
    let f = file.display().to_string();
    let (code, _, err) = ascent(&["robustness", "missions/ch7-m1.toml", "--guesses", &f]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(&format!(
            "{f}:9:6: robustness.guesses[1].id: expected a unique guess id, got 1"
        )),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn mission_guesses_are_checked_at_their_key_paths() {
    let path = common::mission_path("ch7-m1");
    let err = |set: &[&str]| {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        ascent::mission::load_mission(&path, &set)
            .unwrap_err()
            .to_string()
    };
    assert!(err(&["robustness.guesses[1].id=1"]).contains(
        "robustness.guesses[1].id: expected a unique guess id, got 1 (already the id of robustness.guesses[0])"
    ));
    assert!(err(&["robustness.guesses[0].table_works=[\"fd\", \"fd\"]"])
        .contains("robustness.guesses[0].table_works[1]: expected each solver at most once, got \"fd\" twice"));
    assert!(err(&["robustness.guesses[3].inclination_deg=20"]).contains(
        "robustness.guesses[3].inclination_deg: no launch azimuth from latitude 28.5 deg"
    ));
    // A mission that starts in vacuum has no atmospheric phase to seed.
    let vac = common::mission_path("ch6-m1");
    let e = ascent::mission::load_mission(
        &vac,
        &["robustness.guesses=[{ id = 1, r1_km = 50.0, v1_mps = 2400.0, gamma1_deg = 30.0, inclination_deg = 47.0 }]".to_string()],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("robustness.guesses[0]: [robustness.guesses[0]] seeds the atmospheric solver"),
        "{e}"
    );
}
