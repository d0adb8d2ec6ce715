//! Whether a solution still flies the reference trajectories of its gravity models
//! (`along_path`, docs/model.md Sec. 10).
//!
//! Each arc's model (the burn's forcing and the costate flow of Eq. 4.7 with the gravity
//! gradient along the path) is taken along a reference trajectory, and
//! [`super::plan::newton_with_references`] re-takes it on the solution until it no longer
//! moves: at that fixed point the arcs fly the inverse-square field and their costate is
//! its costate. A warm start whose models were taken along the same path (the cycle before
//! in flight, the arc in progress seen from inside, [`super::gravity::ArcGravity::after`])
//! and that Newton (Eqs. 5.85-5.87) accepts as it is may already sit at that fixed point:
//! then the solution passes through the reference states it was taken from, which
//! [`off_reference`] measures, and re-taking the models would only re-sample the same path.

use super::shooting::Problem;
use nalgebra::DVector;

/// Largest distance, in position and in velocity (solver units), between the trajectory
/// of `z` and the reference states of its arcs' costate flows, at the reference samples
/// inside each arc (the state run from the arc's start to each sample time by
/// [`Problem::states_at`], as the samples themselves were made). None when an arc has no
/// flow or a propagation fails.
pub fn off_reference(problem: &Problem, z: &DVector<f64>) -> Option<f64> {
    let durs = problem.durations(z);
    let mut worst: f64 = 0.0;
    for (k, &d) in durs.iter().enumerate() {
        let flow = problem.arcs[k].gravity().flow()?;
        let (x, p) = problem.arc_start(z, k);
        // The end may sit a rounding error past the last sample time.
        let end = d * (1.0 + 1e-12);
        let (times, refs): (Vec<f64>, Vec<_>) = flow
            .reference()
            .filter(|(ts, _, _)| *ts >= 0.0 && *ts <= end)
            .map(|(ts, r, v)| (ts, (r, v)))
            .unzip();
        let states = problem.states_at(k, &x, &p, &times);
        if states.len() < times.len() {
            return None;
        }
        for (x, (r, v)) in states.iter().zip(refs) {
            let dr = (x.fixed_rows::<3>(0) - r).norm();
            let dv = (x.fixed_rows::<3>(3) - v).norm();
            worst = worst.max(dr).max(dv);
        }
    }
    Some(worst)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vacuum::plan::solve_cold;
    use crate::vacuum::VacuumInput;

    #[test]
    fn a_solution_flies_its_references_and_a_moved_start_does_not() {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/ch6-m1.toml");
        let m = crate::mission::load_mission(&p, &[]).unwrap();
        let crate::mission::Start::State(start) = &m.start else {
            panic!("Mission 1 starts from a given state")
        };
        let plan = solve_cold(&VacuumInput::from_mission(&m), start).unwrap();
        let pb = &plan.setup.problem;
        // Settled models: the solution passes through their reference states.
        let d = off_reference(pb, &plan.z).unwrap();
        assert!(d < 1e-8, "settled: {d:e}");
        // The start moved by 1e-5 (64 m): off by that much at the first sample (t = 0).
        let mut moved = pb.clone();
        moved.x0[0] += 1e-5;
        let d = off_reference(&moved, &plan.z).unwrap();
        assert!(d >= 1e-5 * (1.0 - 1e-6), "moved: {d:e}");
        // Without flows (per-arc linear gravity) there is no reference.
        let mut linear = pb.clone();
        for a in linear.arcs.iter_mut() {
            a.set_omega(1.0);
        }
        assert_eq!(off_reference(&linear, &plan.z), None);
    }
}
