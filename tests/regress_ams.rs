//! Regression of the vacuum solver (AMS) against the dissertation's Tables 6.2-6.5 and the
//! independent optima of docs/reference-optima.md (direct collocation, true gravity, the
//! same model). Tolerances are argued next to each assertion.

mod common;
use common::{plan_at, rel};

/// (perigee altitude km, reference coast s, reference stage-3 burn s, reference m(tau_f) kg,
/// dissertation AMS m(tau_f) kg), Mission 1 (Table 6.2).
const M1: [(f64, f64, f64, f64, f64); 5] = [
    (152.383325, 236.8, 151.73, 38913.7, 38912.080),
    (251.883325, 374.2, 186.07, 38441.5, 38458.468),
    (351.383325, 446.6, 219.57, 37980.9, 38024.729),
    (450.883325, 490.5, 253.14, 37519.3, 37149.705),
    (550.383325, 517.9, 287.12, 37052.1, 36695.225),
];

/// Mission 2 (Table 6.3), same columns.
const M2: [(f64, f64, f64, f64, f64); 4] = [
    (185.2, 312.2, 162.31, 38768.2, 38786.471),
    (285.2, 408.4, 194.25, 38329.0, 38339.895),
    (385.2, 466.1, 227.07, 37877.8, 37905.101),
    (485.2, 502.4, 260.51, 37417.9, 37465.595),
];

fn check_rows(name: &str, rows: &[(f64, f64, f64, f64, f64)]) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    for &(alt, coast_ref, burn_ref, m_ref, m_diss) in rows {
        let p = plan_at(name, alt, &[]);
        let s = &p.summary;
        assert!(s.converged);
        // Final mass: the issue asks for 0.3 % of the optima; the default model (the true
        // field along the path, state and costate: docs/model.md Sec. 10) lands within
        // 0.05 kg (the optima are given to 0.1 kg; per-arc linear gravity was +0.002 to
        // +0.008 % above them), so 1e-5 (0.4 kg) is asserted.
        let dm = rel(s.final_mass_kg, m_ref);
        assert!(
            dm.abs() < 1e-5,
            "{name} {alt} km: m = {:.2} vs optimum {m_ref} ({:+.4} %)",
            s.final_mass_kg,
            dm * 100.0
        );
        // Stage-3 burn: 0.03 s is 0.4 kg of stage-3 propellant (13.75 kg/s), the bound of
        // the mass (measured within 0.005 s of the optimum's).
        assert!(
            (s.stage3_burn_s - burn_ref).abs() < 0.03,
            "{name} {alt} km: burn {:.2} vs {burn_ref}",
            s.stage3_burn_s
        );
        // Coast: the final mass is flat in the coast time near the optimum
        // (docs/reference-optima.md), so the coast is the least determined number; measured
        // within 0.06 s of the optimum's (per-arc linear gravity: +4.0 to +5.2 s). 0.5 s is
        // asserted.
        assert!(
            (s.coast_s - coast_ref).abs() < 0.5,
            "{name} {alt} km: coast {:.2} vs {coast_ref}",
            s.coast_s
        );
        // Dissertation's own AMS masses: the optima match them within 0.13 % except the
        // two highest Mission 1 rows, whose stage-3 burns break the dissertation's own trend
        // (216 s -> 280 s); there both the optimum and this plan are ~1 % above it.
        let dd = rel(s.final_mass_kg, m_diss);
        let trend_break = name == "ch6-m1" && alt > 400.0;
        if !trend_break {
            assert!(
                dd.abs() < 1.5e-3,
                "{name} {alt} km: vs dissertation {:+.3} %",
                dd * 100.0
            );
        } else {
            assert!(
                dd > 0.009 && dd < 0.011,
                "{name} {alt} km: vs dissertation {:+.3} %",
                dd * 100.0
            );
        }
        // Truth check: the plan flown open loop under inverse-square gravity. Same burn
        // times, so the same mass (1 kg: depletion located to 1e-12 s, cut-off at tau_f);
        // the insertion lands on the orbit: measured within 0.2 m and 0.4 mm/s (per-arc
        // linear gravity: 0.7-2.2 km low and 0.5-1.6 m/s fast). The 50 m / 0.05 m/s of
        // issue 14 are asserted (tests/truth_check_accuracy.rs pins 1 m / 1 mm/s).
        let t = s.truth_check.as_ref().expect("plan runs the truth check");
        assert!(
            (t.final_mass_kg - s.final_mass_kg).abs() < 1.0,
            "{name} {alt}: truth mass {}",
            t.final_mass_kg
        );
        assert!(
            t.errors.dr_m.expect("four/five target").abs() < 50.0
                && t.errors.dv_mps.expect("four/five target").abs() < 0.05,
            "{name} {alt}: truth {:?}",
            t.errors
        );
        assert!(
            t.errors.dgamma_deg.expect("four/five target").abs() < 2e-3
                && t.errors.di_deg.abs() < 2e-3,
            "{name} {alt}: truth {:?}",
            t.errors
        );
        out.push((s.coast_s, s.stage3_burn_s, s.final_mass_kg));
    }
    out
}

fn check_trends(rows: &[(f64, f64, f64)]) {
    for w in rows.windows(2) {
        assert!(w[1].0 > w[0].0, "coast grows with altitude: {rows:?}");
        assert!(
            w[1].1 > w[0].1,
            "stage-3 burn grows with altitude: {rows:?}"
        );
        assert!(w[1].2 < w[0].2, "final mass falls with altitude: {rows:?}");
    }
}

#[test]
fn regress_table_6_2_mission_1() {
    check_trends(&check_rows("ch6-m1", &M1));
}

#[test]
fn regress_table_6_3_mission_2() {
    check_trends(&check_rows("ch6-m2", &M2));
}

/// Tables 6.4-6.5: burn-burn (no coast) against burn-coast-burn.
///
/// The coast saves propellant at every altitude, as the dissertation finds. Its burn-burn
/// masses ("classic vacuum guidance", a different code) are not reproduced: this solver's
/// burn-burn optimum lies 0.5 % (lowest) to 2.6 % (highest) below them, and the truth check
/// shows these plans reach the orbit under inverse-square gravity (see README, "Tables 6.4
/// and 6.5"). The assertion pins this solver's own values (0.05 %) and the sign and rough
/// size of the saving. Re-measured with the true field along the path (state and costate,
/// the default): 16.7-117.7 kg below the per-arc linear-gravity values, whose long
/// low-thrust stage-3 burns were the most optimistic.
#[test]
fn regress_tables_6_4_and_6_5_coast_saves_propellant() {
    let cases: [(&str, f64, f64); 8] = [
        ("ch6-m1", 152.383325, 38636.6),
        ("ch6-m1", 251.883325, 37424.0),
        ("ch6-m1", 351.383325, 36359.0),
        ("ch6-m1", 450.883325, 35449.6),
        ("ch6-m2", 185.2, 38145.0),
        ("ch6-m2", 285.2, 37030.4),
        ("ch6-m2", 385.2, 36045.6),
        ("ch6-m2", 485.2, 35188.5),
    ];
    let mut last_saving = 0.0;
    for (i, &(name, alt, m_bb)) in cases.iter().enumerate() {
        let with = plan_at(name, alt, &[]).summary.final_mass_kg;
        let without = plan_at(name, alt, &["vacuum.coast=false"]).summary;
        assert_eq!(without.coast_s, 0.0);
        assert!(
            rel(without.final_mass_kg, m_bb).abs() < 5e-4,
            "{name} {alt}: burn-burn {:.1}",
            without.final_mass_kg
        );
        let saving = with - without.final_mass_kg;
        assert!(
            saving > 200.0,
            "{name} {alt} km: coast saves {saving:.1} kg"
        );
        if i % 4 != 0 {
            assert!(saving > last_saving, "saving grows with altitude");
        }
        last_saving = saving;
    }
}
