//! FD and FPI agree on the open-loop lift-off plans of Tables 6.9-6.11 (the dissertation's
//! FD/FPI pairs agree within 0.01 % in final mass): Missions 3, 4, 5 at 185.2 and 485.2 km,
//! q-limit off, both from the default cold start. Measured: equal to 0.001 kg on all six.
//! And a closed-loop flight with FPI (Mission 7) reaches Table 6.12's precision.

mod common;

use ascent::app::fly::fly;
use ascent::app::plan::plan;

fn final_mass(name: &str, alt: f64, solver: &str) -> (f64, f64, f64) {
    let m = common::mission(
        name,
        &[
            &format!("endo.solver={solver}"),
            "endo.q_limit=false",
            &format!("target.insertion_altitude_km={alt}"),
        ],
    );
    let s = plan(&m)
        .unwrap_or_else(|e| panic!("{name} {alt} {solver}: {e}"))
        .summary;
    (s.final_mass_kg, s.coast_s, s.stage3_burn_s)
}

#[test]
fn fd_and_fpi_agree_on_tables_6_9_to_6_11() {
    for name in ["ch6-m3", "ch6-m4", "ch6-m5"] {
        for alt in [185.2, 485.2] {
            let (fd, fpi) = (final_mass(name, alt, "fd"), final_mass(name, alt, "fpi"));
            assert!(
                (fd.0 - fpi.0).abs() / fd.0 < 1e-4,
                "{name} {alt}: FD {fd:?}, FPI {fpi:?}"
            );
            assert!(
                (fd.1 - fpi.1).abs() < 0.1 && (fd.2 - fpi.2).abs() < 0.1,
                "{name} {alt}"
            );
        }
    }
}

#[test]
fn mission_7_closed_loop_fpi_reaches_its_orbit() {
    let m = common::mission("ch6-m7", &["endo.solver=fpi"]);
    let out = fly(&m).unwrap_or_else(|e| panic!("{e}"));
    let e = &out.summary.errors;
    common::assert_table_6_12_precision(e, "ch6-m7 FPI");
    assert!(out.flight.cycles.iter().any(|c| c.solver == "fpi+ams"));
    assert_eq!(out.summary.cycles.failures, 0);
}
