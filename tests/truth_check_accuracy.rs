//! Plans whose truth flight lands on the orbit (issue 14, item 5) and the whole-second arc
//! defect (item 6): the open-loop truth check (the planned steering flown by the truth
//! simulator under inverse-square gravity) against the target.

mod common;
use ascent::mission::{load_mission, Mission, OrbitElement, Start, TargetKind};
use ascent::output::summary::{Insertion, InsertionErrors};
use ascent::run::plan::plan;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn load(path: &Path) -> Mission {
    load_mission(path, &[]).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The semi-major axis error (m) when the target constrains a, else the radius error.
fn size_error_m(m: &Mission, ins: &Insertion, e: &InsertionErrors) -> f64 {
    let t = &m.target;
    if t.kind == TargetKind::Elements && t.elements.contains(&OrbitElement::SemiMajorAxis) {
        let a_star = (m.planet.radius_m + 1e3 * t.insertion_altitude_km) / (1.0 - t.eccentricity);
        ins.semi_major_axis_km * 1e3 - a_star
    } else {
        e.dr_m
    }
}

/// The speed error (m/s) when the target constrains the insertion point (four, five, or
/// elements with "fpa"); None for an elements target that leaves it free.
fn speed_error(m: &Mission, e: &InsertionErrors) -> Option<f64> {
    let t = &m.target;
    (t.kind != TargetKind::Elements || t.elements.contains(&OrbitElement::FlightPath))
        .then_some(e.dv_mps)
}

fn check_within(tag: &str, m: &Mission, ins: &Insertion, e: &InsertionErrors) {
    let dr = size_error_m(m, ins, e);
    assert!(dr.abs() < 50.0, "{tag}: radius/a error {dr:.2} m ({e:?})");
    if let Some(dv) = speed_error(m, e) {
        assert!(dv.abs() < 0.05, "{tag}: speed error {dv:.4} m/s ({e:?})");
    }
}

/// Every shipped mission: from a given state the whole truth check; from lift-off the
/// vacuum part flown from the planned x(tau_1) (the atmospheric part's own discretisation
/// error, reported as `at_tau1`, is not the vacuum model's: README, "Truth check").
/// Measured: vacuum missions dr -0.2 m, dV 3e-4 m/s; the vacuum parts of the lift-off
/// missions -0.14 to -0.20 m, 2.4e-4 to 3.1e-4 m/s (with one linear-gravity frequency per
/// arc and no forcing they were -0.16 to -2.2 km and up to 1.6 m/s).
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
        match m.start {
            Start::State(_) => {
                assert!(t.at_tau1.is_none() && t.vacuum_only.is_none());
                check_within(&tag, &m, &t.insertion, &t.errors);
            }
            Start::Liftoff => {
                let at = t.at_tau1.as_ref().expect("lift-off: truth at tau_1");
                assert!(at.dposition_m.is_finite() && at.dmass_kg.abs() < 1e-3, "{at:?}");
                let v = t.vacuum_only.as_ref().expect("lift-off: vacuum part alone");
                // The vacuum part's insertion; its a error is read from dr and dV here
                // (no shipped lift-off mission targets elements).
                assert_ne!(m.target.kind, TargetKind::Elements, "{tag}");
                assert!(v.dr_m.abs() < 50.0 && v.dv_mps.abs() < 0.05, "{tag}: {v:?}");
            }
        }
    }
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
    assert!((t.insertion.eccentricity - 0.7308).abs() < 2e-6, "{:?}", t.insertion);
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
