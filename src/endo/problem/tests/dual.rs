//! [`Dual9`] against num-dual's `DualSVec64<9>` (which it replaced) and against central
//! differences, operation by operation, and the Jacobian built on it against the one built
//! on num-dual through the same generic model.

use crate::endo::bvp::{join, Half, Jac, Y};
use crate::endo::problem::jacobian::dual::{Dual9, Num, DIRECTIONS};
use crate::endo::problem::tests::{axes, drag_model, mission, model_in, state, vrel, Rng, FRAMES};
use crate::endo::problem::EndoModel;
use crate::model::frames::AeroFrame;
use nalgebra::{SVector, Vector3};
use num_dual::{Derivative, DualNum, DualSVec64, DualStruct};

type Nd = DualSVec64<9>;

/// The generic model at num-dual's dual number, as before [`Dual9`].
impl Num for Nd {
    fn re(self) -> f64 {
        DualStruct::re(&self)
    }
    fn zero() -> Self {
        Nd::from(0.0)
    }
    fn sqrt(self) -> Self {
        DualNum::sqrt(&self)
    }
    fn recip(self) -> Self {
        DualNum::recip(&self)
    }
    fn sin_cos(self) -> (Self, Self) {
        DualNum::sin_cos(&self)
    }
    fn asin(self) -> Self {
        DualNum::asin(&self)
    }
    fn atan2(self, x: Self) -> Self {
        DualNum::atan2(&self, x)
    }
}

fn to_nd(a: Dual9) -> Nd {
    Nd::new(a.re, Derivative::some(SVector::from(a.eps)))
}

fn eps_of(a: Nd) -> [f64; DIRECTIONS] {
    let e = a.eps.unwrap_generic(nalgebra::Const::<9>, nalgebra::U1);
    std::array::from_fn(|k| e[k])
}

/// A dual number with real part in [lo, hi) and derivatives in [-1, 1).
fn random(rng: &mut Rng, lo: f64, hi: f64) -> Dual9 {
    Dual9 {
        re: rng.range(lo, hi),
        eps: std::array::from_fn(|_| rng.range(-1.0, 1.0)),
    }
}

/// The unary and binary operations of [`Num`] (and `k` for the f64 operands), by name, in
/// any of its scalars: [`Dual9`], num-dual's, or f64 (the central differences).
fn unary<T: Num>(name: &str, a: T, k: f64) -> T {
    match name {
        "neg" => -a,
        "+f64" => a + k,
        "-f64" => a - k,
        "*f64" => a * k,
        "/f64" => a / k,
        "sqrt" => a.sqrt(),
        "recip" => a.recip(),
        "sin" => a.sin_cos().0,
        "cos" => a.sin_cos().1,
        "asin" => a.asin(),
        _ => unreachable!("{name}"),
    }
}
const UNARY: [&str; 10] = [
    "neg", "+f64", "-f64", "*f64", "/f64", "sqrt", "recip", "sin", "cos", "asin",
];
const BINARY: [&str; 5] = ["+", "-", "*", "/", "atan2"];

fn binary<T: Num>(name: &str, a: T, b: T) -> T {
    match name {
        "+" => a + b,
        "-" => a - b,
        "*" => a * b,
        "/" => a / b,
        "atan2" => a.atan2(b),
        _ => unreachable!("{name}"),
    }
}

/// The real part of an operand's domain: (-0.95, 0.95) for asin, positive for sqrt, recip
/// and the divisor; both signs elsewhere (atan2: all four quadrants).
fn domain(name: &str) -> (f64, f64) {
    match name {
        "asin" => (-0.95, 0.95),
        "sqrt" | "recip" | "/" => (0.2, 3.0),
        _ => (-3.0, 3.0),
    }
}

/// The same bits as num-dual for every operation, at 200 random points each (atan2 in all
/// four quadrants, x away from 0).
#[test]
fn dual9_matches_num_dual_operation_by_operation() {
    let mut rng = Rng::new(5);
    for name in UNARY {
        let (lo, hi) = domain(name);
        for _ in 0..200 {
            let (a, k) = (random(&mut rng, lo, hi), rng.range(0.5, 2.0));
            let (d, n) = (unary(name, a, k), unary(name, to_nd(a), k));
            assert_eq!(d.re, Num::re(n), "{name}({a:?})");
            assert_eq!(d.eps, eps_of(n), "{name}({a:?})");
        }
    }
    for name in BINARY {
        let (lo, hi) = domain(name);
        for _ in 0..200 {
            let (a, b) = (random(&mut rng, -3.0, 3.0), random(&mut rng, lo, hi));
            let (d, n) = (binary(name, a, b), binary(name, to_nd(a), to_nd(b)));
            assert_eq!(d.re, Num::re(n), "{name}({a:?}, {b:?})");
            assert_eq!(d.eps, eps_of(n), "{name}({a:?}, {b:?})");
        }
    }
}

/// Every operation's derivatives against central differences along a random direction w
/// (operand a(t) = a.re + t a.eps.w): step 1e-5, tolerance 1e-8 (1 + |derivative|) (the
/// truncation h^2 f'''/6 is ~1e-10 on these domains; asin is kept to |x| < 0.95, where
/// f''' < 300).
#[test]
fn dual9_matches_central_differences() {
    const H: f64 = 1e-5;
    let mut rng = Rng::new(6);
    let check = |what: &str, derivative: f64, central: f64| {
        assert!(
            (derivative - central).abs() <= 1e-8 * (1.0 + derivative.abs()),
            "{what}: dual {derivative:e}, central {central:e}"
        );
    };
    for _ in 0..100 {
        let w: [f64; DIRECTIONS] = std::array::from_fn(|_| rng.range(-1.0, 1.0));
        let along = |a: &Dual9| a.eps.iter().zip(&w).map(|(e, w)| e * w).sum::<f64>();
        for name in UNARY {
            let (lo, hi) = domain(name);
            let (a, k) = (random(&mut rng, lo, hi), rng.range(0.5, 2.0));
            let at = |t: f64| unary(name, a.re + t * along(&a), k);
            check(
                &format!("{name}({a:?})"),
                along(&unary(name, a, k)),
                (at(H) - at(-H)) / (2.0 * H),
            );
        }
        for name in BINARY {
            let (lo, hi) = domain(name);
            let (a, b) = (random(&mut rng, -3.0, 3.0), random(&mut rng, lo, hi));
            let at = |t: f64| binary(name, a.re + t * along(&a), b.re + t * along(&b));
            check(
                &format!("{name}({a:?}, {b:?})"),
                along(&binary(name, a, b)),
                (at(H) - at(-H)) / (2.0 * H),
            );
        }
    }
}

/// atan2 on and next to the ordinate axis (x = 0 and |x| = 1e-160, where num-dual's
/// d(y/x)/(1 + (y/x)^2) is NaN): (x dy - y dx)/(x^2 + y^2), to 1e-15 relative.
#[test]
fn dual9_atan2_is_finite_at_zero_abscissa() {
    let mut rng = Rng::new(7);
    for (y_re, x_re) in [(-2.0, 0.0), (-0.3, 1e-160), (0.5, -1e-160), (1.7, 0.0)] {
        let y = Dual9 {
            re: y_re,
            ..random(&mut rng, 0.0, 1.0)
        };
        let x = Dual9 {
            re: x_re,
            ..random(&mut rng, 0.0, 1.0)
        };
        let z = y.atan2(x);
        assert_eq!(z.re, y_re.atan2(x_re));
        for k in 0..DIRECTIONS {
            let expected = (x_re * y.eps[k] - y_re * x.eps[k]) / (x_re * x_re + y_re * y_re);
            assert!(
                (z.eps[k] - expected).abs() <= 1e-15 * expected.abs(),
                "atan2({y_re}, {x_re}), direction {k}: {} vs {expected}",
                z.eps[k]
            );
        }
        let nd = DualNum::atan2(&to_nd(y), to_nd(x));
        assert!(eps_of(nd)[0].is_nan(), "num-dual at x = {x_re}");
    }
}

/// [`EndoModel::analytic_jacobian`] as it was with num-dual: the generic model at `Nd`, the
/// same seeding and extraction.
fn num_dual_jacobian(model: &EndoModel, tau: f64, y: &Y) -> Jac {
    let opt = model.optimum(tau, y);
    let yd: [Nd; 12] = std::array::from_fn(|k| match k {
        0..=5 => Nd::from_re(y[k]).derivative(k),
        6..=8 => Nd::from_re(y[k]),
        _ => Nd::from_re(y[k]).derivative(k - 3),
    });
    let f = model.rhs_in(tau, &yd, &opt);
    let mut j = Jac::zeros();
    for (i, fi) in f.into_iter().enumerate() {
        let d = eps_of(fi);
        for c in 0..6 {
            j[(i, c)] = d[c];
            j[(i, c + 6)] = if c < 3 { 0.0 } else { d[c + 3] };
        }
    }
    for k in 0..3 {
        j[(9 + k, 6 + k)] = -1.0;
    }
    j
}

/// The states where the control is not a stationary point or a bracket end, or where f
/// is not differentiable (as in the tests of `model::tests::jacobian`): the pad (with and
/// without p_V), no primer, p_V antiparallel and parallel (Phi = 0) to V_r, V_r just above
/// the pad threshold.
fn special_states(model: &EndoModel) -> Vec<(f64, Y)> {
    let ax = axes(model);
    let tau = model.scales().time_nd(40.0);
    let x0 = crate::endo::problem::EndoInput::from_mission(&mission()).x0;
    let pv = ax.up + ax.down * 0.1;
    let pad = Half::from_column_slice(&[0.3, -0.2, 0.1, pv.x, pv.y, pv.z]);
    let mut ys = vec![join(&x0, &pad), join(&x0, &Half::zeros())];
    let y = state(model, 5_000.0, 200.0, 70.0, 0.0, ax.up, Vector3::zeros());
    let e = vrel(model, &y).normalize();
    let u = model.y_g().cross(&e).normalize();
    ys.push(y);
    for pv in [(u * 5e-7 - e) * 1.2, e * 2.0, (e + u * 1e-12) * 2.0] {
        ys.push(state(model, 5_000.0, 200.0, 70.0, 0.0, ax.up, pv));
    }
    for speed in [1e-4, 1e-2] {
        let pv = ax.up + ax.down * 0.2;
        ys.push(state(model, 0.0, speed, 89.0, 0.0, ax.up, pv));
    }
    ys.into_iter().map(|y| (tau, y)).collect()
}

/// The Jacobian with [`Dual9`] is the one with num-dual, bit for bit (up to the sign of
/// zeros: num-dual skips the products with constants that give them), at 200 random
/// states and the [`special_states`] in each convention and with drag-only aerodynamics
/// (random speeds from 0.5 m/s, lateral speeds up to 20 m/s): every control case of the
/// convention but the vertical rise (a fixed axis).
#[test]
fn jacobian_matches_the_num_dual_jacobian() {
    let [heads_up, zero_sideslip] = FRAMES.map(model_in);
    let models = [
        ("heads-up", heads_up),
        ("zero sideslip", zero_sideslip),
        ("drag-only", drag_model(0.3)),
    ];
    for (name, model) in models {
        let frame = model.aero_frame;
        let ax = axes(&model);
        let mut rng = Rng::new(11);
        let mut states = special_states(&model);
        for _ in 0..200 {
            let tau = model.scales().time_nd(rng.range(0.0, 150.0));
            let g = rng.range(-3.0, 3.0);
            let tilt = if frame == AeroFrame::HeadsUp {
                0.2
            } else {
                0.0
            };
            let pv = (ax.up * g.sin() + ax.down * g.cos() + ax.y_g * rng.range(-tilt, tilt))
                * rng.range(0.5, 2.0);
            let (alt, speed) = (rng.range(0.0, 60_000.0), rng.range(0.5, 2_500.0));
            let lateral = rng.range(-20.0, 20.0);
            let gamma = rng.range(10.0, 89.0);
            let y = state(&model, alt, speed, gamma, lateral, rng.vector(1.0), pv);
            states.push((tau, y));
        }
        let mut cases = Vec::new();
        for (tau, y) in &states {
            let case = model.control(*tau, y).case;
            if !cases.contains(&case) {
                cases.push(case);
            }
            let (a, b) = (
                model.analytic_jacobian(*tau, y),
                num_dual_jacobian(&model, *tau, y),
            );
            for (k, (x, z)) in a.iter().zip(b.iter()).enumerate() {
                assert!(
                    x == z,
                    "{name}, {case:?}: entry ({}, {}) {x:e} vs {z:e}",
                    k % 12,
                    k / 12
                );
            }
        }
        println!("{name}: control cases {cases:?}");
        assert!(cases.len() >= 5, "{name}: {cases:?}");
    }
}
