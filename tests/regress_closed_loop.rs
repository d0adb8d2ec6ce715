//! Closed-loop flights of Missions 3, 4, 5 at 185.2-485.2 km with the q-limit (issue 5 item
//! 4; the dissertation's Tables 6.13-6.15), FD, first stage re-planned every second.
//!
//! Asserted, and why:
//! - every cycle converges and the insertion is within Table 6.12's precision;
//! - tau_1 is the q-limited first stage's, 164.2-164.3 s (the tables: 171.8-172.6 s);
//! - m(tau_f) is pinned to the measured value (1 kg; the flights agree with the q-limited
//!   open-loop plans of README within 6 kg: re-planning from the flown state costs almost
//!   nothing when the truth differs from the plan only in gravity and the exact atmosphere);
//! - against the dissertation's FD column m(tau_f) is 2.5-4.2 % higher (measured: Mission 3
//!   +2.7..+3.0 %, Mission 4 +3.8..+4.1 %, Mission 5 +2.6..+2.9 %). Our q-limited plans end
//!   ~100 kg heavier than the unthrottled ones, the dissertation's closed-loop flights ~850 kg
//!   lighter than its open-loop plans; README ("From lift-off") discusses what we can and
//!   cannot explain. The bound documents the gap; it is not a tolerance on a match.

mod common;

use ascent::run::fly::fly;

/// (altitude km, Table 6.13-6.15 FD m(tau_f), measured m(tau_f)).
type Row = (f64, f64, f64);

fn check(name: &str, rows: &[Row]) {
    for &(alt, diss, ours) in rows {
        let m = common::mission(
            name,
            &[
                "endo.solver=fd",
                &format!("target.insertion_altitude_km={alt}"),
            ],
        );
        let out = fly(&m).unwrap_or_else(|e| panic!("{name} {alt} km: {e}"));
        let s = &out.summary;
        let e = &s.errors;
        assert_eq!(s.cycles.failures, 0, "{name} {alt}");
        assert!(
            e.delta_r_m.abs() < 10.0
                && e.delta_v_mps.abs() < 0.5
                && e.delta_gamma_deg.abs() < 0.01
                && e.delta_i_deg.abs() < 1e-3
                && e.delta_e.abs() < 1e-4,
            "{name} {alt}: {e:?}"
        );
        let tau1 = s.events.tau1_s.unwrap();
        assert!((164.1..164.4).contains(&tau1), "{name} {alt}: tau_1 {tau1}");
        let mf = s.final_mass_kg;
        assert!(
            (mf - ours).abs() < 1.0,
            "{name} {alt}: m(tau_f) {mf:.2}, pinned {ours}"
        );
        let rel = mf / diss - 1.0;
        assert!(
            (0.025..0.042).contains(&rel),
            "{name} {alt}: {:.2} % from the table",
            rel * 100.0
        );
    }
}

#[test]
fn mission_3_closed_loop_table_6_13() {
    check(
        "ch6-m3",
        &[
            (185.2, 39163.60, 40227.97),
            (285.2, 38692.19, 39775.57),
            (385.2, 38169.48, 39330.87),
            (485.2, 37738.53, 38888.25),
        ],
    );
}

#[test]
fn mission_4_closed_loop_table_6_14() {
    check(
        "ch6-m4",
        &[
            (185.2, 39455.65, 40938.78),
            (285.2, 38987.78, 40507.37),
            (385.2, 38532.66, 40077.41),
            (485.2, 38075.95, 39646.42),
        ],
    );
}

#[test]
fn mission_5_closed_loop_table_6_15() {
    check(
        "ch6-m5",
        &[
            (185.2, 39136.60, 40134.35),
            (285.2, 38666.68, 39709.90),
            (385.2, 38202.04, 39279.98),
            (485.2, 37736.83, 38846.78),
        ],
    );
}
