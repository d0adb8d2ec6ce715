//! Cold-start robustness (Sec. 7.3, Tables 7.2-7.4): the work/fail matrices of the three
//! Ch. 7 missions with FD and with FPI (and of Mission 1 without the q-limit) are kept
//! here, and `ascent robustness` is checked end to end (time cap, failure rows, bad input).

mod common;
use ascent::app::robustness::{
    builtin_guesses, cases, run_case_guarded, run_matrix, MatrixRow, Pass, Status, Verdict,
};
use ascent::mission::{EndoSolver, JunctionGuess, Mission};
use ascent::vacuum::{guess, liftoff};
use nalgebra::Vector3;
use std::process::Command;
use std::time::Instant;

/// One measured row: (guess id, pass at tau_1, junction iterations of the cold plan,
/// solver iterations of the cold plan (FD: Newton; FPI: outer), throttle updates).
type Pin = (u32, Pass, usize, usize, usize);

use Pass::{Ascending as A, Descending as D};

/// Mission 1 (free node), as shipped (q-limit on). Every guess converges with either
/// solver; Table 7.2 has FD working from 5 and 8 only, FPI from all but 6.
const M1_FD: [Pin; 8] = [
    (1, A, 7, 39, 4),
    (2, A, 8, 44, 5),
    (3, A, 7, 34, 4),
    (4, A, 8, 31, 4),
    (5, A, 8, 47, 4),
    (6, A, 8, 32, 4),
    (7, A, 7, 27, 4),
    (8, A, 8, 54, 4),
];
const M1_FPI: [Pin; 8] = [
    (1, A, 9, 42, 4),
    (2, A, 10, 38, 4),
    (3, A, 9, 39, 4),
    (4, A, 11, 43, 4),
    (5, A, 10, 65, 4),
    (6, A, 9, 44, 4),
    (7, A, 9, 37, 4),
    (8, A, 10, 42, 4),
];

/// Mission 2 (node fixed at -104 deg, reached northbound): every guess converges on the
/// ascending pass with either solver (the lift-off guess starts in the plane whose node is
/// nearer the target's, `vacuum::liftoff::guess_plane`). Table 7.3: FD works from all but
/// 5 and 6, FPI from all but 6.
const M2_FD: [Pin; 8] = [
    (1, A, 7, 30, 4),
    (2, A, 8, 43, 4),
    (3, A, 8, 42, 4),
    (4, A, 8, 39, 4),
    (5, A, 8, 36, 4),
    (6, A, 7, 28, 4),
    (7, A, 8, 34, 4),
    (8, A, 8, 46, 4),
];
const M2_FPI: [Pin; 8] = [
    (1, A, 9, 41, 4),
    (2, A, 10, 40, 4),
    (3, A, 11, 46, 5),
    (4, A, 11, 45, 5),
    (5, A, 10, 53, 4),
    (6, A, 9, 37, 4),
    (7, A, 10, 42, 4),
    (8, A, 9, 40, 4),
];

/// Mission 3 (free node, guesses 9-16): every guess converges with either solver;
/// Table 7.4 has FD working from 9 and 12 only, FPI from all eight.
const M3_FD: [Pin; 8] = [
    (9, A, 7, 40, 4),
    (10, A, 8, 34, 4),
    (11, A, 7, 33, 4),
    (12, A, 8, 30, 4),
    (13, A, 8, 35, 4),
    (14, A, 9, 37, 4),
    (15, A, 8, 42, 4),
    (16, A, 8, 31, 4),
];
const M3_FPI: [Pin; 8] = [
    (9, A, 9, 38, 4),
    (10, A, 9, 38, 4),
    (11, A, 9, 38, 4),
    (12, A, 12, 46, 4),
    (13, A, 9, 38, 4),
    (14, A, 11, 44, 4),
    (15, A, 9, 37, 4),
    (16, A, 9, 40, 4),
];

/// The iteration counts and optima were re-measured when the vacuum arcs moved to the true
/// field along the path (state and costate; `ascent robustness` on each mission): the
/// optima rose 9.6-28.3 kg (Mission 1 +11.40 kg, without the q-limit +10.13 kg, Mission 2
/// +9.63 kg, Mission 3 +28.32 kg), the counts moved by a few iterations either way.
///
/// m(tau_f) of the optimum (kg), FD and FPI alike, every guess on the ascending pass: a
/// free node admits a northbound and a southbound launch, and the lift-off guess starts on
/// the one `target.descending` names (northbound as shipped). With the q limit re-measured
/// again with the mean-throttle midpoints and 0.25 s throttle samples on top of the true
/// field: +1.98 / +1.93 / +2.07 kg (M1 / M2 / M3; throttle updates 4 -> 5 for M2 FPI
/// guesses 3 and 4 and M3 FD guess 14); without it unchanged. Issue 15, session 9 (the
/// AMS warm starts that keep their gravity models, the FD blocks carried from one junction
/// iteration to the next, whose first FD iteration is then a chord iteration, and the
/// 0.5 s pitch-program step) moved three FD rows, the optima by less than 1e-5 kg: M2
/// guess 4 41 -> 39 and guess 8 37 -> 46 FD iterations, M3 guess 14 5 -> 4 throttle
/// updates.
const M1_KG: [(Pass, f64); 1] = [(A, 39347.9332)];
const M1_NO_Q_KG: [(Pass, f64); 1] = [(A, 39242.9876)];
const M2_KG: [(Pass, f64); 1] = [(A, 39102.1690)];
const M3_KG: [(Pass, f64); 1] = [(A, 39032.7596)];

/// Run one mission's matrix with one solver (the cases in parallel, as `ascent
/// robustness` does) and check every row against `pins`, every m(tau_f) against its
/// pass's optimum in `optima`, and the guesses the source table says work.
fn check_matrix(
    mission: &str,
    set: &[&str],
    solver: EndoSolver,
    pins: &[Pin],
    optima: &[(Pass, f64)],
    table_works: &[u32],
) {
    let t = Instant::now();
    let m = common::mission(mission, set);
    let cs = cases(&m.robustness, &[solver]);
    assert_eq!(cs.len(), pins.len(), "{mission}");
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let rows = run_matrix(&cs, jobs, |c| run_case_guarded(&m, c), &|| {}).unwrap();
    let label = format!("{mission} {solver:?} {set:?}");
    // The measured matrix in the form of the pins, so that a change meant to move them
    // can be re-measured from one run (`--nocapture`).
    for r in &rows {
        eprintln!(
            "{label} measured: ({}, {:?}, {:?}, {:?}, {:?}), m(tau_f) {:?} kg",
            r.guess,
            r.pass,
            r.junction_iterations,
            r.solver_iterations,
            r.throttle_updates,
            r.final_mass_kg
        );
    }
    for (r, &(id, pass, junction, iterations, updates)) in rows.iter().zip(pins) {
        assert_eq!(r.guess, id, "{label}");
        assert_eq!(
            r.status,
            Status::Converged,
            "{label} guess {id}: {:?}",
            r.detail
        );
        assert_eq!(
            (
                r.pass,
                r.junction_iterations,
                r.solver_iterations,
                r.throttle_updates
            ),
            (Some(pass), Some(junction), Some(iterations), Some(updates)),
            "{label} guess {id}: pass, junction iterations, solver iterations, throttle updates"
        );
        assert_on_optimum(r, optima, &label);
    }
    let works: Vec<u32> = rows
        .iter()
        .filter(|r| r.table == Some(Verdict::Works))
        .map(|r| r.guess)
        .collect();
    assert_eq!(works, table_works, "{label}: the table's verdicts");
    eprintln!("{label}: {:.1} s", t.elapsed().as_secs_f64());
}

/// m(tau_f) within 1 g (2.5e-8) of the optimum of the row's pass: the same optimum from
/// every guess and with either solver (measured spread < 3e-5 kg), and a changed model or
/// solver shows here. The optima of the two passes are 0.05-0.08 % apart.
fn assert_on_optimum(r: &MatrixRow, optima: &[(Pass, f64)], label: &str) {
    let reference = optima.iter().find(|(p, _)| Some(*p) == r.pass);
    let (Some(&(_, kg)), Some(m)) = (reference, r.final_mass_kg) else {
        panic!(
            "{label} guess {}: pass {:?}, no optimum pinned",
            r.guess, r.pass
        );
    };
    assert!(
        (m - kg).abs() < 1e-3,
        "{label} guess {}: m(tau_f) {m:.5} kg, pinned {kg} kg ({:?})",
        r.guess,
        r.pass
    );
}

/// Every guess but 6 (Table 7.2 and 7.3, FPI).
const ALL_BUT_6: [u32; 7] = [1, 2, 3, 4, 5, 7, 8];

#[test]
fn regress_ch7_m1_fd_matrix() {
    check_matrix("ch7-m1", &[], EndoSolver::Fd, &M1_FD, &M1_KG, &[5, 8]);
}

#[test]
fn regress_ch7_m1_fpi_matrix() {
    check_matrix("ch7-m1", &[], EndoSolver::Fpi, &M1_FPI, &M1_KG, &ALL_BUT_6);
}

#[test]
fn regress_ch7_m2_fd_matrix() {
    let works = [1, 2, 3, 4, 7, 8];
    check_matrix("ch7-m2", &[], EndoSolver::Fd, &M2_FD, &M2_KG, &works);
}

#[test]
fn regress_ch7_m2_fpi_matrix() {
    check_matrix("ch7-m2", &[], EndoSolver::Fpi, &M2_FPI, &M2_KG, &ALL_BUT_6);
}

#[test]
fn regress_ch7_m3_fd_matrix() {
    check_matrix("ch7-m3", &[], EndoSolver::Fd, &M3_FD, &M3_KG, &[9, 12]);
}

#[test]
fn regress_ch7_m3_fpi_matrix() {
    let all = [9, 10, 11, 12, 13, 14, 15, 16];
    check_matrix("ch7-m3", &[], EndoSolver::Fpi, &M3_FPI, &M3_KG, &all);
}

/// Without the q-limit the cold plan is the whole plan: the same rows as with it (the
/// cold plan flies full throttle either way), no throttle update, and lighter optima.
fn no_q(pins: &[Pin; 8]) -> Vec<Pin> {
    pins.iter()
        .map(|&(id, p, j, s, _)| (id, p, j, s, 0))
        .collect()
}

#[test]
fn regress_ch7_m1_fd_matrix_without_q_limit() {
    let set = ["endo.q_limit=false"];
    check_matrix(
        "ch7-m1",
        &set,
        EndoSolver::Fd,
        &no_q(&M1_FD),
        &M1_NO_Q_KG,
        &[5, 8],
    );
}

#[test]
fn regress_ch7_m1_fpi_matrix_without_q_limit() {
    let (set, pins) = (["endo.q_limit=false"], no_q(&M1_FPI));
    check_matrix(
        "ch7-m1",
        &set,
        EndoSolver::Fpi,
        &pins,
        &M1_NO_Q_KG,
        &ALL_BUT_6,
    );
}

/// Northbound or southbound at the end of the lift-off guess of `g`.
fn liftoff_pass(m: &Mission, g: &JunctionGuess) -> Pass {
    let sol = liftoff::solve(&ascent::vacuum::VacuumInput::from_mission(m), g)
        .unwrap_or_else(|e| panic!("{}: {e}", m.name));
    let x = sol.state_at_fraction(1.0);
    let (r, v) = (
        Vector3::new(x[0], x[1], x[2]),
        Vector3::new(x[3], x[4], x[5]),
    );
    let up = r.normalize();
    let north = Vector3::z() - up * up.z;
    if v.dot(&north) >= 0.0 {
        A
    } else {
        D
    }
}

/// The plane the lift-off guess starts in (`liftoff::guess_plane`). The two planes of
/// inclination i through the pad contain it, have inclination i and send a prograde
/// motion north (Eq. 3.9) and south (Eq. 3.10). Mission 2 fixes the node (-104 deg,
/// reached northbound): every guess ends northbound (guesses 5 and 7 ended southbound
/// before the rule, and the junction iteration failed from them). Mission 1 (free node)
/// takes the pass of `target.descending`: northbound as shipped, southbound with it set
/// (before, the plane nearest the pad's angular momentum, a tie that left 5 and 7
/// southbound).
#[test]
fn liftoff_guess_pass_follows_the_node_or_the_descending_flag() {
    let m2 = common::mission("ch7-m2", &[]);
    let m1 = common::mission("ch7-m1", &[]);
    let m1_south = common::mission("ch7-m1", &["target.descending=true"]);
    let r0 = m2.site.position_m(&m2.planet).normalize();
    for (g, &(id, m1_pass, ..)) in m2.robustness.iter().zip(&M1_FD) {
        let i = g.guess.inclination_deg.to_radians();
        let planes = guess::planes_through(&r0, i).unwrap();
        for (n, northbound) in planes.iter().zip([true, false]) {
            assert!(n.dot(&r0).abs() < 1e-12, "guess {id}: {n}");
            assert!((n.norm() - 1.0).abs() < 1e-12 && (n.z - i.cos()).abs() < 1e-12);
            assert_eq!(n.cross(&r0).z > 0.0, northbound, "guess {id}");
        }
        assert_eq!(liftoff_pass(&m2, &g.guess), A, "Mission 2 guess {id}");
        assert_eq!(liftoff_pass(&m1, &g.guess), m1_pass, "Mission 1 guess {id}");
        // A free node: the pass `target.descending` names.
        assert_eq!(liftoff_pass(&m1, &g.guess), A, "Mission 1 guess {id}");
        assert_eq!(liftoff_pass(&m1_south, &g.guess), D, "Mission 1 guess {id}");
    }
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
    // Guess 5 of Mission 2 slowed to v1 = 500 m/s at 50 km: the lift-off guess
    // converges, the cold AMS solve from its end does not reach the orbit: a failure in
    // milliseconds, for both solvers.
    let (code, out, err) = ascent(&[
        "robustness",
        "missions/ch7-m2.toml",
        "--guess",
        "5",
        "--set",
        "robustness.guesses[4].v1_mps=500",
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
    // A whole plan from guess 1 takes about a second (either solver, with its throttle
    // re-plans): a 50 ms cap stops both, and they are killed, not waited for.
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
