//! Plans whose truth flight lands on the orbit (issue 14, item 5) and the whole-second arc
//! defect (item 6): the open-loop truth check (the planned steering flown by the truth
//! simulator under inverse-square gravity) against the target, with the vacuum burns on
//! `vacuum.gravity_reference = "along_path"`, the default (docs/model.md, Sec. 10).

mod common;
use ascent::app::plan::plan;
use ascent::mission::{load_mission, Mission, OrbitElement, Start, TargetKind};
use ascent::output::summary::{Insertion, InsertionErrors};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The gravity model under test: `vacuum.gravity_reference = "along_path"` (the default,
/// set explicitly so that this file keeps testing it if the default changes).
const ALONG: &str = "vacuum.gravity_reference=\"along_path\"";

fn load(path: &Path) -> Mission {
    load_mission(path, &[ALONG.to_string()]).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The semi-major axis error (m) when the target constrains a, else the radius error.
fn size_error_m(m: &Mission, ins: &Insertion, e: &InsertionErrors) -> f64 {
    let t = &m.target;
    if t.kind == TargetKind::Elements && t.elements.contains(&OrbitElement::SemiMajorAxis) {
        let a_star = (m.planet.radius_m + 1e3 * t.insertion_altitude_km) / (1.0 - t.eccentricity);
        let da = ins.semi_major_axis_km * 1e3 - a_star;
        assert!((e.da_m.expect("a is constrained") - da).abs() < 1e-6);
        da
    } else {
        e.dr_m.expect("the insertion point is constrained")
    }
}

/// The speed error (m/s) when the target constrains the insertion point (four, five, or
/// elements with "fpa"); None for an elements target that leaves it free.
fn speed_error(m: &Mission, e: &InsertionErrors) -> Option<f64> {
    let t = &m.target;
    let constrained =
        t.kind != TargetKind::Elements || t.elements.contains(&OrbitElement::FlightPath);
    assert_eq!(constrained, e.dv_mps.is_some(), "{e:?}");
    e.dv_mps
}

fn check_within(tag: &str, m: &Mission, ins: &Insertion, e: &InsertionErrors) {
    let dr = size_error_m(m, ins, e);
    assert!(dr.abs() < 50.0, "{tag}: radius/a error {dr:.2} m ({e:?})");
    if let Some(dv) = speed_error(m, e) {
        assert!(dv.abs() < 0.05, "{tag}: speed error {dv:.4} m/s ({e:?})");
    }
}

/// Every shipped mission's whole open-loop truth check: from a given state, and from
/// lift-off the atmospheric part (the q-limited throttle flown by the truth's law) and the
/// vacuum part together. From lift-off the vacuum arcs start at the flown junction state
/// (`endo.junction_state = "flown"`, the default; docs/model.md, Sec. 11), so the whole
/// check flies the vacuum part from the state it was planned from and equals the vacuum
/// part flown alone (same start, same steering: asserted to 0.5 m and 1 mm/s). Measured (as
/// shipped, 100 nodes): vacuum missions dr -0.07 m, dV 1e-4 m/s; the lift-off missions dr
/// -0.05 to -0.00 m, dV up to 1e-4 m/s, Delta III da 28.5 m, the dog-leg da -0.01 m; at
/// tau_1 the truth is 2.1-2.6 m and 0.03-0.05 m/s from the atmospheric grid's x(tau_1)
/// (Delta III 18.6 m, 0.24 m/s), which `at_tau1` reports. With `"grid"` (the vacuum arcs
/// from the grid's x(tau_1)) the whole checks were dr -0.5 to 17.7 m on the circular
/// targets, da 59.5 m on the dog-leg and 6.1 km on Delta III (e = 0.73: 1 mm/s at tau_1 is
/// 29 m of a): [`the_grid_junction_state_leaves_the_grid_error_in_the_truth_check`].
#[test]
fn every_shipped_missions_truth_check_within_50_m_and_0_05_mps() {
    let mut names: Vec<PathBuf> = std::fs::read_dir(root().join("missions"))
        .expect("missions/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 11, "{names:?}");
    for path in names {
        let m = load(&path);
        let tag = path.file_name().unwrap().to_string_lossy().to_string();
        let out = plan(&m).unwrap_or_else(|e| panic!("{tag}: {e}"));
        let t = out.summary.truth_check.expect("plan runs the truth check");
        assert!(
            (t.final_mass_kg - out.summary.final_mass_kg).abs() < 1.0,
            "{tag}: truth mass {} vs plan {}",
            t.final_mass_kg,
            out.summary.final_mass_kg
        );
        check_within(&tag, &m, &t.insertion, &t.errors);
        match m.start {
            Start::State(_) => {
                assert!(t.at_tau1.is_none() && t.vacuum_only.is_none());
            }
            Start::Liftoff => {
                let at = t.at_tau1.as_ref().expect("lift-off: truth at tau_1");
                assert!(
                    at.dposition_m.is_finite() && at.dmass_kg.abs() < 1e-3,
                    "{at:?}"
                );
                let v = t.vacuum_only.as_ref().expect("lift-off: vacuum part alone");
                let (whole, alone) = (
                    size_error_m(&m, &t.insertion, &t.errors),
                    v.da_m.or(v.dr_m).expect("a or r constrained"),
                );
                assert!(
                    (whole - alone).abs() < 0.5,
                    "{tag}: whole {whole:.3} m, vacuum part alone {alone:.3} m"
                );
                if let (Some(a), Some(b)) = (t.errors.dv_mps, v.dv_mps) {
                    assert!((a - b).abs() < 1e-3, "{tag}: dV whole {a}, alone {b}");
                }
            }
        }
    }
}

/// The shipped mission `name` planned with `endo.junction_state = state`.
fn plan_with_junction_state(name: &str, state: &str) -> ascent::app::plan::PlanOutput {
    let path = root().join(format!("missions/{name}.toml"));
    let set = [
        ALONG.to_string(),
        format!("endo.junction_state=\"{state}\""),
    ];
    let m = load_mission(&path, &set).unwrap_or_else(|e| panic!("{name}: {e}"));
    plan(&m).unwrap_or_else(|e| panic!("{name} ({state}): {e}"))
}

/// With `endo.junction_state = "grid"` the vacuum arcs start at the atmospheric grid's
/// x(tau_1), as in the dissertation, and the whole truth check carries the grid's
/// second-order error at tau_1 through the vacuum flight. Delta III at 100 nodes: 18.6 m
/// and 0.24 m/s at tau_1, da 6076 m (1452 m at 200 nodes, 298 m at 400), the vacuum part
/// alone 28.5 m; the flown state ("flown", the default) lands the same plan within the
/// vacuum part's 28.5 m and moves m(t_f) from 7529.343 kg to 7529.711 kg.
#[test]
fn the_grid_junction_state_leaves_the_grid_error_in_the_truth_check() {
    let run = |state: &str| {
        let out = plan_with_junction_state("delta3", state);
        let t = out.summary.truth_check.expect("truth check");
        let at = t.at_tau1.expect("lift-off");
        let alone = t.vacuum_only.expect("lift-off").da_m.expect("a fixed");
        (
            out.summary.final_mass_kg,
            t.errors.da_m.expect("a fixed"),
            alone,
            at,
        )
    };
    let (m_grid, da_grid, alone_grid, at_grid) = run("grid");
    let (m_flown, da_flown, alone_flown, at_flown) = run("flown");
    // The grid's error at tau_1 is the same in both (it is the planner's atmospheric arc).
    assert!((at_grid.dvelocity_mps - 0.238).abs() < 0.005, "{at_grid:?}");
    assert!((at_flown.dvelocity_mps - at_grid.dvelocity_mps).abs() < 1e-3);
    assert!(
        da_grid > 5000.0 && da_grid < 7000.0,
        "grid: da {da_grid:.1} m"
    );
    assert!(alone_grid.abs() < 50.0 && alone_flown.abs() < 50.0);
    assert!(da_flown.abs() < 50.0, "flown: da {da_flown:.1} m");
    assert!((m_grid - 7529.343).abs() < 0.01, "grid: {m_grid} kg");
    assert!((m_flown - 7529.711).abs() < 0.01, "flown: {m_flown} kg");
}

/// The flown junction state is the truth's state at the end of the atmospheric phase: the
/// vacuum arcs of the `"flown"` plan start where those of the `"grid"` plan start plus the
/// truth-minus-grid difference the truth check reports at tau_1 (Mission 3: 2.6 m, 0.046
/// m/s), and the profile's last atmospheric row before tau_1 is the truth's state there.
#[test]
fn the_flown_junction_state_is_the_truths_state_at_tau_1() {
    let (grid, flown) = (
        plan_with_junction_state("ch6-m3", "grid"),
        plan_with_junction_state("ch6-m3", "flown"),
    );
    let (g, f) = (&grid.vacuum.setup.start, &flown.vacuum.setup.start);
    let at = flown
        .summary
        .truth_check
        .as_ref()
        .and_then(|t| t.at_tau1.clone())
        .expect("lift-off");
    let dr = (f.position_m - g.position_m).norm();
    let dv = (f.velocity_mps - g.velocity_mps).norm();
    assert!(dr > 1.0, "the flown state differs from the grid's: {dr} m");
    assert!((dr - at.dposition_m).abs() < 1e-3, "{dr} m vs {at:?}");
    assert!((dv - at.dvelocity_mps).abs() < 1e-6, "{dv} m/s vs {at:?}");
    assert!((f.time_s - g.time_s).abs() < 0.01 && f.mass_kg == g.mass_kg);
    assert_eq!(flown.summary.events.tau1_s, Some(f.time_s));
    // The vacuum profile starts at the flown state, the atmospheric rows are flown states.
    let first_vacuum = flown
        .rows
        .iter()
        .find(|r| r.t_s >= f.time_s - 1e-9)
        .expect("a row at tau_1");
    assert!((first_vacuum.x_m - f.position_m.x).abs() < 1e-6);
    let row_at = |rows: &[ascent::truth::observables::ProfileRow], t: f64| {
        let r = rows.iter().find(|r| (r.t_s - t).abs() < 1e-9).expect("row");
        nalgebra::Vector3::new(r.x_m, r.y_m, r.z_m)
    };
    let d100 = (row_at(&flown.rows, 100.0) - row_at(&grid.rows, 100.0)).norm();
    assert!(
        d100 > 0.0 && d100 < dr,
        "at 100 s the rows differ by {d100} m"
    );
}

/// A Delta-III-like long single burn (about 670 s, 131 km of radius) to a highly
/// elliptical orbit, where 1 mm/s of speed is 29 m of semi-major axis: measured da 36 m
/// (with one frequency and no forcing: 4-5 km as issue 14 found; with the forcing but the
/// whole burn as one 4-panel Milne arc, -143 m: the sub-arcs of at most 150 s keep the
/// quadrature step short).
#[test]
fn a_long_single_burn_lands_within_50_m_in_semi_major_axis() {
    let path = root().join("tests/data/long-burn.toml");
    let m = load(&path);
    let out = plan(&m).expect("long burn plans");
    let t = out.summary.truth_check.expect("truth check");
    let da = size_error_m(&m, &t.insertion, &t.errors);
    assert!(da.abs() < 50.0, "da {da:.2} m");
    assert!(
        (t.insertion.eccentricity - 0.7308).abs() < 2e-6,
        "{:?}",
        t.insertion
    );
    // Issue 14 item 6: the errors of the constrained elements, none against a perigee
    // insertion the target does not ask for.
    let e = &t.errors;
    assert!(
        e.dr_m.is_none() && e.dv_mps.is_none() && e.dgamma_deg.is_none(),
        "{e:?}"
    );
    assert!(e.draan_deg.expect("node fixed").abs() < 1e-6, "{e:?}");
    assert!(e.dargp_deg.expect("argp fixed").abs() < 1e-3, "{e:?}");
    assert!(out.summary.stage3_burn_s > 600.0);
}

/// Issue 14 item 6: a vacuum segment with a whole-second `duration_s` (110.0 s) made
/// `plan` exit 1 ("steering table row N: times must be finite and strictly increasing": the
/// arc end, back from solver units as 110.00000000000001 s, was sampled twice).
#[test]
fn a_whole_second_vacuum_segment_plans_and_samples_each_instant_once() {
    let path = root().join("tests/data/whole-second.toml");
    let m = load(&path);
    let out = plan(&m).expect("whole-second segment plans");
    assert!(out.steering.windows(2).all(|w| w[1].t_s > w[0].t_s));
    assert!(out.rows.windows(2).all(|w| w[1].t_s > w[0].t_s));
    // The 110 s segment's end is a row: 156.39 + 110 s.
    assert!(out.rows.iter().any(|r| (r.t_s - 266.39).abs() < 1e-9));
    let t = out.summary.truth_check.expect("truth check");
    check_within("whole-second", &m, &t.insertion, &t.errors);
}

/// README's vacuum regression tables with the default `along_path` model: Missions 1 and 2
/// against the independent optima (direct method, true gravity, this model). The state
/// flies the inverse-square field and the costate is that of the inverse-square field along
/// the path (docs/model.md, Sec. 10), so the plan is the optimum of the same problem: every
/// mass within 0.05 kg of the optimum (given to 0.1 kg), every stage-3 burn within 0.01 s and
/// every coast within 0.06 s of the optimum's (given to 0.1 s). With the costate of linear
/// gravity (Eq. 4.7) in its place the masses sat 0.9-12.6 kg below (-0.002 % at 152 km to
/// -0.034 % at 550 km), the burns 0.07-0.92 s long. Pinned: this solver's masses to 0.01 kg,
/// burns and coasts to 0.01 s; the truth flight's insertion within 1 m and 1 mm/s.
#[test]
fn vacuum_regression_rows_sit_at_the_optima() {
    // (mission, altitude km, optimum m kg, optimum burn s, optimum coast s, pinned m kg,
    // pinned burn s, pinned coast s)
    type Row = (&'static str, f64, f64, f64, f64, f64, f64, f64);
    let rows: [Row; 9] = [
        (
            "ch6-m1", 152.383325, 38913.7, 151.73, 236.8, 38913.691, 151.732, 236.814,
        ),
        (
            "ch6-m1", 251.883325, 38441.5, 186.07, 374.2, 38441.523, 186.071, 374.169,
        ),
        (
            "ch6-m1", 351.383325, 37980.9, 219.57, 446.6, 37980.921, 219.569, 446.547,
        ),
        (
            "ch6-m1", 450.883325, 37519.3, 253.14, 490.5, 37519.344, 253.139, 490.447,
        ),
        (
            "ch6-m1", 550.383325, 37052.1, 287.12, 517.9, 37052.059, 287.123, 517.871,
        ),
        (
            "ch6-m2", 185.2, 38768.2, 162.31, 312.2, 38768.187, 162.314, 312.181,
        ),
        (
            "ch6-m2", 285.2, 38329.0, 194.25, 408.4, 38329.025, 194.253, 408.369,
        ),
        (
            "ch6-m2", 385.2, 37877.8, 227.07, 466.1, 37877.773, 227.071, 466.056,
        ),
        (
            "ch6-m2", 485.2, 37417.9, 260.51, 502.4, 37417.927, 260.514, 502.346,
        ),
    ];
    for (name, alt, m_opt, burn_opt, coast_opt, m_pin, burn_pin, coast_pin) in rows {
        let p = common::plan_at(name, alt, &[ALONG]);
        let s = &p.summary;
        assert!(
            (s.final_mass_kg - m_opt).abs() < 0.05,
            "{name} {alt}: m {:.3} vs optimum {m_opt}",
            s.final_mass_kg
        );
        assert!(
            (s.stage3_burn_s - burn_opt).abs() < 0.01,
            "{name} {alt}: burn {:.3} vs optimum {burn_opt}",
            s.stage3_burn_s
        );
        assert!(
            (s.coast_s - coast_opt).abs() < 0.06,
            "{name} {alt}: coast {:.3} vs optimum {coast_opt}",
            s.coast_s
        );
        assert!(
            (s.final_mass_kg - m_pin).abs() < 0.01,
            "{name} {alt}: m {:.3} vs pinned {m_pin}",
            s.final_mass_kg
        );
        assert!(
            (s.stage3_burn_s - burn_pin).abs() < 0.01 && (s.coast_s - coast_pin).abs() < 0.01,
            "{name} {alt}: burn {:.3} coast {:.3} vs pinned {burn_pin} {coast_pin}",
            s.stage3_burn_s,
            s.coast_s
        );
        let e = &s.truth_check.as_ref().expect("truth check").errors;
        let (dr, dv) = (e.dr_m.expect("four/five"), e.dv_mps.expect("four/five"));
        assert!(dr.abs() < 1.0 && dv.abs() < 1e-3, "{name} {alt}: {e:?}");
    }
}
