//! `ascent fly` end to end through the binary: the three output files and their
//! contract (docs/output-format.md), `--quiet`, and the exit status without a plan.

mod common;
use common::cli::{ascent, shipped as mission, tmpdir};
use std::path::PathBuf;

fn fly(tag: &str, name: &str, extra: &[&str]) -> (PathBuf, std::process::Output) {
    let out = tmpdir(tag);
    let st = ascent()
        .arg("fly")
        .arg(mission(name))
        .arg("-o")
        .arg(&out)
        .args(extra)
        .output()
        .unwrap();
    (out, st)
}

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[test]
fn fly_writes_summary_cycles_and_profile() {
    let (out, st) = fly("m1", "ch6-m1.toml", &[]);
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    assert!(st.stderr.is_empty(), "nothing on stderr on success");
    let stdout = String::from_utf8_lossy(&st.stdout);
    assert!(stdout.contains("ch6-m1: cut-off at"), "{stdout}");
    common::assert_summary_valid(&out.join("summary.json"), "fly");
    let s = json(&out.join("summary.json"));
    let errors = &s["errors"];
    for key in [
        "delta_r_m",
        "delta_v_mps",
        "delta_gamma_deg",
        "delta_i_deg",
        "delta_e",
    ] {
        assert!(errors[key].is_number(), "{key}");
    }
    assert!(
        errors.get("delta_omega_deg").is_none(),
        "free node: no Omega"
    );
    assert!(s["final_mass_kg"].as_f64().unwrap() > 38_000.0);
    assert_eq!(s["cutoff"]["reason"], "energy");
    for key in ["count", "failures", "worst_solve_ms", "median_solve_ms"] {
        assert!(s["cycles"][key].is_number(), "{key}");
    }
    for key in ["tau1_s", "meco_s", "oms_s", "final_s"] {
        assert!(s["events"][key].is_number(), "{key}");
    }
    assert_eq!(
        s["flight_events"].as_array().unwrap().last().unwrap()["kind"],
        "cutoff"
    );
    // cycles.csv: the header, then one row per cycle on the 1-s grid.
    let cycles = std::fs::read_to_string(out.join("cycles.csv")).unwrap();
    let mut lines = cycles.lines();
    assert_eq!(
        lines.next().unwrap(),
        "cycle,time_s,phase,solver,iterations,residual,solve_ms,converged,endo_iterations,ams_iterations,t_go_s"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len() as u64, s["cycles"]["count"].as_u64().unwrap());
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), 11);
        assert_eq!(r[0].parse::<usize>().unwrap(), k);
        // A vacuum cycle: no atmospheric iterations, its AMS iterations are its own.
        assert_eq!(r[8], "0");
        assert_eq!(r[9], r[4]);
        let t: f64 = r[1].parse().unwrap();
        assert!((t - 156.39 - k as f64).abs() < 1e-9, "row {k}: t {t}");
        assert_eq!(r[7], "true");
    }
    // profile.csv as `ascent plan` writes it, from the start state to cut-off.
    let csv = std::fs::read_to_string(out.join("profile.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t_s,phase,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,mass_kg,throttle,thrust_n,ub_x,ub_y,ub_z,altitude_m,speed_mps,vrel_mps,fpa_deg,alpha_deg,pitch_deg,yaw_deg,q_pa,axial_accel_g,mach"
    );
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let t: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert!(t
        .windows(2)
        .all(|w| w[1] > w[0] && w[1] - w[0] <= 1.0 + 1e-9));
    assert_eq!(t[0], 156.39);
    assert!((t.last().unwrap() - s["events"]["final_s"].as_f64().unwrap()).abs() < 1e-9);
    let phases: Vec<&str> = rows.iter().map(|r| r[1].as_str()).collect();
    let mut seen = phases.clone();
    seen.dedup();
    assert_eq!(seen, ["stage2", "coast", "stage3"]);
}

#[test]
fn a_node_target_reports_omega_and_quiet_prints_nothing() {
    let (out, st) = fly(
        "m2",
        "ch6-m2.toml",
        &["--quiet", "--set", "guidance.cycle_s=4"],
    );
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    assert!(st.stdout.is_empty() && st.stderr.is_empty());
    common::assert_summary_valid(&out.join("summary.json"), "fly");
    let s = json(&out.join("summary.json"));
    assert!(s["errors"]["delta_omega_deg"].as_f64().unwrap().abs() < 1e-3);
    assert_eq!(s["guidance"]["cycle_s"], 4.0);
}

#[test]
fn no_plan_at_the_first_cycle_exits_1_naming_it_and_writes_nothing() {
    // One Newton iteration cannot solve the cold problem.
    let (out, st) = fly(
        "noplan",
        "ch6-m1.toml",
        &["--set", "vacuum.max_iterations=1"],
    );
    assert_eq!(st.status.code(), Some(1));
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(
        err.contains("guidance cycle 0 at t = 156.390 s: no plan"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn bad_guidance_input_exits_2() {
    let cases = [
        (
            "guidance.endgame_s=-1",
            "guidance.endgame_s: expected a value in [0, 60] s, got -1",
        ),
        (
            "guidance.junction_tolerance=0",
            "guidance.junction_tolerance",
        ),
    ];
    for (set, message) in cases {
        let (_, st) = fly("bad", "ch6-m1.toml", &["--set", set]);
        assert_eq!(st.status.code(), Some(2), "{set}");
        let err = String::from_utf8_lossy(&st.stderr);
        assert!(err.contains(message), "{set}: {err}");
    }
}
