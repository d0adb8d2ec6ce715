//! Tests of the integrator against problems with exact solutions.

use super::*;
use nalgebra::{Vector1, Vector2};
use std::f64::consts::{FRAC_PI_2, PI};

/// Harmonic oscillator y'' = -y, y(0) = (1, 0): exact y = (cos t, -sin t).
fn oscillator(_t: f64, y: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(y[1], -y[0])
}

fn exact_osc(t: f64) -> Vector2<f64> {
    Vector2::new(t.cos(), -t.sin())
}

macro_rules! assert_close {
    ($a:expr, $b:expr, $tol:expr) => {{
        let (a, b, tol) = ($a, $b, $tol);
        assert!(
            (a - b).abs() <= tol,
            "{} = {a:e} vs {} = {b:e}: error {:e} > {tol:e}",
            stringify!($a),
            stringify!($b),
            (a - b).abs()
        );
    }};
}

#[test]
fn exponential_error_scales_with_tolerance() {
    // y' = -y on [0, 5]; global error of a tolerance-proportional method ~ C * tol.
    let mut errors = Vec::new();
    for tol in [1e-6, 1e-8, 1e-10] {
        let mut sys = FnSystem::new(|_t, y: &Vector1<f64>| -y);
        let mut ode = Dopri5::new(
            Options::with_tolerances(tol, tol),
            &mut sys,
            0.0,
            Vector1::new(1.0),
        )
        .unwrap();
        assert_eq!(ode.integrate_to(&mut sys, 5.0).unwrap(), StopReason::TStop);
        assert_eq!(ode.t(), 5.0, "stop time hit exactly");
        let err = (ode.y()[0] - (-5f64).exp()).abs();
        assert!(err < 10.0 * tol, "tol {tol:e}: error {err:e}");
        errors.push(err);
    }
    // Four decades of tolerance buy at least two of error (error ~ tol^(5/6) or better).
    assert!(errors[0] / errors[2] > 1e2, "{errors:?}");
}

#[test]
fn oscillator_ten_periods_at_several_tolerances() {
    for (tol, bound) in [(1e-6, 1e-4), (1e-9, 1e-7), (1e-12, 1e-10)] {
        let mut sys = FnSystem::new(oscillator);
        let mut ode = Dopri5::new(
            Options::with_tolerances(tol, tol),
            &mut sys,
            0.0,
            Vector2::new(1.0, 0.0),
        )
        .unwrap();
        ode.integrate_to(&mut sys, 20.0 * PI).unwrap();
        let err = (ode.y() - exact_osc(20.0 * PI)).norm();
        assert!(err < bound, "tol {tol:e}: error {err:e} above {bound:e}");
    }
}

#[test]
fn event_located_on_dense_output() {
    // y0 = cos t falls through zero at pi/2; tolerance 1e-10 makes the dense output
    // accurate to ~1e-10, which bounds the location error (the root finder goes to 1e-12).
    let mut sys = FnSystem::new(oscillator)
        .with_event(EventSpec::new(Direction::Falling, true), |_t, y| y[0]);
    let mut ode = Dopri5::new(Options::default(), &mut sys, 0.0, Vector2::new(1.0, 0.0)).unwrap();
    match ode.integrate_to(&mut sys, 10.0).unwrap() {
        StopReason::Event {
            index,
            t,
            y,
            terminal,
        } => {
            assert_eq!((index, terminal), (0, true));
            assert_close!(t, FRAC_PI_2, 1e-10);
            assert_close!(y[1], -1.0, 1e-10);
            assert_eq!(ode.t(), t, "terminal event moves the state back");
            assert_eq!(ode.last_step().unwrap().1, t);
        }
        other => panic!("expected the event, got {other:?}"),
    }
    // Continuing finds the next falling crossing (5 pi / 2), not the same one again.
    match ode.integrate_to(&mut sys, 10.0).unwrap() {
        StopReason::Event { t, .. } => assert_close!(t, 2.5 * PI, 1e-9),
        other => panic!("expected the second event, got {other:?}"),
    }
    assert_eq!(ode.integrate_to(&mut sys, 10.0).unwrap(), StopReason::TStop);
}

#[test]
fn direction_filters_and_non_terminal_events() {
    // sin t = -y1 crosses zero at k pi; rising at even k, falling at odd k. The start
    // (g = 0) does not count.
    let mut sys = FnSystem::new(oscillator)
        .with_event(EventSpec::new(Direction::Rising, false), |_t, y| -y[1])
        .with_event(EventSpec::new(Direction::Any, false), |_t, y| -y[1]);
    let mut ode = Dopri5::new(Options::default(), &mut sys, 0.0, Vector2::new(1.0, 0.0)).unwrap();
    ode.set_stop_time(10.5 * PI).unwrap();
    let (mut rising, mut any) = (Vec::new(), Vec::new());
    loop {
        match ode.step(&mut sys).unwrap() {
            StopReason::Step => {}
            StopReason::Event { index: 0, t, .. } => rising.push(t),
            StopReason::Event { t, .. } => any.push(t),
            StopReason::TStop => break,
        }
    }
    assert_eq!(rising.len(), 5, "{rising:?}");
    assert_eq!(any.len(), 10, "{any:?}");
    for (k, t) in any.iter().enumerate() {
        assert_close!(*t, (k + 1) as f64 * PI, 1e-9);
    }
    for (k, t) in rising.iter().enumerate() {
        assert_close!(*t, 2.0 * (k + 1) as f64 * PI, 1e-9);
    }
}

#[test]
fn dense_output_accuracy_inside_steps() {
    let tol = 1e-9;
    let mut sys = FnSystem::new(oscillator);
    let mut ode = Dopri5::new(
        Options::with_tolerances(tol, tol),
        &mut sys,
        0.0,
        Vector2::new(1.0, 0.0),
    )
    .unwrap();
    ode.set_stop_time(2.0 * PI).unwrap();
    assert!(matches!(
        ode.dense_output(0.0),
        Err(IntegrateError::NoStepYet { .. })
    ));
    let mut worst: f64 = 0.0;
    while ode.step(&mut sys).unwrap() != StopReason::TStop {
        let (t0, t1) = ode.last_step().unwrap();
        for i in 0..=10 {
            let t = t0 + (t1 - t0) * i as f64 / 10.0;
            worst = worst.max((ode.dense_output(t).unwrap() - exact_osc(t)).norm());
        }
        let outside = ode.dense_output(t1 + 0.1 * (t1 - t0));
        assert!(matches!(
            outside,
            Err(IntegrateError::OutsideLastStep { .. })
        ));
    }
    // The dense output is of order 4, one below the step: allow 10x the tolerance.
    assert!(worst < 10.0 * tol, "worst dense-output error {worst:e}");
}

/// Regression pin (STYLE.md practice 9): the oscillator over one period at
/// rtol = atol = 1e-8 with the default controller. A change in these counts means the
/// controller or the starting step changed. 386 = 2 (f(t0), starting step) + 6 per step.
#[test]
fn regress_step_counts_oscillator() {
    let mut sys = FnSystem::new(oscillator);
    let mut ode = Dopri5::new(
        Options::with_tolerances(1e-8, 1e-8),
        &mut sys,
        0.0,
        Vector2::new(1.0, 0.0),
    )
    .unwrap();
    ode.integrate_to(&mut sys, 2.0 * PI).unwrap();
    let s = ode.stats();
    assert_eq!(
        (s.accepted, s.rejected, s.evaluations),
        (64, 0, 386),
        "{s:?}"
    );
}

#[test]
fn errors_carry_numbers() {
    // Too many steps.
    let mut sys = FnSystem::new(oscillator);
    let opts = Options {
        max_steps: 5,
        ..Options::default()
    };
    let mut ode = Dopri5::new(opts, &mut sys, 0.0, Vector2::new(1.0, 0.0)).unwrap();
    match ode.integrate_to(&mut sys, 100.0) {
        Err(IntegrateError::TooManySteps { max_steps: 5, t }) => assert!(t > 0.0 && t < 100.0),
        other => panic!("{other:?}"),
    }
    // Non-finite derivative: y' = 1/sqrt(1 - t) is NaN past t = 1.
    let mut sys = FnSystem::new(|t, _y: &Vector1<f64>| Vector1::new(1.0 / (1.0 - t).sqrt()));
    let mut ode = Dopri5::new(Options::default(), &mut sys, 0.0, Vector1::new(0.0)).unwrap();
    match ode.integrate_to(&mut sys, 2.0) {
        Err(IntegrateError::NonFiniteDerivative {
            t, component: 0, ..
        }) => assert!((1.0..2.0).contains(&t), "t = {t}"),
        Err(IntegrateError::StepSizeTooSmall { t, .. }) => {
            assert!((t - 1.0).abs() < 1e-3, "t = {t}")
        }
        other => panic!("{other:?}"),
    }
    // Stop time behind and a bad option.
    let mut sys = FnSystem::new(oscillator);
    let mut ode = Dopri5::new(Options::default(), &mut sys, 1.0, Vector2::new(1.0, 0.0)).unwrap();
    assert_eq!(
        ode.set_stop_time(0.5),
        Err(IntegrateError::StopTimeBehind {
            t: 1.0,
            t_stop: 0.5
        })
    );
    let bad = Options {
        safety: 1.5,
        ..Options::default()
    };
    assert!(matches!(
        Dopri5::new(bad, &mut sys, 0.0, Vector2::zeros()),
        Err(IntegrateError::InvalidOption { name: "safety", .. })
    ));
}

#[test]
fn step_size_too_small_at_blow_up() {
    // y' = y^2, y(0) = 1: y = 1/(1 - t) blows up at t = 1.
    let mut sys = FnSystem::new(|_t, y: &Vector1<f64>| Vector1::new(y[0] * y[0]));
    let mut ode = Dopri5::new(Options::default(), &mut sys, 0.0, Vector1::new(1.0)).unwrap();
    match ode.integrate_to(&mut sys, 2.0) {
        Err(IntegrateError::StepSizeTooSmall { t, .. })
        | Err(IntegrateError::NonFiniteDerivative { t, .. }) => {
            assert!((t - 1.0).abs() < 1e-6, "t = {t}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn reset_restarts_with_new_state() {
    // y' = 1: y = t. Jump y to 10 at t = 1, then y = 9 + t.
    let mut sys = FnSystem::new(|_t, _y: &Vector1<f64>| Vector1::new(1.0));
    let mut ode = Dopri5::new(Options::default(), &mut sys, 0.0, Vector1::new(0.0)).unwrap();
    ode.integrate_to(&mut sys, 1.0).unwrap();
    assert_close!(ode.y()[0], 1.0, 1e-14);
    ode.reset(&mut sys, 1.0, Vector1::new(10.0)).unwrap();
    assert!(ode.last_step().is_none());
    ode.integrate_to(&mut sys, 3.0).unwrap();
    assert_close!(ode.y()[0], 12.0, 1e-13);
}

/// Regression pin of the rejection branch: y' = -y from a deliberately large first step
/// (h = 1 at rtol = atol = 1e-10) must be cut back before the first acceptance.
/// 553 = 1 (f(t0)) + 6 per attempted step (89 + 3).
#[test]
fn regress_rejections_from_large_first_step() {
    let mut sys = FnSystem::new(|_t, y: &Vector1<f64>| -y);
    let opts = Options {
        initial_step: Some(1.0),
        ..Options::with_tolerances(1e-10, 1e-10)
    };
    let mut ode = Dopri5::new(opts, &mut sys, 0.0, Vector1::new(1.0)).unwrap();
    ode.integrate_to(&mut sys, 5.0).unwrap();
    assert_close!(ode.y()[0], (-5f64).exp(), 1e-10);
    let s = ode.stats();
    assert_eq!(
        (s.accepted, s.rejected, s.evaluations),
        (89, 3, 553),
        "{s:?}"
    );
}
