//! The Earth-orientation chain (`ascent::model::frames`) against ERFA: tests/data/frames_erfa.csv,
//! written by tests/val_frames.py (pyerfa), holds Earth-fixed states at eleven epochs
//! from 1995 to 2049 with ERFA's IAU 1976/1980 EME2000 (all 106 nutation terms) and its
//! IAU 2006/2000A GCRS.

use ascent::model::frames::earth_orientation::{
    earth_fixed_to_inertial, frame_bias, pef_to_j2000, ARCSEC_RAD,
};
use ascent::model::frames::epoch::LiftoffEpoch;
use nalgebra::Vector3;

const OMEGA: f64 = 7.2921159e-5;

fn rows() -> Vec<Vec<String>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/frames_erfa.csv");
    let mut r = csv::Reader::from_path(path).unwrap();
    r.records()
        .map(|x| x.unwrap().iter().map(str::to_string).collect())
        .collect()
}

fn v3(row: &[String], k: usize) -> Vector3<f64> {
    Vector3::new(
        row[k].parse().unwrap(),
        row[k + 1].parse().unwrap(),
        row[k + 2].parse().unwrap(),
    )
}

/// Largest angle (mas) between our states and ERFA's, for positions and velocities.
fn worst(gcrf: bool, col: usize) -> (f64, f64) {
    let (mut wr, mut wv) = (0.0_f64, 0.0_f64);
    for row in rows() {
        let e = LiftoffEpoch::parse(&row[0], row[1].parse().unwrap()).unwrap();
        let mut m = pef_to_j2000(e.time_args(0.0));
        if gcrf {
            m = frame_bias().transpose() * m;
        }
        let (r, v) = earth_fixed_to_inertial(&m, OMEGA, &v3(&row, 2), &v3(&row, 5));
        let (r_ref, v_ref) = (v3(&row, col), v3(&row, col + 3));
        wr = wr.max((r - r_ref).norm() / r_ref.norm() / ARCSEC_RAD * 1e3);
        wv = wv.max((v - v_ref).norm() / v_ref.norm() / ARCSEC_RAD * 1e3);
    }
    (wr, wv)
}

#[test]
fn eme2000_matches_erfa_iau76_80_within_the_series_truncation() {
    let (wr, wv) = worst(false, 8);
    println!("EME2000 vs ERFA IAU 1976/1980: worst {wr:.3} mas (position), {wv:.3} mas (velocity)");
    // The 63-term series against the full 106 terms: within 2 mas over 1970-2050
    // (src/frames/nutation80.rs; 0.67 mas measured here), and GMST and precession are the
    // same formulas.
    assert!(wr < 2.0 && wv < 2.0, "{wr} {wv}");
}

#[test]
fn gcrf_matches_erfa_iau2006_2000a_within_the_fk5_model_difference() {
    let (wr, wv) = worst(true, 14);
    println!("GCRF vs ERFA IAU 2006/2000A: worst {wr:.3} mas (position), {wv:.3} mas (velocity)");
    // The IAU 1976/1980 model's own departure from the IAU 2006/2000A frame (its celestial
    // pole offsets, not applied): ERFA's full FK5 chain with the bias departs by 12-61 mas
    // over these epochs and states (0.4-2 m at 7000 km); ours by 60.6 mas at worst.
    assert!(wr < 70.0 && wv < 70.0, "{wr} {wv}");
}
