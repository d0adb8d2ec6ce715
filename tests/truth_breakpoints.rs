//! Steering breakpoints ([`TruthModel::with_breakpoints`]): flying a linearly interpolated
//! steering table with its knots as breakpoints gives the same trajectory (to the
//! integration tolerance) with far fewer rejected Dormand-Prince steps.

mod common;

use ascent::truth::{start_state, Command, Phase, SteeringTable, TruthModel, TruthSettings};
use nalgebra::Vector3;

#[test]
fn breakpoints_keep_the_trajectory_and_cut_rejected_steps() {
    let m = common::mission("ch6-m3", &[]);
    let start = start_state(&m);
    let up = start.position_m.normalize();
    let east = Vector3::z().cross(&up).normalize();
    // A pitch program with a kink every 1.7 s (the spacing of a 100-interval plan).
    let knots: Vec<f64> = (0..=100).map(|k| 1.7 * k as f64).collect();
    let rows: Vec<(f64, Vector3<f64>, f64)> = knots
        .iter()
        .map(|&t| {
            let theta = 1.1 * (t / 170.0).powf(0.8);
            (t, up * theta.cos() + east * theta.sin(), 1.0)
        })
        .collect();
    let table = SteeringTable::new(&rows).unwrap();
    let phases: Vec<Phase> = (0..m.vehicle.first_vacuum_segment())
        .map(|segment| Phase::Burn {
            segment,
            cutoff_t_s: None,
        })
        .collect();
    let plain = TruthModel::from_mission(&m, TruthSettings::default()).unwrap();
    let kinked = plain.clone().with_breakpoints(knots.clone());
    let fly = |model: &TruthModel| {
        let mut steer = |t: f64, _s: &ascent::truth::TruthState| Command {
            throttle: 1.0,
            ..table.at(t)
        };
        model.fly(&start, &phases, &mut steer).unwrap()
    };
    let (a, b) = (fly(&plain), fly(&kinked));
    let (ea, eb) = (&a.final_state, &b.final_state);
    // Both at rel_tol 1e-10: measured 2e-10 (r), 3e-9 (V), 0 (m) relative; 196 rejected
    // steps of 641 without the breakpoints, 38 of 455 with them.
    let dr = (ea.position_m - eb.position_m).norm() / ea.position_m.norm();
    let dv = (ea.velocity_mps - eb.velocity_mps).norm() / ea.velocity_mps.norm();
    let dm = (ea.mass_kg - eb.mass_kg).abs() / ea.mass_kg;
    assert!(dr < 1e-8 && dv < 1e-8 && dm < 1e-8, "{dr:e} {dv:e} {dm:e}");
    assert!((ea.t_s - eb.t_s).abs() < 1e-6, "{} {}", ea.t_s, eb.t_s);
    let (sa, sb) = (&a.stats, &b.stats);
    eprintln!("dr {dr:e} dv {dv:e} dm {dm:e}; without {sa:?}, with {sb:?}");
    assert!(
        4 * sb.rejected < sa.rejected && sb.evaluations < sa.evaluations,
        "without breakpoints {sa:?}, with {sb:?}"
    );
}
