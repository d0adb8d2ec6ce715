//! Cut-off on a steering condition in the truth simulator (what the closed loop's energy
//! cut-off rests on): the burn ends where the condition rises through zero, located on the
//! dense output, and the mass there follows the rocket equation to that speed.

mod truth_support;

use ascent::truth::{Command, EventKind, Phase, Steering, TruthSettings, TruthState};
use nalgebra::Vector3;
use truth_support::*;

/// Burn along +Y in deep space (r = 1e12 m: gravity 4e-10 m/s^2) until |V| = 2000 m/s.
struct ToSpeed;

impl Steering for ToSpeed {
    fn command(&mut self, _t: f64, _s: &TruthState) -> Command {
        Command {
            body_axis_eci: Vector3::y(),
            throttle: 1.0,
        }
    }
    fn cutoff_value(&mut self, _t: f64, s: &TruthState) -> Option<f64> {
        Some(s.velocity_mps.norm() / 2000.0 - 1.0)
    }
}

#[test]
fn the_burn_stops_exactly_where_the_condition_is_met() {
    let vehicle = generic_vehicle(0.3);
    let seg = vehicle.segments[1].clone();
    let m = model(
        vehicle,
        nominal_truth(),
        TruthSettings {
            axial_limit: false,
            ..Default::default()
        },
    );
    let (t0, m0) = (100.0, 79_168.39);
    let start = TruthState {
        t_s: t0,
        position_m: Vector3::new(1e12, 0.0, 0.0),
        velocity_mps: Vector3::new(0.0, 1000.0, 0.0),
        mass_kg: m0,
        segment: 1,
        segment_propellant_used_kg: 0.0,
    };
    let traj = m
        .fly(
            &start,
            &[Phase::Burn {
                segment: 1,
                cutoff_t_s: Some(t0 + 500.0),
            }],
            &mut ToSpeed,
        )
        .unwrap();
    let kinds: Vec<_> = traj.events.iter().map(|e| e.kind).collect();
    assert_eq!(kinds, vec![EventKind::CutoffCondition { segment: 1 }]);
    let end = &traj.final_state;
    // Located to the event tolerance: |V| = 2000 m/s to rounding (the root finder's
    // bracket is 1e-12 s wide; the acceleration is ~20 m/s^2).
    assert!(
        (end.velocity_mps.norm() - 2000.0).abs() < 1e-9,
        "{}",
        end.velocity_mps.norm()
    );
    // Rocket equation: dV = ve ln(m0/m) with ve = T/mdot, so m = m0 exp(-1000/ve); the
    // time is the propellant over mdot. Tolerance: the integrator's 1e-10 relative.
    let ve = seg.vacuum_thrust_n / seg.mass_flow_kg_s;
    let m1 = m0 * (-1000.0 / ve).exp();
    assert!((end.mass_kg - m1).abs() < 1e-5, "{} vs {m1}", end.mass_kg);
    assert!((end.t_s - (t0 + (m0 - m1) / seg.mass_flow_kg_s)).abs() < 1e-8);
    // The cut-off segment stays current with its unburned propellant.
    assert_eq!(end.segment, 1);
    assert!((end.segment_propellant_used_kg - (m0 - m1)).abs() < 1e-5);
}

#[test]
fn no_condition_no_event() {
    let m = model(
        generic_vehicle(0.3),
        nominal_truth(),
        TruthSettings::default(),
    );
    let start = TruthState {
        t_s: 0.0,
        position_m: Vector3::new(1e12, 0.0, 0.0),
        velocity_mps: Vector3::new(0.0, 1000.0, 0.0),
        mass_kg: 79_168.39,
        segment: 1,
        segment_propellant_used_kg: 0.0,
    };
    let mut law = |_t: f64, _s: &TruthState| Command {
        body_axis_eci: Vector3::y(),
        throttle: 1.0,
    };
    let traj = m
        .fly(
            &start,
            &[Phase::Burn {
                segment: 1,
                cutoff_t_s: Some(10.0),
            }],
            &mut law,
        )
        .unwrap();
    let kinds: Vec<_> = traj.events.iter().map(|e| e.kind).collect();
    assert_eq!(kinds, vec![EventKind::Cutoff { segment: 1 }]);
}
