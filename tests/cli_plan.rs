//! `ascent plan` and `ascent sweep` end to end through the binary.

mod common;
use common::cli::{ascent, shipped as mission, tmpdir};

#[test]
fn plan_writes_summary_and_profile() {
    let out = tmpdir("plan");
    let st = ascent()
        .arg("plan")
        .arg(mission("ch6-m1.toml"))
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    common::assert_summary_valid(&out.join("summary.json"), "plan");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["converged"], true);
    for key in ["tau1_s", "meco_s", "oms_s", "final_s"] {
        assert!(summary["events"][key].is_number(), "{key}");
    }
    assert!(summary["truth_check"]["final_mass_kg"].is_number());
    let csv = std::fs::read_to_string(out.join("profile.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert_eq!(
        header,
        "t_s,phase,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,mass_kg,throttle,thrust_n,ub_x,ub_y,ub_z,altitude_m,speed_mps,vrel_mps,fpa_deg,alpha_deg,pitch_deg,yaw_deg,q_pa,axial_accel_g,mach"
    );
    // A row at least every second.
    let t: Vec<f64> = lines
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(t
        .windows(2)
        .all(|w| w[1] > w[0] && w[1] - w[0] <= 1.0 + 1e-9));
    let final_s = summary["events"]["final_s"].as_f64().unwrap();
    assert!((t.last().unwrap() - final_s).abs() < 1e-9);
}

#[test]
fn non_convergence_exits_1_names_residual_and_iterations_and_writes_nothing() {
    let out = tmpdir("noconv");
    let st = ascent()
        .args(["plan"])
        .arg(mission("ch6-m1.toml"))
        .args(["--set", "vacuum.max_iterations=2", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(1));
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(
        err.contains("did not converge")
            && err.contains("residual norm")
            && err.contains("iterations"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written");
}

/// Mission 3 from lift-off with FD and the q-limit inside the plan (the issue's "done
/// when"): converges from the default guess and its open-loop truth check reaches the
/// target orbit (within the 100-node discretisation error: < 1 km, < 1 m/s, 0.01 deg).
#[test]
fn mission_3_plans_from_liftoff_with_fd() {
    let out = tmpdir("liftoff-m3-fd");
    let st = ascent()
        .arg("plan")
        .arg(mission("ch6-m3.toml"))
        .args(["--set", "endo.solver=fd", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    common::assert_summary_valid(&out.join("summary.json"), "plan");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let tc = &s["truth_check"]["errors"];
    let get = |k: &str| tc[k].as_f64().unwrap_or_else(|| panic!("{k} in {tc}"));
    assert!(get("dr_m").abs() < 1000.0, "{tc}");
    assert!(get("dv_mps").abs() < 1.0, "{tc}");
    assert!(get("dgamma_deg").abs() < 0.01, "{tc}");
    assert!(get("di_deg").abs() < 1e-3, "{tc}");
}

/// A lift-off plan whose vacuum solver cannot converge says where and exits 1.
#[test]
fn liftoff_non_convergence_says_where() {
    let st = ascent()
        .arg("plan")
        .arg(mission("ch6-m3.toml"))
        .args([
            "--set",
            "endo.solver=fd",
            "--set",
            "vacuum.max_iterations=1",
            "-o",
        ])
        .arg(tmpdir("liftoff-fail"))
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(1));
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(err.contains("vacuum") && err.contains("iteration"), "{err}");
}

#[test]
fn sweep_writes_one_row_per_case_and_failures_are_rows() {
    let st = ascent()
        .arg("sweep")
        .arg(mission("ch6-m2.toml"))
        .args(["--over", "target.insertion_altitude_km=185.2:485.2:100"])
        .output()
        .unwrap();
    assert!(st.status.success());
    let text = String::from_utf8_lossy(&st.stdout);
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), 5, "{text}");
    assert!(rows[0].starts_with("key,value,converged,tau1_s,meco_minus_tau1_s,coast_s,stage3_burn_s,final_s,final_mass_kg,solve_ms"));
    assert!(rows[1..].iter().all(|r| r.contains(",true,")));
    // Two iterations cannot converge: both cases are rows that say so, the sweep goes on.
    let st = ascent()
        .arg("sweep")
        .arg(mission("ch6-m2.toml"))
        .args(["--over", "vacuum.max_iterations=1:2:1", "--format", "jsonl"])
        .output()
        .unwrap();
    // Not every case converged: exit 1, every row still written.
    assert_eq!(st.status.code(), Some(1));
    let text = String::from_utf8_lossy(&st.stdout);
    let rows: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(rows.len(), 2);
    assert!(rows
        .iter()
        .all(|r| r["converged"] == false
            && r["error"].as_str().unwrap().contains("did not converge")));
}

#[test]
fn sweep_rejects_a_bad_range_with_status_2() {
    let st = ascent()
        .arg("sweep")
        .arg(mission("ch6-m2.toml"))
        .args(["--over", "target.insertion_altitude_km=5:1:1"])
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(2));
}

/// A closed standard output (`ascent plan ... | head -0`) ends the run quietly with exit 0,
/// the files written, as `cat` or `rg` do; `println!` used to panic there.
#[test]
fn plan_into_a_closed_pipe_ends_quietly() {
    let out = tmpdir("closed-pipe");
    let mut child = ascent()
        .arg("plan")
        .arg(mission("ch6-m1.toml"))
        .arg("-o")
        .arg(&out)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before anything is written
    let done = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&done.stderr);
    assert_eq!(done.status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked") && err.is_empty(), "{err}");
    assert!(out.join("summary.json").is_file());
    let _ = std::fs::remove_dir_all(&out);
}
