//! Regression of the open-loop lift-off plans against Tables 6.9-6.11 (Missions 3, 4, 5 at
//! 185.2-485.2 km; FD, q-limit off, so tau_1 is the full-throttle 156.39 s as in the
//! tables).
//!
//! What is asserted and why:
//! - tau_1 and tau_meco - tau_1 follow from the masses and flows alone: 0.01 s.
//! - m(tau_f) is pinned to this model's own measured values (0.5 kg: the junction and
//!   Newton tolerances move it by < 0.05 kg), so a change in the physics shows. (Re-measured
//!   when the vacuum arcs moved to the true field along the path, state and costate: against
//!   per-arc linear gravity Mission 3 +1.3..+16.0 kg, Mission 4 +6.4..+32.0 kg, Mission 5
//!   +2.3..+16.1 kg, growing with altitude, coasts 16-27 s shorter; and when the vacuum
//!   arcs moved to the flown junction state, `endo.junction_state = "flown"`: -0.09..-0.16
//!   kg against the grid's x(tau_1).)
//! - Against the dissertation: m(tau_f) lies 0.2-1.5 % above its FD column (measured:
//!   Mission 3 +0.31..+0.50 %, Mission 4 +1.32..+1.52 %, Mission 5 +0.18..+0.45 %). The
//!   model is the project's (docs/model.md), not the dissertation's (its aerodynamic-frame
//!   convention, its launch-site state and any vertical rise are not given; ours has a 10 s
//!   rise and the heads-up frame), and docs/reference-optima.md has no lift-off rows to
//!   arbitrate, so the gap is reported, not tuned away. Asserted: within 1.6 %, and the
//!   ordering and the altitude trend of the tables hold: m(tau_f) falls with altitude by
//!   415-460 kg per 100 km (measured 420-450 kg; tables: 439-467 kg, so our gap to the
//!   tables grows slowly with altitude), Mission 5 (node fixed) below Mission 3, Mission 4
//!   (i = 28.5 deg) above both, and the coast and stage-3 burn grow with altitude.

mod common;
use ascent::app::plan::plan;

/// (mission, altitude km, dissertation FD m(tau_f) kg, this model's m(tau_f) kg).
const ROWS: [(&str, f64, f64, f64); 12] = [
    ("ch6-m3", 185.2, 40006.91, 40132.417),
    ("ch6-m3", 285.2, 39539.75, 39682.662),
    ("ch6-m3", 385.2, 39078.03, 39242.850),
    ("ch6-m3", 485.2, 38612.95, 38806.844),
    ("ch6-m4", 185.2, 40311.64, 40841.812),
    ("ch6-m4", 285.2, 39868.57, 40416.729),
    ("ch6-m4", 385.2, 39429.54, 39995.233),
    ("ch6-m4", 485.2, 38981.87, 39574.081),
    ("ch6-m5", 185.2, 39962.35, 40035.050),
    ("ch6-m5", 285.2, 39506.75, 39614.783),
    ("ch6-m5", 385.2, 39052.40, 39190.306),
    ("ch6-m5", 485.2, 38592.15, 38763.977),
];

#[test]
fn open_loop_fd_plans_match_tables_6_9_to_6_11() {
    let mut got = Vec::new();
    for (name, alt, diss, ours) in ROWS {
        let m = common::mission(
            name,
            &[
                "endo.solver=fd",
                "endo.q_limit=false",
                &format!("target.insertion_altitude_km={alt}"),
            ],
        );
        let out = plan(&m).unwrap_or_else(|e| panic!("{name} {alt} km: {e}"));
        let s = &out.summary;
        let tau1 = s.events.tau1_s.unwrap();
        let meco = s.events.meco_s.unwrap();
        assert!((tau1 - 156.39).abs() < 0.01, "{name} {alt}: tau1 {tau1}");
        assert!(
            (meco - tau1 - 202.74).abs() < 0.01,
            "{name} {alt}: {}",
            meco - tau1
        );
        let mf = s.final_mass_kg;
        assert!(
            (mf - ours).abs() < 0.5,
            "{name} {alt} km: m(tau_f) {mf:.3} kg, pinned {ours}"
        );
        let rel = mf / diss - 1.0;
        assert!(
            rel > 0.0 && rel < 0.016,
            "{name} {alt} km: {:.3} % from Table 6.9-6.11",
            rel * 100.0
        );
        got.push((name, alt, mf, s.coast_s, s.stage3_burn_s));
    }
    for w in got.windows(2).filter(|w| w[0].0 == w[1].0) {
        let drop = w[0].2 - w[1].2;
        assert!(
            (415.0..460.0).contains(&drop),
            "{:?} -> {:?}: {drop} kg per 100 km",
            w[0],
            w[1]
        );
        assert!(
            w[1].3 > w[0].3 && w[1].4 > w[0].4,
            "coast and burn grow: {w:?}"
        );
    }
    for k in 0..4 {
        let (m3, m4, m5) = (got[k].2, got[4 + k].2, got[8 + k].2);
        assert!(m5 < m3 && m3 < m4, "ordering at row {k}: {m3} {m4} {m5}");
    }
}
