//! Closed-loop flights of Missions 3, 4, 5 at 185.2-485.2 km with the q-limit (issue 5 item
//! 4; the dissertation's Tables 6.13-6.15), first stage re-planned every second, each flown
//! twice: with FD and with FPI as the atmospheric solver (AMS in vacuum either way).
//!
//! Asserted for both solvers, and why:
//! - every cycle converges, the first stage was re-planned by the solver asked for, and the
//!   insertion is within Table 6.12's precision;
//! - tau_1, coast, stage-3 burn and tau_f are pinned to the measured values within 0.01 s (the
//!   tables' resolution) and tau_meco - tau_1 is the tables' 202.74 s; m(tau_f) is pinned
//!   within 0.1 kg. FD (a Jacobian by finite differences) and FPI (the fixed-point iteration)
//!   are different algorithms converging to the same optimality conditions; they agree to
//!   2e-5 kg and 7e-6 s on every row (measured), so rounding differences between platforms,
//!   which perturb each cycle's converged solution less than switching solvers does, sit
//!   well inside both tolerances;
//! - FPI against FD: |dm(tau_f)| < 0.01 kg and every time within 1e-3 s (measured: at most
//!   1.8e-5 kg, 6.2e-6 s). The dissertation's FPI and FD flights differ by -30..+20 kg and
//!   its tau_1 by -0.26..+0.55 s (its Table 6.9 open-loop plans by 0.6 kg): ours reach the same
//!   extremal at every cycle, so the flights coincide;
//! - tau_1 is the q-limited first stage's, 164.2-164.3 s (the tables: 171.8-172.6 s);
//! - the flights agree with the q-limited open-loop plans of README within 6 kg: re-planning
//!   from the flown state costs almost nothing when the truth differs from the plan only in
//!   gravity and the exact atmosphere;
//! - against the dissertation m(tau_f) is 2.5-4.3 % higher (measured against its FD column:
//!   Mission 3 +2.7..+3.1 %, Mission 4 +3.8..+4.2 %, Mission 5 +2.6..+3.0 %; against its FPI
//!   column: Mission 3 +2.8..+3.2 %, Mission 4 +3.8..+4.3 %, Mission 5 +2.6..+3.1 %). Our
//!   q-limited plans end ~100 kg heavier than the unthrottled ones, the dissertation's
//!   closed-loop flights ~850 kg lighter than its open-loop plans; README ("From lift-off")
//!   discusses what we can and cannot explain. The bounds document the gap; they are not
//!   tolerances on a match.
//!
//! One test per row (FD then FPI, ~10 s), so libtest's threads balance the 24 flights over
//! the cores.
//!
//! The pinned rows were re-measured when the vacuum arcs moved to the true field along the
//! path (state and costate, the default; `ascent fly` with FD): against per-arc linear
//! gravity m(tau_f) +4.7..+41.9 kg, coasts 12-31 s shorter, stage-3 burns 0.3-3.0 s shorter,
//! tau_1 within 0.004 s. The bands against the dissertation (documentation of the gap, not a
//! match) moved with them: Mission 4 at 485.2 km is now +4.23 % (FD) and +4.29 % (FPI).
//! Then again with the mean-throttle midpoints and 0.25 s throttle samples of the q-limited
//! plans (together with the true field): m(tau_f) +0.06..+0.07 kg, coasts +0.012..+0.027 s.

mod common;

use ascent::app::fly::fly;
use ascent::output::flight::FlightSummary;

/// One table row: the dissertation's m(tau_f) and our measured flight.
struct Row {
    mission: &'static str,
    altitude_km: f64,
    /// Tables 6.13-6.15, m(tau_f) (kg): FD, FPI.
    diss_fd_kg: f64,
    diss_fpi_kg: f64,
    /// Measured (both solvers): tau_1, coast, stage-3 burn, tau_f (s).
    times_s: [f64; 4],
    /// Measured m(tau_f) (kg).
    mass_kg: f64,
}

/// Tolerance of the pinned times (s) and mass (kg).
const TIME_TOL_S: f64 = 0.01;
const MASS_TOL_KG: f64 = 0.1;
/// FPI against FD.
const AGREE_TIME_S: f64 = 1e-3;
const AGREE_MASS_KG: f64 = 0.01;

fn times(s: &FlightSummary) -> [f64; 4] {
    [
        s.events.tau1_s.unwrap_or(f64::NAN),
        s.coast_s,
        s.stage3_burn_s,
        s.events.final_s,
    ]
}

/// Fly `row` with `solver`; assert what both solvers share; return the summary.
fn fly_row(row: &Row, solver: &str) -> FlightSummary {
    let tag = format!("{} {} km {solver}", row.mission, row.altitude_km);
    let m = common::mission(
        row.mission,
        &[
            &format!("endo.solver={solver}"),
            &format!("target.insertion_altitude_km={}", row.altitude_km),
        ],
    );
    let out = fly(&m).unwrap_or_else(|e| panic!("{tag}: {e}"));
    let s = out.summary;
    assert_eq!(s.cycles.failures, 0, "{tag}: {:?}", s.cycles.failed_cycles);
    let by_solver = out
        .flight
        .cycles
        .iter()
        .filter(|c| c.phase == "stage1")
        .inspect(|c| assert_eq!(c.solver, format!("{solver}+ams"), "{tag}"))
        .count();
    assert!(by_solver > 100, "{tag}: {by_solver} first-stage cycles");
    let e = &s.errors;
    common::assert_table_6_12_precision(e, &tag);
    let t = times(&s);
    // The measured row in the form of the pins (`--nocapture`), so that a change meant to
    // move them can be re-measured from one run.
    eprintln!(
        "{tag} measured: [{:.3}, {:.3}, {:.3}, {:.3}], {:.3}",
        t[0], t[1], t[2], t[3], s.final_mass_kg
    );
    assert!((164.1..164.4).contains(&t[0]), "{tag}: tau_1 {}", t[0]);
    let stage2 = s.events.meco_s.unwrap_or(f64::NAN) - t[0];
    assert!(
        (stage2 - 202.74).abs() < TIME_TOL_S,
        "{tag}: stage 2 {stage2}"
    );
    for (i, name) in ["tau_1", "coast", "burn 3", "tau_f"].iter().enumerate() {
        assert!(
            (t[i] - row.times_s[i]).abs() < TIME_TOL_S,
            "{tag}: {name} {:.4}, pinned {}",
            t[i],
            row.times_s[i]
        );
    }
    let mf = s.final_mass_kg;
    assert!(
        (mf - row.mass_kg).abs() < MASS_TOL_KG,
        "{tag}: m(tau_f) {mf:.3}, pinned {}",
        row.mass_kg
    );
    s
}

fn check(row: &Row) {
    let fd = fly_row(row, "fd");
    let fpi = fly_row(row, "fpi");
    let tag = format!("{} {} km", row.mission, row.altitude_km);
    let dm = fpi.final_mass_kg - fd.final_mass_kg;
    assert!(dm.abs() < AGREE_MASS_KG, "{tag}: FPI - FD m(tau_f) {dm:e}");
    for (a, b) in times(&fpi).iter().zip(times(&fd)) {
        assert!((a - b).abs() < AGREE_TIME_S, "{tag}: FPI {a} FD {b}");
    }
    for (solver, s, diss, band) in [
        ("FD", &fd, row.diss_fd_kg, 0.025..0.044),
        ("FPI", &fpi, row.diss_fpi_kg, 0.025..0.045),
    ] {
        let rel = common::rel(s.final_mass_kg, diss);
        assert!(
            band.contains(&rel),
            "{tag}: {:.2} % from the table's {solver} column",
            rel * 100.0
        );
    }
}

macro_rules! rows {
    ($($test:ident: $m:literal, $alt:literal, $dfd:literal, $dfpi:literal,
       [$t1:literal, $co:literal, $b3:literal, $tf:literal], $mf:literal;)*) => {$(
        #[test]
        fn $test() {
            check(&Row {
                mission: $m,
                altitude_km: $alt,
                diss_fd_kg: $dfd,
                diss_fpi_kg: $dfpi,
                times_s: [$t1, $co, $b3, $tf],
                mass_kg: $mf,
            });
        }
    )*};
}

rows! {
    m3_185_table_6_13: "ch6-m3", 185.2, 39163.60, 39145.00,
        [164.231, 370.130, 128.525, 865.627], 40232.782;
    m3_285_table_6_13: "ch6-m3", 285.2, 38692.19, 38661.76,
        [164.235, 477.095, 161.031, 1005.101], 39785.827;
    m3_385_table_6_13: "ch6-m3", 385.2, 38169.48, 38189.75,
        [164.238, 536.855, 192.871, 1096.705], 39348.019;
    m3_485_table_6_13: "ch6-m3", 485.2, 37738.53, 37723.09,
        [164.242, 574.236, 224.468, 1165.686], 38913.570;
    m4_185_table_6_14: "ch6-m4", 185.2, 39455.65, 39441.82,
        [164.241, 582.367, 76.462, 1025.810], 40948.649;
    m4_285_table_6_14: "ch6-m4", 285.2, 38987.78, 38963.08,
        [164.244, 676.487, 107.132, 1150.604], 40526.928;
    m4_385_table_6_14: "ch6-m4", 385.2, 38532.66, 38509.04,
        [164.247, 721.056, 137.619, 1225.663], 40107.736;
    m4_485_table_6_14: "ch6-m4", 485.2, 38075.95, 38054.12,
        [164.251, 744.916, 168.120, 1280.027], 39688.353;
    m5_185_table_6_15: "ch6-m5", 185.2, 39136.60, 39116.17,
        [164.240, 382.859, 135.292, 885.131], 40139.739;
    m5_285_table_6_15: "ch6-m5", 285.2, 38666.68, 38644.27,
        [164.239, 480.762, 165.776, 1013.518], 39720.581;
    m5_385_table_6_15: "ch6-m5", 385.2, 38202.04, 38181.67,
        [164.241, 537.782, 196.558, 1101.321], 39297.324;
    m5_485_table_6_15: "ch6-m5", 485.2, 37736.83, 37712.82,
        [164.243, 574.038, 227.484, 1168.506], 38872.098;
}
