//! [`Dual9`] against num-dual's `DualSVec64<9>` (which it replaced) and against central
//! differences, operation by operation, and the Jacobian built on it against the one built
//! on num-dual through the same generic model.

use super::dual::{Dual9, Num, DIRECTIONS};
use crate::endo::bvp::Jac;
use crate::endo::model::tests::{axes, drag_model, model_in, state, Rng, FRAMES};
use crate::endo::model::EndoModel;
use crate::frames::AeroFrame;
use nalgebra::SVector;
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

/// The unary and binary operations of [`Num`] (and `k` for the f64 operands), by name.
fn unary(name: &str, a: Dual9, k: f64) -> Dual9 {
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
fn unary_nd(name: &str, a: Nd, k: f64) -> Nd {
    match name {
        "neg" => -a,
        "+f64" => a + k,
        "-f64" => a - k,
        "*f64" => a * k,
        "/f64" => a / k,
        "sqrt" => Num::sqrt(a),
        "recip" => Num::recip(a),
        "sin" => Num::sin_cos(a).0,
        "cos" => Num::sin_cos(a).1,
        "asin" => Num::asin(a),
        _ => unreachable!("{name}"),
    }
}
fn unary_f64(name: &str, a: f64, k: f64) -> f64 {
    match name {
        "neg" => -a,
        "+f64" => a + k,
        "-f64" => a - k,
        "*f64" => a * k,
        "/f64" => a / k,
        "sqrt" => a.sqrt(),
        "recip" => a.recip(),
        "sin" => a.sin(),
        "cos" => a.cos(),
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

/// The same bits as num-dual for every operation but atan2 (num-dual differentiates
/// atan(y/x), [`Dual9`] uses (x dy - y dx)/(x^2 + y^2): equal to rounding), at 200 random
/// points each.
#[test]
fn dual9_matches_num_dual_operation_by_operation() {
    let mut rng = Rng::new(5);
    for name in UNARY {
        let (lo, hi) = domain(name);
        for _ in 0..200 {
            let (a, k) = (random(&mut rng, lo, hi), rng.range(0.5, 2.0));
            let (d, n) = (unary(name, a, k), unary_nd(name, to_nd(a), k));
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
            for (k, (de, ne)) in d.eps.iter().zip(eps_of(n)).enumerate() {
                // atan2: a few roundings of (|x dy| + |y dx|)/(x^2 + y^2) apart.
                let tol = if name == "atan2" {
                    let scale = (b.re * a.eps[k]).abs() + (a.re * b.eps[k]).abs();
                    2e-15 * scale / (a.re * a.re + b.re * b.re)
                } else {
                    0.0
                };
                assert!(
                    (de - ne).abs() <= tol,
                    "{name}({a:?}, {b:?}), direction {k}: {de} vs {ne}"
                );
            }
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
            let at = |t: f64| unary_f64(name, a.re + t * along(&a), k);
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

/// atan2 on the ordinate axis (x = 0, where num-dual's atan(y/x) gives NaN): the standard
/// formula, -y dx / y^2 (x dy drops out).
#[test]
fn dual9_atan2_is_finite_at_zero_abscissa() {
    let mut rng = Rng::new(7);
    for y_re in [-2.0, -0.3, 0.5, 1.7] {
        let y = Dual9 {
            re: y_re,
            ..random(&mut rng, 0.0, 1.0)
        };
        let x = Dual9 {
            re: 0.0,
            ..random(&mut rng, 0.0, 1.0)
        };
        let z = y.atan2(x);
        assert_eq!(z.re, y_re.atan2(0.0));
        for k in 0..DIRECTIONS {
            let expected = -x.eps[k] / y_re;
            assert!(
                (z.eps[k] - expected).abs() <= 1e-15 * expected.abs(),
                "direction {k}: {} vs {expected}",
                z.eps[k]
            );
        }
        assert!(DualNum::atan2(&to_nd(y), to_nd(x))
            .eps
            .0
            .is_some_and(|e| e[0].is_nan()));
    }
}

/// [`EndoModel::analytic_jacobian`] as it was with num-dual: the generic model at `Nd`, the
/// same seeding and extraction.
fn num_dual_jacobian(model: &EndoModel, tau: f64, y: &crate::endo::bvp::Y) -> Jac {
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

/// The Jacobian with [`Dual9`] is the one with num-dual to 1e-13 (1 + 10 m/s / |V_r|) of
/// each row's largest entry, at 200 random states in each convention and with drag-only
/// aerodynamics (speeds from 0.5 m/s,
/// lateral speeds up to 20 m/s, every control case that occurs), and most entries agree
/// bit for bit. They differ only through the last bits of atan2's derivative, amplified in
/// the directional derivatives by 1/|V_r|: observed 2.3e-13 of the row at 2.4 m/s, 8e-14
/// at 45 m/s, below 3e-14 above 90 m/s.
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
        let (mut same, mut worst) = (0usize, 0.0f64);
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
            let a = model.analytic_jacobian(tau, &y);
            let b = num_dual_jacobian(&model, tau, &y);
            let tol = 1e-13 * (1.0 + 10.0 / speed);
            for i in 0..12 {
                let row = (0..12).map(|j| b[(i, j)].abs()).fold(0.0, f64::max);
                for j in 0..12 {
                    let e = (a[(i, j)] - b[(i, j)]).abs();
                    same += usize::from(a[(i, j)] == b[(i, j)]);
                    worst = worst.max(e / row);
                    assert!(
                        e <= tol * row,
                        "{name}, {:?}: entry ({i}, {j}) {:e} vs {:e}",
                        model.control(tau, &y).case,
                        a[(i, j)],
                        b[(i, j)]
                    );
                }
            }
        }
        println!("{name}: {same} of 28800 entries identical, worst {worst:e} of the row");
        assert!(same > 20_000, "{name}: {same} identical entries");
    }
}
