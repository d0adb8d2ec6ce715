//! General targets (any subset of the orbital elements, transversality in multiplier form,
//! Eqs. 4.13-4.14) and general arc sequences of the vacuum solver.

mod common;
use ascent::app::plan::plan;
use common::mission;

fn elements_plan(extra: &[&str]) -> ascent::output::summary::Summary {
    let mut ov = vec!["target.kind=elements"];
    ov.extend_from_slice(extra);
    plan(&mission("ch6-m1", &ov)).expect("converges").summary
}

#[test]
fn elements_a_e_i_fpa_is_the_four_constraint_problem() {
    // {a, e, i, flight-path angle 0} at the perigee branch is Eqs. 4.21-4.24: the same
    // optimum, so the masses agree to the Newton tolerance (1e-6 kg).
    let four = plan(&mission("ch6-m1", &[])).unwrap().summary;
    let el = elements_plan(&[r#"target.elements=["a","e","i","fpa"]"#]);
    assert!(
        (el.final_mass_kg - four.final_mass_kg).abs() < 1e-6,
        "{} vs {}",
        el.final_mass_kg,
        four.final_mass_kg
    );
    assert!((el.coast_s - four.coast_s).abs() < 1e-6);
}

#[test]
fn freeing_the_insertion_point_cannot_cost_propellant() {
    // Dropping fpa = 0 enlarges the feasible set: the optimum is at least as heavy.
    let four = plan(&mission("ch6-m1", &[])).unwrap().summary;
    let el = elements_plan(&[r#"target.elements=["a","e","i"]"#]);
    assert!(el.final_mass_kg >= four.final_mass_kg - 1e-6);
    assert!((el.insertion.semi_major_axis_km - four.insertion.semi_major_axis_km).abs() < 1e-6);
    assert!((el.insertion.eccentricity - 0.005).abs() < 1e-9);
    assert!((el.insertion.inclination_deg - 51.6).abs() < 1e-9);
}

#[test]
fn node_and_argument_of_perigee_are_met() {
    let s = elements_plan(&[
        r#"target.elements=["a","e","i","raan","argp"]"#,
        "target.raan_deg=-104.88",
        "target.arg_perigee_deg=80",
    ]);
    assert!(
        (s.insertion.raan_deg + 104.88).abs() < 1e-8,
        "raan {}",
        s.insertion.raan_deg
    );
    assert!(
        (s.insertion.arg_perigee_deg - 80.0).abs() < 1e-8,
        "argp {}",
        s.insertion.arg_perigee_deg
    );
    assert!((s.insertion.eccentricity - 0.005).abs() < 1e-9);
    // Fixing the node at -104 deg costs propellant against the free node.
    let fixed = elements_plan(&[
        r#"target.elements=["a","e","i","raan"]"#,
        "target.raan_deg=-104",
    ]);
    let free = elements_plan(&[r#"target.elements=["a","e","i"]"#]);
    assert!(fixed.final_mass_kg < free.final_mass_kg);
    assert!((fixed.insertion.raan_deg + 104.0).abs() < 1e-8);
}

#[test]
fn bad_element_lists_are_input_errors() {
    let path = common::mission_path("ch6-m1");
    let bad = [
        vec!["target.kind=elements".to_string()],
        vec![
            "target.kind=elements".into(),
            r#"target.elements=["a","a"]"#.into(),
        ],
        vec![
            "target.kind=elements".into(),
            r#"target.elements=["raan"]"#.into(),
        ],
        vec![
            "target.kind=elements".into(),
            r#"target.elements=["argp"]"#.into(),
        ],
        vec![r#"target.elements=["a"]"#.into()],
    ];
    for ov in bad {
        let e = ascent::mission::load_mission(&path, &ov).expect_err("rejected");
        assert!(e.field.starts_with("target."), "{ov:?}: {e}");
    }
}

use ascent::vacuum::shooting::{Arc, Duration, Problem};
use ascent::vacuum::{guess, newton};

/// Solve a problem from the guess ladder; (z, final mass).
fn solve(pb: &Problem) -> (nalgebra::DVector<f64>, f64) {
    for th in guess::ELEVATION_LADDER_DEG {
        if let Some(z0) = guess::guess(pb, th.to_radians()) {
            let (z, r) = newton::solve(pb, z0, 1e-10, 60);
            if r.converged() {
                let d = pb.durations(&z);
                let Arc::Burn { thrust, .. } = pb.arcs.last().unwrap() else {
                    unreachable!()
                };
                return (z.clone(), thrust.mass(*d.last().unwrap()));
            }
        }
    }
    panic!("no guess converged");
}

/// One reference radius for every arc, so that splitting an arc changes nothing.
fn single_radius_setup() -> ascent::vacuum::plan::VacuumSetup {
    let m = mission("ch6-m1", &[r#"vacuum.gravity_reference="mean""#]);
    let start = ascent::app::plan::vacuum_start(&m).unwrap();
    ascent::vacuum::plan::setup(&ascent::vacuum::VacuumInput::from_mission(&m), &start, true)
        .unwrap()
}

#[test]
fn burn_burn_coast_burn_equals_burn_coast_burn_with_the_first_burn_split() {
    // The split changes the Milne grid of the first burn (Eq. 5.71); with 32 panels the
    // quadrature difference is far below the 1e-6 kg asserted (with 4 panels it is 3e-4 kg).
    let mut base = single_radius_setup().problem;
    base.rule = ascent::vacuum::quadrature::Milne::new(32);
    let (z, m_bcb) = solve(&base);
    let mut split = base.clone();
    let Arc::Burn {
        thrust,
        duration: Duration::Fixed(t),
        gravity,
    } = base.arcs[0].clone()
    else {
        panic!()
    };
    let second = ascent::vacuum::thrust::BurnThrust {
        mass0_kg: thrust.mass(0.4 * t),
        ..thrust
    };
    split.arcs[0] = Arc::Burn {
        thrust,
        duration: Duration::Fixed(0.4 * t),
        gravity: gravity.clone(),
    };
    split.arcs.insert(
        1,
        Arc::Burn {
            thrust: second,
            duration: Duration::Fixed(0.6 * t),
            gravity,
        },
    );
    assert_eq!(split.n_unknowns(), 44);
    let (zs, m_split) = solve(&split);
    // Same optimum: the mass (to 1e-6 kg) and the coast (to 1e-8 time units).
    assert!((m_split - m_bcb).abs() < 1e-6, "{m_split} vs {m_bcb}");
    assert!((split.durations(&zs)[2] - base.durations(&z)[1]).abs() < 1e-8);
}

#[test]
fn a_single_free_burn_from_the_optimal_ignition_state_is_the_optimal_tail() {
    // Principle of optimality: from the burn-coast-burn solution's ignition state, the
    // single-burn optimum is its last burn (the free-final-time conditions are the same).
    let base = single_radius_setup().problem;
    let (z, m_bcb) = solve(&base);
    let (x_oms, _) = base.arc_start(&z, 2);
    let tail = Problem {
        x0: x_oms,
        arcs: vec![base.arcs[2].clone()],
        ..base.clone()
    };
    assert_eq!(tail.n_unknowns(), 7);
    let (zt, m_tail) = solve(&tail);
    assert!((m_tail - m_bcb).abs() < 1e-6, "{m_tail} vs {m_bcb}");
    assert!((tail.durations(&zt)[0] - base.durations(&z)[2]).abs() < 1e-8);
}
