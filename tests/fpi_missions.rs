//! FPI against FD on whole ascents from lift-off (Sec. 5.1 junction around each solver).
//! FD and FPI solve the same discrete equations (Eqs. 5.5-5.7) and the junction stops at
//! the same tolerance, so the final masses agree to far better than the 0.01 % asked here
//! (the margin covers the junction tolerance, 1e-9 in x(tau_1)).

mod common;

use ascent::aero::{AeroModel, RationalFit};
use ascent::mission::Mission;
use ascent::run::plan::{plan, PlanOutput};

fn solve(mission: &Mission) -> PlanOutput {
    plan(mission).unwrap_or_else(|e| panic!("{}: {e}", mission.name))
}

/// (FD mass, FPI mass, FPI summary) of `name` with `overrides`, after `edit`.
fn fd_and_fpi(
    name: &str,
    overrides: &[&str],
    edit: impl Fn(&mut Mission),
) -> (f64, f64, PlanOutput) {
    let run = |solver: &str| {
        let s = format!("endo.solver={solver}");
        let mut ov = vec![s.as_str()];
        ov.extend_from_slice(overrides);
        let mut m = common::mission(name, &ov);
        edit(&mut m);
        solve(&m)
    };
    let fd = run("fd");
    let fpi = run("fpi");
    (fd.summary.final_mass_kg, fpi.summary.final_mass_kg, fpi)
}

fn zero(fit: &mut RationalFit) {
    fit.num.iter_mut().for_each(|c| *c = 0.0);
}

/// ch6-m4 (no q-limit) in the plane without Earth rotation and with C_A even and C_N odd in
/// alpha (C_A1 = C_N0 = C_N2 = 0): the optimal body axis is then continuous in x and p and
/// the lift-off yaw mode is absent (see `ch6_m4_fpi_from_liftoff_matches_fd`). FPI from the
/// lift-off guess converges and matches FD.
#[test]
fn regress_ch6_m4_planar_symmetric_aero_fpi_matches_fd() {
    let (fd, fpi, out) = fd_and_fpi(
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
    let endo = &out.summary.solvers[0];
    println!(
        "planar symmetric ch6-m4: FD {fd:.3} kg, FPI {fpi:.3} kg ({:e}); FPI {} outer iterations in all, {:.0} ms",
        common::rel(fpi, fd),
        endo.iterations,
        endo.wall_ms
    );
    assert_eq!(endo.name, "fpi");
    assert!(
        common::rel(fpi, fd).abs() < 1e-4,
        "FD {fd} kg, FPI {fpi} kg"
    );
    // Measured 110 outer iterations over the junction iterations with Anderson depth 6;
    // the plain Eq. 5.14 with Eq. 5.36 takes more than 650, which would show here.
    assert!(
        endo.iterations <= 150,
        "{} outer iterations",
        endo.iterations
    );
}

/// The flight-model ch6-m4 from the default cold start (heads-up frame, smooth planner
/// atmosphere, 10 s vertical rise): FD 40835.543 kg, and FPI the same to 1e-4.
#[test]
fn ch6_m4_fpi_from_liftoff_matches_fd() {
    let (fd, fpi, _) = fd_and_fpi("ch6-m4", &["endo.q_limit=false"], |_| {});
    assert!((fd - 40835.543).abs() < 0.01, "FD {fd} kg");
    assert!(
        common::rel(fpi, fd).abs() < 1e-4,
        "FD {fd} kg, FPI {fpi} kg"
    );
}
