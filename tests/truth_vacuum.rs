//! Truth simulator, vacuum burns: the rocket equation, exact burnout, staging, cut-off,
//! throttle and the axial-acceleration limit.

mod truth_support;

use ascent::model::units::G_STD_MPS2;
use ascent::truth::{Command, EventKind, Phase, SteeringTable, TruthSettings, TruthState};
use nalgebra::Vector3;
use truth_support::*;

/// Far from the planet (r = 1e12 m) gravity is 4e-10 m/s^2: over 200 s it changes V by
/// 8e-8 m/s and r by 8e-6 m, below every tolerance used here. The atmosphere there is
/// vacuum and the segments are non-atmospheric anyway.
fn deep_space(t_s: f64, mass_kg: f64, segment: usize) -> TruthState {
    TruthState {
        t_s,
        position_m: Vector3::new(1e12, 0.0, 0.0),
        velocity_mps: Vector3::new(0.0, 1000.0, 0.0),
        mass_kg,
        segment,
        segment_propellant_used_kg: 0.0,
    }
}

fn fixed(axis: Vector3<f64>, throttle: f64) -> impl FnMut(f64, &TruthState) -> Command {
    move |_t, _s| Command {
        body_axis_eci: axis,
        throttle,
    }
}

/// Stage 2 of Table 6.1 burned to depletion along a fixed inertial axis: Delta-V is
/// ve ln(m0/m1) along the axis and the displacement ve/mdot (m0 - m - m ln(m0/m)) on top
/// of the coasting motion (ve = T/mdot). Burnout at propellant/mdot to 1e-9 s.
#[test]
fn rocket_equation_and_exact_burnout() {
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
    let (t0, m0) = (156.39, 79_168.39);
    let start = deep_space(t0, m0, 1);
    let axis = Vector3::new(0.0, 3.0, 4.0); // not normalised on purpose
    let traj = m
        .fly(
            &start,
            &[Phase::Burn {
                segment: 1,
                cutoff_t_s: None,
            }],
            &mut fixed(axis, 1.0),
        )
        .unwrap();

    let t_burn = seg.propellant_kg / seg.mass_flow_kg_s;
    let burnout = traj
        .events
        .iter()
        .find(|e| matches!(e.kind, EventKind::Burnout { segment: 1 }))
        .unwrap();
    assert!(
        (burnout.t_s - (t0 + t_burn)).abs() < 1e-9,
        "burnout at {} vs {}",
        burnout.t_s,
        t0 + t_burn
    );

    let end = &traj.final_state;
    let m1 = m0 - seg.propellant_kg;
    assert!(
        (end.mass_kg - m1).abs() < 1e-7,
        "final mass {} vs {m1}",
        end.mass_kg
    );
    assert_eq!(end.segment, 2, "the spent segment is left behind");
    let ve = seg.vacuum_thrust_n / seg.mass_flow_kg_s;
    let u = axis.normalize();
    let dv = end.velocity_mps - start.velocity_mps;
    let dv_exact = ve * (m0 / m1).ln();
    assert!(
        (dv - u * dv_exact).norm() < 1e-6,
        "Delta-V {:?} vs {dv_exact} along {u:?}",
        dv
    );
    let dr = end.position_m - start.position_m - start.velocity_mps * t_burn;
    let dr_exact = ve / seg.mass_flow_kg_s * (m0 - m1 - m1 * (m0 / m1).ln());
    // Positions near 1e12 m carry 1.2e-4 m of rounding (one ulp).
    assert!(
        (dr - u * dr_exact).norm() < 1e-3,
        "displacement {:?} vs {dr_exact}",
        dr
    );
    // Samples: phase start, every whole second (157 ... 364), burnout.
    assert_eq!(traj.samples.first().unwrap().t_s, t0);
    assert_eq!(traj.samples.last().unwrap().t_s, burnout.t_s);
    assert!(traj.samples.iter().any(|s| s.t_s == 300.0));
    let s300 = traj.samples.iter().find(|s| s.t_s == 300.0).unwrap();
    assert!((s300.mass_kg - (m0 - seg.mass_flow_kg_s * (300.0 - t0))).abs() < 1e-7);
    assert!((s300.axial_accel_g - seg.vacuum_thrust_n / s300.mass_kg / G_STD_MPS2).abs() < 1e-12);
    assert_eq!((s300.throttle, s300.segment), (1.0, Some(1)));
    assert!(s300.q_pa < 1e-20, "no air at 1e12 m: q = {}", s300.q_pa);
}

/// Off-nominal scales: thrust x 1.02 and mass flow x 0.97 change the burn time to
/// propellant/(0.97 mdot) and the exhaust speed to 1.02/0.97 ve.
#[test]
fn off_nominal_thrust_and_flow() {
    let vehicle = generic_vehicle(0.3);
    let seg = vehicle.segments[1].clone();
    let truth = ascent::mission::TruthOptions {
        thrust_scale: 1.02,
        mass_flow_scale: 0.97,
        ..nominal_truth()
    };
    let m = model(
        vehicle,
        truth,
        TruthSettings {
            axial_limit: false,
            ..Default::default()
        },
    );
    let start = deep_space(0.0, 79_168.39, 1);
    let traj = m
        .fly(
            &start,
            &[Phase::Burn {
                segment: 1,
                cutoff_t_s: None,
            }],
            &mut fixed(Vector3::z(), 1.0),
        )
        .unwrap();
    let mdot = 0.97 * seg.mass_flow_kg_s;
    assert!((traj.final_state.t_s - seg.propellant_kg / mdot).abs() < 1e-9);
    let ve = 1.02 * seg.vacuum_thrust_n / mdot;
    let dv = traj.final_state.velocity_mps.z;
    let exact = ve * (79_168.39f64 / (79_168.39 - seg.propellant_kg)).ln();
    assert!((dv - exact).abs() < 1e-6, "{dv} vs {exact}");
}

/// Two segments with jettison, a cut-off, a coast and a restart of the same segment, at
/// a tabulated throttle of 0.5: the mass flow follows the throttle flown.
#[test]
fn staging_cutoff_coast_and_throttle() {
    let mut vehicle = generic_vehicle(0.3);
    vehicle.segments[1].jettison_kg = 3_000.0;
    let s2 = vehicle.segments[1].clone();
    let s3 = vehicle.segments[2].clone();
    let m = model(
        vehicle,
        nominal_truth(),
        TruthSettings {
            axial_limit: false,
            ..Default::default()
        },
    );
    let start = deep_space(0.0, 79_168.39, 1);
    let mut table =
        SteeringTable::new(&[(0.0, Vector3::x(), 0.5), (1e4, Vector3::x(), 0.5)]).unwrap();
    let schedule = [
        Phase::Burn {
            segment: 1,
            cutoff_t_s: Some(100.25),
        },
        Phase::Coast { until_t_s: 150.0 },
        Phase::Burn {
            segment: 1,
            cutoff_t_s: None,
        },
        Phase::Burn {
            segment: 2,
            cutoff_t_s: Some(500.0),
        },
    ];
    let traj = m.fly(&start, &schedule, &mut table).unwrap();
    let t_out =
        150.0 + (s2.propellant_kg - 0.5 * s2.mass_flow_kg_s * 100.25) / (0.5 * s2.mass_flow_kg_s);
    let ev: Vec<_> = traj
        .events
        .iter()
        .map(|e| (e.t_s, e.phase, e.kind))
        .collect();
    assert_eq!(ev.len(), 5, "{ev:?}");
    assert_eq!(ev[0], (100.25, 0, EventKind::Cutoff { segment: 1 }));
    assert_eq!(ev[1], (150.0, 1, EventKind::CoastEnd));
    assert!(
        (ev[2].0 - t_out).abs() < 1e-9 && ev[2].2 == EventKind::Burnout { segment: 1 },
        "{ev:?}"
    );
    assert_eq!(
        ev[3].2,
        EventKind::Jettison {
            segment: 1,
            mass_kg: 3_000.0
        }
    );
    assert_eq!(
        (ev[4].0, ev[4].2),
        (500.0, EventKind::Cutoff { segment: 2 })
    );
    let m_exact =
        79_168.39 - s2.propellant_kg - 3_000.0 - 0.5 * s3.mass_flow_kg_s * (500.0 - ev[2].0);
    let end = &traj.final_state;
    assert!(
        (end.mass_kg - m_exact).abs() < 1e-7,
        "{} vs {m_exact}",
        end.mass_kg
    );
    assert_eq!((end.segment, end.t_s), (2, 500.0));
    assert!(
        (end.segment_propellant_used_kg - 0.5 * s3.mass_flow_kg_s * (500.0 - ev[2].0)).abs() < 1e-7
    );
    // The coast samples carry no thrust; burn samples fly the tabulated throttle.
    assert!(traj
        .samples
        .iter()
        .filter(|s| s.phase == 1)
        .all(|s| s.thrust_n == 0.0 && s.throttle == 0.0));
    assert!(traj
        .samples
        .iter()
        .filter(|s| s.phase == 2)
        .all(|s| s.throttle == 0.5));
}

/// The 4 g axial limit (Eq. 3.37) on a light vehicle (60 t, so the limit binds below
/// 39.1 t and the throttle stays above eta_min = 0.4 down to burnout at 21.8 t): T/m never
/// above 4 g_std, the throttle falls as the mass falls, and the burn lasts longer than at
/// full throttle.
#[test]
fn axial_limit_caps_acceleration() {
    let vehicle = generic_vehicle(0.3);
    let seg = vehicle.segments[1].clone();
    let m = model(vehicle, nominal_truth(), Default::default());
    let start = deep_space(0.0, 60_000.0, 1);
    let traj = m
        .fly(
            &start,
            &[Phase::Burn {
                segment: 1,
                cutoff_t_s: None,
            }],
            &mut fixed(Vector3::y(), 1.0),
        )
        .unwrap();
    let peak = traj
        .samples
        .iter()
        .map(|s| s.axial_accel_g)
        .fold(0.0, f64::max);
    assert!(peak <= 4.0 * (1.0 + 1e-12), "peak {peak} g");
    assert!(peak > 4.0 * (1.0 - 1e-12), "the limit binds: peak {peak} g");
    // Before the limit binds (T/m = 4 g at m = T/(4 g)) the throttle is 1.
    let m_lim = seg.vacuum_thrust_n / (4.0 * G_STD_MPS2);
    for s in &traj.samples {
        let expect = if s.mass_kg > m_lim {
            1.0
        } else {
            s.mass_kg / m_lim
        };
        assert!(
            (s.throttle - expect).abs() < 1e-9,
            "t {} mass {} throttle {}",
            s.t_s,
            s.mass_kg,
            s.throttle
        );
    }
    // Constant-acceleration arc: m(t) = m_lim exp(-(t - t_lim)/tau), tau = ve/(4 g).
    let ve = seg.vacuum_thrust_n / seg.mass_flow_kg_s;
    let t_lim = (60_000.0 - m_lim) / seg.mass_flow_kg_s;
    let m_end = 60_000.0 - seg.propellant_kg;
    let t_end = t_lim + ve / (4.0 * G_STD_MPS2) * (m_lim / m_end).ln();
    assert!(
        (traj.final_state.t_s - t_end).abs() < 1e-6,
        "burnout {} vs {t_end}",
        traj.final_state.t_s
    );
    assert!(t_end > seg.propellant_kg / seg.mass_flow_kg_s + 10.0);
}

#[test]
fn schedule_errors_carry_numbers() {
    use ascent::truth::TruthError;
    let m = model(generic_vehicle(0.3), nominal_truth(), Default::default());
    let start = deep_space(10.0, 79_168.39, 1);
    let mut steer = fixed(Vector3::x(), 1.0);
    let e = m
        .fly(
            &start,
            &[Phase::Burn {
                segment: 0,
                cutoff_t_s: None,
            }],
            &mut steer,
        )
        .unwrap_err();
    assert_eq!(
        e,
        TruthError::SegmentOrder {
            phase: 0,
            segment: 0,
            expected: 1
        }
    );
    let e = m
        .fly(
            &start,
            &[Phase::Burn {
                segment: 7,
                cutoff_t_s: None,
            }],
            &mut steer,
        )
        .unwrap_err();
    assert_eq!(
        e,
        TruthError::NoSuchSegment {
            phase: 0,
            segment: 7,
            count: 3
        }
    );
    let e = m
        .fly(&start, &[Phase::Coast { until_t_s: 5.0 }], &mut steer)
        .unwrap_err();
    assert_eq!(
        e,
        TruthError::EndBeforeStart {
            phase: 0,
            end_t_s: 5.0,
            t_s: 10.0
        }
    );
    // A throttle below eta_min is refused with the time and the values.
    let mut low = fixed(Vector3::x(), 0.2);
    let e = m
        .fly(
            &start,
            &[Phase::Burn {
                segment: 1,
                cutoff_t_s: Some(20.0),
            }],
            &mut low,
        )
        .unwrap_err();
    assert!(
        matches!(
            e,
            TruthError::BadCommand {
                t_s: 10.0,
                throttle: 0.2,
                ..
            }
        ),
        "{e}"
    );
}

/// A law with internal state sees `step_accepted` once per accepted step, in increasing
/// time, ending at the phase end; `phase_started` at each phase; and `command` at stage
/// times anywhere inside the steps (not necessarily monotone).
#[test]
fn steering_hooks_are_called_in_order() {
    use ascent::truth::Steering;
    #[derive(Default)]
    struct Log {
        accepted: Vec<f64>,
        phases: Vec<(usize, f64)>,
        commands: usize,
    }
    impl Steering for Log {
        fn command(&mut self, _t: f64, _s: &TruthState) -> Command {
            self.commands += 1;
            Command {
                body_axis_eci: Vector3::x(),
                throttle: 1.0,
            }
        }
        fn step_accepted(&mut self, t: f64, _s: &TruthState) {
            self.accepted.push(t);
        }
        fn phase_started(&mut self, index: usize, _p: &Phase, s: &TruthState) {
            self.phases.push((index, s.t_s));
        }
    }
    let m = model(generic_vehicle(0.3), nominal_truth(), Default::default());
    let start = deep_space(0.0, 79_168.39, 1);
    let mut log = Log::default();
    let schedule = [
        Phase::Burn {
            segment: 1,
            cutoff_t_s: Some(50.0),
        },
        Phase::Coast { until_t_s: 60.0 },
    ];
    let traj = m.fly(&start, &schedule, &mut log).unwrap();
    assert_eq!(log.phases, vec![(0, 0.0), (1, 50.0)]);
    assert!(
        log.accepted.windows(2).all(|w| w[1] > w[0] || w[1] == 50.0),
        "{:?}",
        log.accepted
    );
    assert!(log.accepted.contains(&50.0) && *log.accepted.last().unwrap() == 60.0);
    // Six stages per accepted burn step (FSAL) plus one per sample: a lower bound on the
    // commands (the coast asks for none).
    let burn_steps = log.accepted.iter().filter(|&&t| t <= 50.0).count();
    let burn_samples = traj.samples.iter().filter(|s| s.phase == 0).count();
    assert!(
        burn_steps > 0 && log.commands >= 6 * burn_steps + burn_samples,
        "{} commands",
        log.commands
    );
}
