//! FPI against FD on whole ascents from lift-off (Sec. 5.1 junction around each solver),
//! from the default cold start (no `[guess]`): the twelve rows of Tables 6.9-6.11
//! (Missions 3, 4, 5 at 185.2-485.2 km, q-limit off, as in tests/regress_liftoff.rs) and
//! the three missions at 185.2 km with the q-limit on (the missions' default).
//!
//! What is asserted and why: FD and FPI solve the same discrete equations (Eqs. 5.5-5.7)
//! and the junction stops at the same tolerance (1e-9 in x(tau_1)), so the plans agree to
//! far better than the dissertation's FD/FPI pairs do (0.01 % in m(tau_f), 0.1 s in tau_1,
//! the coast and the stage-3 burn, the tolerances asserted here). Measured: |dm| / m at
//! most 1.1e-9, the times within 5e-6 s. The FPI work is bounded too (outer iterations summed
//! over the junction iterations; measured 39-49 with the q-limit off), so that a loss of
//! the accelerations of src/endo/fpi_options.rs shows.

mod common;

use ascent::app::plan::plan;
use ascent::mission::Mission;
use ascent::model::aero::{AeroModel, RationalFit};
use ascent::output::summary::Summary;

fn solve(mission: &Mission) -> Summary {
    plan(mission)
        .unwrap_or_else(|e| panic!("{}: {e}", mission.name))
        .summary
}

/// (FD, FPI) summaries of `name` with `overrides`, after `edit`.
fn fd_and_fpi(name: &str, overrides: &[&str], edit: impl Fn(&mut Mission)) -> (Summary, Summary) {
    let run = |solver: &str| {
        let s = format!("endo.solver={solver}");
        let mut ov = vec![s.as_str()];
        ov.extend_from_slice(overrides);
        let mut m = common::mission(name, &ov);
        edit(&mut m);
        solve(&m)
    };
    (run("fd"), run("fpi"))
}

/// Assert the agreement of the module docs; returns (FD m_f, FPI m_f, FPI outer
/// iterations of the last plan).
fn agree(label: &str, fd: &Summary, fpi: &Summary) -> (f64, f64, usize) {
    let (a, b) = (fd.final_mass_kg, fpi.final_mass_kg);
    let tau1 = |s: &Summary| s.events.tau1_s.expect("lift-off plan has tau_1");
    let times = [
        ("tau_1", tau1(fd), tau1(fpi)),
        ("coast", fd.coast_s, fpi.coast_s),
        ("stage-3 burn", fd.stage3_burn_s, fpi.stage3_burn_s),
    ];
    let endo = &fpi.solvers[0];
    println!(
        "{label}: FD {a:.3} kg, FPI {b:.3} kg ({:+.1e}); d tau_1 {:+.1e} s, d coast {:+.1e} s, \
         d burn {:+.1e} s; FPI {} outer iterations, {:.0} ms",
        common::rel(b, a),
        times[0].2 - times[0].1,
        times[1].2 - times[1].1,
        times[2].2 - times[2].1,
        endo.iterations,
        endo.wall_ms
    );
    assert_eq!(endo.name, "fpi");
    assert!(
        common::rel(b, a).abs() < 1e-4,
        "{label}: FD {a} kg, FPI {b} kg"
    );
    for (what, x, y) in times {
        assert!((x - y).abs() < 0.1, "{label}: {what} FD {x} s, FPI {y} s");
    }
    (a, b, endo.iterations)
}

/// The four rows of one mission (q-limit off).
fn rows(name: &str) {
    for alt in [185.2, 285.2, 385.2, 485.2] {
        let a = format!("target.insertion_altitude_km={alt}");
        let (fd, fpi) = fd_and_fpi(name, &["endo.q_limit=false", &a], |_| {});
        let (_, _, outer) = agree(&format!("{name} {alt} km"), &fd, &fpi);
        assert!(outer <= 70, "{name} {alt} km: {outer} outer iterations");
    }
}

#[test]
fn regress_table_6_9_fpi_matches_fd() {
    rows("ch6-m3");
}

#[test]
fn regress_table_6_10_fpi_matches_fd() {
    rows("ch6-m4");
}

#[test]
fn regress_table_6_11_fpi_matches_fd() {
    rows("ch6-m5");
}

/// With the q-limit (the missions' default): the throttle the laws give is fed back into
/// the plan (src/junction_throttle.rs), so FPI runs inside a second fixed-point loop.
#[test]
fn fpi_matches_fd_with_the_q_limit() {
    for name in ["ch6-m3", "ch6-m4", "ch6-m5"] {
        let (fd, fpi) = fd_and_fpi(name, &[], |_| {});
        agree(&format!("{name} 185.2 km, q-limit"), &fd, &fpi);
    }
}

fn zero(fit: &mut RationalFit) {
    fit.num.iter_mut().for_each(|c| *c = 0.0);
}

/// ch6-m4 (no q-limit) in the plane without Earth rotation and with C_A even and C_N odd in
/// alpha (C_A1 = C_N0 = C_N2 = 0): the optimal body axis is then continuous in x and p and
/// the lift-off yaw mode is absent. FPI matches FD here too.
#[test]
fn regress_ch6_m4_planar_symmetric_aero_fpi_matches_fd() {
    let (fd, fpi) = fd_and_fpi(
        "ch6-m4",
        &["endo.q_limit=false", "planet.rotation_rad_s=0"],
        |m| {
            let AeroModel::Rational(a) = &mut m.vehicle.aero else {
                panic!("ch6-m4 uses the rational fits");
            };
            zero(&mut a.ca1);
            zero(&mut a.cn0);
            zero(&mut a.cn2);
        },
    );
    let (_, _, outer) = agree("planar symmetric ch6-m4", &fd, &fpi);
    assert!(outer <= 70, "{outer} outer iterations");
}

/// `endo.fpi_acceleration = false` gives the dissertation's FPI (Sec. 5.2.5, Matrix Norm
/// inner relaxation); the default the project's, with the full-matrix Theta; the
/// full-matrix rule is inner-only like the other Jacobian rules.
#[test]
fn fpi_options_from_the_mission() {
    use ascent::endo::fpi::FpiOptions;
    use ascent::junction::fpi_options;
    let plain = common::mission("ch6-m3", &["endo.fpi_acceleration=false"]);
    assert_eq!(fpi_options(&plain.endo), FpiOptions::dissertation());
    let fast = common::mission("ch6-m3", &[]);
    assert_eq!(
        fpi_options(&fast.endo),
        FpiOptions {
            guess_start: true,
            ..FpiOptions::default()
        }
    );
    let chosen = common::mission(
        "ch6-m3",
        &[
            "endo.fpi_acceleration=false",
            "endo.inner_relaxation=full_matrix",
        ],
    );
    assert_eq!(
        fpi_options(&chosen.endo).inner,
        ascent::endo::relax::Relaxation::FullMatrix
    );
    let path = common::mission_path("ch6-m3");
    let err = ascent::mission::load_mission(&path, &["endo.outer_relaxation=full_matrix".into()])
        .expect_err("outer full matrix");
    assert!(err.to_string().contains("endo.outer_relaxation"), "{err}");
}
