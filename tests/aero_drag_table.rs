//! Drag only with C_D against Mach from a table (`model = "table"` with columns `mach`,
//! `cd`): the Delta III benchmark (`tests/data/drag-table.toml`, its vehicle with a
//! transonic C_D(Ma) rise about the benchmark's 0.5) plans with FD and FPI; a constant
//! curve gives the constant-C_D plan; a bad curve is bad input naming the file, the line
//! and the column.

mod common;
use ascent::app::plan::plan;
use ascent::mission::{load_mission, Mission};
use ascent::model::aero::AeroModel;
use std::path::PathBuf;

fn path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn drag_table_mission(overrides: &[&str]) -> Mission {
    let ov: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    load_mission(&path("tests/data/drag-table.toml"), &ov).expect("test mission loads")
}

#[test]
fn the_drag_table_mission_plans_with_fd_and_fpi() {
    let m = drag_table_mission(&[]);
    assert!(matches!(m.vehicle.aero, AeroModel::DragTable(_)));
    let mut masses = Vec::new();
    for solver in ["fd", "fpi"] {
        let set = format!("endo.solver={solver}");
        let out = plan(&drag_table_mission(&[&set])).unwrap_or_else(|e| panic!("{solver}: {e}"));
        let s = &out.summary;
        assert!(s.converged, "{solver}");
        assert!(
            (s.insertion.semi_major_axis_km - 24_361.140).abs() < 1e-3,
            "{solver}: {:?}",
            s.insertion
        );
        eprintln!(
            "{solver}: m(t_f) {:.3} kg, t_f {:.3} s",
            s.final_mass_kg, s.events.final_s
        );
        masses.push(s.final_mass_kg);
    }
    assert!((masses[0] - masses[1]).abs() < 0.01, "FD vs FPI {masses:?}");
    // Measured (FD and FPI, 100 nodes): 7532.230 kg at t_f 924.03 s, against 7529.711 kg
    // with the constant 0.5: the curve is above 0.5 only between Mach 0.87 and 2.3 (up
    // to 0.70 at 1.15) and below it elsewhere, 2.52 kg less drag loss in all. (Re-measured
    // when the vacuum arcs moved to the flown junction state: 7531.865 kg from the grid's
    // x(tau_1), against 7529.343 kg; 7531.774 kg before the true field along the path.)
    assert!((masses[0] - 7532.230).abs() < 0.01, "{masses:?}");
}

/// A curve that is 0.5 at every Mach number is the constant drag-only model: same plan.
#[test]
fn a_constant_curve_gives_the_constant_drag_plan() {
    let dir = common::cli::tmpdir_created("constant");
    let csv = dir.join("constant.csv");
    std::fs::write(&csv, "mach,cd\n0,0.5\n1,0.5\n3,0.5\n10,0.5\n").unwrap();
    let aero = format!(
        "vehicle.aero={{ model = \"table\", table_csv = \"{}\" }}",
        csv.display()
    );
    let table = plan(&drag_table_mission(&["endo.solver=fd", &aero])).expect("table plan");
    let constant = plan(&common::mission("delta3", &["endo.solver=fd"])).expect("delta3");
    let (a, b) = (table.summary.final_mass_kg, constant.summary.final_mass_kg);
    assert!((a - b).abs() < 1e-6, "table {a} kg, constant {b} kg");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_describes_the_curve_and_a_bad_curve_is_bad_input_with_its_line_and_column() {
    let mission = path("tests/data/drag-table.toml");
    let o = common::cli::run(&["check", mission.to_str().unwrap()]);
    let (out, err) = common::cli::text(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        out.contains("aero: drag only, C_D against Mach from table drag-table.csv (10 Mach numbers, Ma 0 to 10"),
        "{out}"
    );
    let dir = common::cli::tmpdir_created("bad");
    let csv = dir.join("bad.csv");
    std::fs::write(&csv, "mach,cd\n0,0.5\n0.8,0.5x\n").unwrap();
    let aero = format!(
        "vehicle.aero={{ model = \"table\", table_csv = \"{}\" }}",
        csv.display()
    );
    let o = common::cli::run(&["check", mission.to_str().unwrap(), "--set", &aero]);
    let (_, err) = common::cli::text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("aero.table_csv"), "{err}");
    assert!(err.contains(&csv.display().to_string()), "{err}");
    assert!(
        err.contains("line 3, column 2 (cd): expected a finite number, got \"0.5x\""),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
