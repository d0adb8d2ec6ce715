//! Issue 13, sections 2-5: input that must not pass, exit statuses and signals, output
//! directories as one unit, messages a user understands. Each test failed before the fix.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn mission(name: &str) -> String {
    root()
        .join("missions")
        .join(format!("{name}.toml"))
        .display()
        .to_string()
}

fn ascent_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ascent"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .expect("run ascent")
}

fn ascent(args: &[&str]) -> Output {
    ascent_in(&root(), args)
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn out(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A fresh scratch directory for one test.
fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ascent-hardening-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// ch6-m1 with one line replaced, written into `dir` beside a copy of the vehicles.
fn edited_m1(dir: &Path, from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(mission("ch6-m1")).unwrap();
    assert!(text.contains(from), "{from}");
    let text = text.replace(from, to).replace(
        "vehicles/generic.toml",
        &format!("{}/missions/vehicles/generic.toml", root().display()),
    );
    let p = dir.join("m.toml");
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn bad_input(o: &Output, words: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", err(o));
    for w in words {
        assert!(err(o).contains(w), "`{w}` not in: {}", err(o));
    }
}

// ------------------------------------------------------------------ 2. input that passed

#[test]
fn vectors_need_exactly_three_numbers() {
    let d = scratch("vectors");
    let long = edited_m1(
        &d,
        "position_m = [1050585.542, -5525164.727, 3131540.353]",
        "position_m = [1050585.542, -5525164.727, 3131540.353, 3131540.353]",
    );
    let words = [
        "start.position_m",
        "expected an array of 3 numbers, got 4 entries",
    ];
    bad_input(&ascent(&["check", &long]), &words);
    let dir = d.join("o").display().to_string();
    bad_input(&ascent(&["plan", &long, "-o", &dir]), &words);
    let text = edited_m1(
        &d,
        "velocity_mps = [1612.9474, 606.5787, 1310.2094]",
        "velocity_mps = [1612.9474, 606.5787, 1310.2094, \"x\"]",
    );
    bad_input(
        &ascent(&["check", &text]),
        &["start.velocity_mps[3]", "expected a number"],
    );
    let short = edited_m1(
        &d,
        "velocity_mps = [1612.9474, 606.5787, 1310.2094]",
        "velocity_mps = [1612.9474, 606.5787]",
    );
    bad_input(&ascent(&["check", &short]), &["got 2 entries"]);
    assert!(!d.join("o").exists());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn tolerances_are_bounded_where_the_answer_means_something() {
    let m1 = mission("ch6-m1");
    for (set, range) in [
        ("vacuum.tolerance=0.9", "(0, 1e-4]"),
        ("vacuum.tolerance=0.5", "(0, 1e-4]"),
        ("endo.junction_tolerance=0.01", "(0, 1e-5]"),
        ("guidance.junction_tolerance=0.5", "(0, 1e-5]"),
        ("truth.rel_tol=0.01", "(0, 1e-6]"),
    ] {
        bad_input(&ascent(&["check", &m1, "--set", set]), &[range]);
    }
    let o = ascent(&["check", &m1, "--set", "vacuum.tolerance=1e-4"]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
}

#[test]
fn implausible_numbers_are_bad_input_in_check_and_plan() {
    let m1 = mission("ch6-m1");
    let d = scratch("plausible");
    let dir = d.join("o").display().to_string();
    for (set, words) in [
        (
            "target.insertion_altitude_km=1e308",
            &["[80, 40000] km", "got 1e308"][..],
        ),
        (
            "start.time_s=1e300",
            &["start.time_s", "[0, 86400] s", "got 1e300"],
        ),
        (
            "start.position_m=[1e12, 0, 0]",
            &["start.position_m", "40000 km above"],
        ),
        (
            "start.velocity_mps=[20000, 0, 0]",
            &["start.velocity_mps", "escape speed"],
        ),
        (
            "vacuum.gravity_reference={ radius_km = 100 }",
            &["radius_km", "[6378.137, 46378.137] km"],
        ),
        ("target.eccentricity=0.999", &["[0, 0.99]"]),
        ("planet.mu_m3_s2=1e30", &["planet.mu_m3_s2", "[1e11, 1e18]"]),
        (
            "truth.thrust_scale=1e6",
            &["truth.thrust_scale", "[0.5, 2]"],
        ),
        (
            "guidance.cycle_s=1e9",
            &["guidance.cycle_s", "[0.01, 60] s"],
        ),
        (
            "vehicle.liftoff_mass_kg=1e30",
            &["liftoff_mass_kg", "(0, 1e7] kg"],
        ),
        (
            "vehicle.segments[1].vacuum_thrust_n=1e20",
            &["vacuum_thrust_n", "(0, 1e8] N"],
        ),
        ("vehicle.segments[1].mass_flow_kg_s=1e4", &["exhaust speed"]),
    ] {
        bad_input(&ascent(&["check", &m1, "--set", set]), words);
        let o = ascent(&["plan", &m1, "-o", &dir, "--set", set]);
        bad_input(&o, words);
    }
    assert!(!d.join("o").exists(), "bad input writes nothing");
    let _ = std::fs::remove_dir_all(&d);
}

#[cfg(unix)]
#[test]
fn only_regular_files_under_the_cap_are_read() {
    let d = scratch("files");
    let t = Instant::now();
    bad_input(&ascent(&["check", "/dev/zero"]), &["not a regular file"]);
    bad_input(
        &ascent(&["check", &mission("ch6-m1"), "--set", "vehicle=/dev/zero"]),
        &["vehicle", "not a regular file"],
    );
    let fifo = d.join("fifo");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    bad_input(
        &ascent(&["check", &fifo.display().to_string()]),
        &["not a regular file"],
    );
    bad_input(
        &ascent(&["check", &d.display().to_string()]),
        &["a directory"],
    );
    let big = d.join("big.toml");
    let mut text = std::fs::read_to_string(mission("ch6-m1")).unwrap();
    text.push_str(&format!("# {}\n", "x".repeat(1 << 20)));
    std::fs::write(&big, text).unwrap();
    bad_input(
        &ascent(&["check", &big.display().to_string()]),
        &["at most 1048576"],
    );
    assert!(t.elapsed() < Duration::from_secs(20), "{:?}", t.elapsed());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_sweep_checks_every_value_before_solving() {
    let o = ascent(&[
        "sweep",
        &mission("ch6-m1"),
        "--over",
        "target.eccentricity=0:1.5:0.5",
    ]);
    bad_input(&o, &["target.eccentricity", "got 1"]);
    assert_eq!(out(&o), "", "no row before the input is checked");
}

// ------------------------------------------------------------------ 3. exit status, signals

#[test]
fn a_sweep_with_failed_rows_exits_1_with_every_row() {
    let d = scratch("sweepfail");
    let csv = d.join("rows.csv");
    let o = ascent(&[
        "sweep",
        &mission("ch6-m1"),
        "--over",
        "target.insertion_altitude_km=150:350:100",
        "--set",
        "vacuum.max_iterations=3",
        "-o",
        &csv.display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", err(&o));
    assert!(
        err(&o).contains("3 of 3 cases did not converge"),
        "{}",
        err(&o)
    );
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(rows.lines().count(), 4, "{rows}");
    let ok = ascent(&[
        "sweep",
        &mission("ch6-m1"),
        "--over",
        "target.insertion_altitude_km=150:350:100",
    ]);
    assert_eq!(ok.status.code(), Some(0), "{}", err(&ok));
    let lines: Vec<String> = out(&ok).lines().map(String::from).collect();
    assert_eq!(lines.len(), 4);
    for (k, v) in ["150", "250", "350"].iter().enumerate() {
        assert!(
            lines[k + 1].contains(&format!(",{v}")),
            "rows in order: {lines:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_sweep_into_a_closed_pipe_ends_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ascent"))
        .args([
            "sweep",
            &mission("ch6-m1"),
            "--over",
            "target.insertion_altitude_km=150:550:2",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut reader = BufReader::new(child.stdout.take().unwrap());
    let mut first = String::new();
    reader.read_line(&mut first).unwrap();
    let mut second = String::new();
    reader.read_line(&mut second).unwrap();
    assert!(first.starts_with("key,value"), "{first}");
    assert!(
        second.contains(",150"),
        "the first row streams first: {second}"
    );
    drop(reader); // `| head -2`
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert_eq!(err(&o), "", "no message");
}

/// The process ids whose parent is `pid` (from /proc).
#[cfg(target_os = "linux")]
fn children_of(pid: u32) -> Vec<u32> {
    let mut out = Vec::new();
    for e in std::fs::read_dir("/proc").unwrap().flatten() {
        let Ok(p) = e.file_name().to_string_lossy().parse::<u32>() else {
            continue;
        };
        let Ok(stat) = std::fs::read_to_string(format!("/proc/{p}/stat")) else {
            continue;
        };
        // pid (comm) state ppid ...: comm may hold spaces, so split after the last ')'.
        let rest = &stat[stat.rfind(')').unwrap() + 2..];
        let f: Vec<&str> = rest.split(' ').collect();
        if f[1].parse::<u32>() == Ok(pid) && f[0] != "Z" {
            out.push(p);
        }
    }
    out
}

#[cfg(target_os = "linux")]
fn alive(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .map(|s| {
            let rest = &s[s.rfind(')').unwrap() + 2..];
            !rest.starts_with('Z')
        })
        .unwrap_or(false)
}

#[cfg(target_os = "linux")]
#[test]
fn robustness_workers_die_with_their_parent() {
    for signal in ["TERM", "KILL"] {
        let mut parent = Command::new(env!("CARGO_BIN_EXE_ascent"))
            .args([
                "robustness",
                &mission("ch7-m1"),
                "--max-seconds",
                "600",
                "-j",
                "2",
                "--quiet",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let t = Instant::now();
        let workers = loop {
            let w = children_of(parent.id());
            if !w.is_empty() {
                break w;
            }
            assert!(t.elapsed() < Duration::from_secs(30), "no worker started");
            std::thread::sleep(Duration::from_millis(20));
        };
        let ok = Command::new("kill")
            .arg(format!("-{signal}"))
            .arg(parent.id().to_string())
            .status()
            .unwrap();
        assert!(ok.success());
        parent.wait().unwrap();
        let t = Instant::now();
        while workers.iter().any(|&w| alive(w)) {
            assert!(
                t.elapsed() < Duration::from_secs(10),
                "SIG{signal}: workers {workers:?} outlived their parent"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

// ------------------------------------------------------------------ 4. output directories

#[test]
fn a_plan_replaces_an_earlier_runs_files_and_leaves_others() {
    let d = scratch("unit");
    for f in ["cycles.csv", "plot.svg", "summary.json", "notes.txt"] {
        std::fs::write(d.join(f), "earlier").unwrap();
    }
    let o = ascent(&["plan", &mission("ch6-m1"), "-o", &d.display().to_string()]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let mut names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["notes.txt", "profile.csv", "summary.json"]);
    assert_eq!(
        std::fs::read_to_string(d.join("notes.txt")).unwrap(),
        "earlier"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_destination_that_cannot_take_the_files_is_found_before_solving() {
    let d = scratch("dest");
    std::fs::create_dir_all(d.join("run/summary.json")).unwrap();
    std::fs::write(d.join("afile"), "x").unwrap();
    // A lift-off mission takes seconds to plan: the refusal comes before it.
    for (dir, words) in [
        ("run", &["summary.json is not a regular file"][..]),
        ("afile", &["afile exists and is not a directory"]),
        ("afile/sub", &["afile is not a directory"]),
    ] {
        let t = Instant::now();
        let o = ascent_in(&d, &["plan", &mission("ch6-m3"), "-o", dir]);
        bad_input(&o, words);
        assert!(
            t.elapsed() < Duration::from_secs(2),
            "{dir}: {:?}",
            t.elapsed()
        );
    }
    assert!(!d.join("run/profile.csv").exists(), "nothing written");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn without_o_plan_writes_into_out_of_the_mission_name_and_says_so() {
    let d = scratch("default");
    let o = ascent_in(&d, &["plan", &mission("ch6-m1")]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert!(d.join("out/ch6-m1/summary.json").is_file());
    assert!(
        out(&o).contains("wrote out/ch6-m1/summary.json"),
        "{}",
        out(&o)
    );
    let o = ascent_in(&d, &["plan", &mission("ch6-m2")]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert!(d.join("out/ch6-m1/summary.json").is_file(), "not clobbered");
    assert!(d.join("out/ch6-m2/summary.json").is_file());
    let _ = std::fs::remove_dir_all(&d);
}

// ------------------------------------------------------------------ 5. messages

#[test]
fn type_errors_and_duplicate_keys_are_in_user_words() {
    let d = scratch("words");
    let m1 = mission("ch6-m1");
    for (set, words) in [
        (
            "target.eccentricity=\"x\"",
            &["target.eccentricity: expected a number, got the string \"x\""][..],
        ),
        (
            "vacuum.max_iterations=1.5",
            &["vacuum.max_iterations: expected a whole number >= 0"],
        ),
        ("target=5", &["target: expected a table"]),
        (
            "start.position_m=5",
            &["start.position_m: expected an array of 3 numbers"],
        ),
        ("name=5", &["name: expected a string"]),
    ] {
        let o = ascent(&["check", &m1, "--set", set]);
        bad_input(&o, words);
        for word in ["f64", "u32", "usize", "struct", "Raw", "sequence", "wanted"] {
            assert!(!err(&o).contains(word), "{set}: {}", err(&o));
        }
    }
    let dup = edited_m1(
        &d,
        "eccentricity = 0.005",
        "eccentricity = 0.005\neccentricity = 0.1",
    );
    bad_input(&ascent(&["check", &dup]), &["duplicate key `eccentricity`"]);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn check_prints_the_atmospheric_lines_only_for_liftoff_missions() {
    let vac = out(&ascent(&["check", &mission("ch6-m1")]));
    for absent in ["atmospheric solver", "initial guess", "first stage"] {
        assert!(!vac.contains(absent), "{absent} in: {vac}");
    }
    assert!(vac.contains("guidance (fly): cycle"), "{vac}");
    let lift = out(&ascent(&["check", &mission("ch6-m3")]));
    for present in ["atmospheric solver", "initial guess", "first stage"] {
        assert!(lift.contains(present), "{present} not in: {lift}");
    }
}

#[test]
fn plan_labels_each_solvers_statistics_and_explains_the_truth_check() {
    let d = scratch("labels");
    let o = ascent(&[
        "plan",
        &mission("ch6-m3"),
        "--set",
        "endo.solver=fd",
        "-o",
        &d.display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let text = out(&o);
    let first = text.lines().next().unwrap();
    assert!(
        first.contains("converged (FD ") && first.contains("; AMS ") && first.contains("|S| = "),
        "{first}"
    );
    assert!(first.contains("junction "), "{first}");
    let truth = text.lines().nth(1).unwrap();
    assert!(truth.contains("the planner's model error"), "{truth}");
    let _ = std::fs::remove_dir_all(&d);
}
