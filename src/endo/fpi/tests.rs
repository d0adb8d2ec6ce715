//! The FPI options beyond the dissertation ([`super::options`]) on a nonlinear,
//! coupled test problem ([`Bent`]): each one leaves the solution of Eqs. 5.6-5.7 unchanged
//! (compared with FD to 1e-9, the outer tolerance being 1e-10) and its counts are pinned.
//! (The powered-flight problem [`crate::endo::tests::models::Burn`] is no test for the outer loop:
//! its costate does not depend on the state, so F1 converges in two outer iterations.)

use crate::endo::bvp::{central_difference_jacobian, Boundary, Half, Jac, Rhs, Y};
use crate::endo::fd::{solve_fd, FdOptions};
use crate::endo::fpi::{solve_fpi, solve_fpi_with, FpiOptions, FpiReport, FpiWorkspace};
use crate::endo::grid::flat_guess;
use crate::endo::tests::models::Linear;

/// [`Linear::mild`] plus eps sin(y_s(i)) in component i, s(i) = (i + 7) mod 12: state
/// component j is pushed by the costate p_{j+1}, costate component j by the state x_{j+1},
/// so the outer loop of F1 has real work and the nodal maps are nonlinear.
struct Bent {
    lin: Linear,
    eps: f64,
}

const BENT_EPS: f64 = 0.5;

fn bent() -> Bent {
    Bent {
        lin: Linear::mild(),
        eps: BENT_EPS,
    }
}

impl Rhs for Bent {
    type Memo = ();
    fn rhs(&self, tau: f64, y: &Y) -> Y {
        let mut f = self.lin.rhs(tau, y);
        for i in 0..12 {
            f[i] += self.eps * y[(i + 7) % 12].sin();
        }
        f
    }
    fn jacobian(&self, tau: f64, y: &Y) -> Jac {
        let mut j = self.lin.jacobian(tau, y);
        for i in 0..12 {
            let s = (i + 7) % 12;
            j[(i, s)] += self.eps * y[s].cos();
        }
        j
    }
}

fn bent_bc() -> Boundary {
    Boundary::new(
        0.0,
        1.0,
        40,
        Half::from([1.0, -0.5, 0.2, 0.8, -1.0, 0.3]),
        Half::from([0.1, 0.4, -0.3, 0.2, 0.5, -0.6]),
        &[],
    )
}

/// The analytic Jacobian of [`Bent`] against central differences (the shared helper's
/// step; the terms are sines and linear, so 1e-8 holds with margin).
#[test]
fn bent_jacobian_matches_central_differences() {
    let b = bent();
    let y = Y::from_fn(|i, _| 0.3 * i as f64 - 1.1);
    let cd = central_difference_jacobian(|y| b.rhs(0.2, y), &y);
    assert!((cd - b.jacobian(0.2, &y)).amax() < 1e-8);
}

fn max_diff(a: &[Y], b: &[Y]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).amax())
        .fold(0.0, f64::max)
}

fn fd(burn: &Bent, bc: &Boundary) -> Vec<Y> {
    let opts = FdOptions {
        residual_tol: 1e-13,
        step_tol: 1e-11,
        ..FdOptions::default()
    };
    solve_fd(burn, bc, &flat_guess(bc), &opts).unwrap().0
}

/// (outer iterations, nodal evaluations, Jacobians) of a report.
fn counts(r: &FpiReport) -> (usize, usize, usize) {
    (
        r.outer_iterations,
        r.inner_state_iterations + r.inner_costate_iterations,
        r.jacobian_evaluations,
    )
}

#[test]
fn accelerations_keep_the_solution() {
    let burn = bent();
    let bc = bent_bc();
    let exact = fd(&burn, &bc);
    let mut got = Vec::new();
    for (name, opts) in [
        ("dissertation", FpiOptions::dissertation()),
        (
            "inexact inner loops",
            FpiOptions {
                inner_forcing: 0.01,
                ..FpiOptions::dissertation()
            },
        ),
        ("default", FpiOptions::default()),
        (
            "default, exact inner loops",
            FpiOptions {
                inner_forcing: 0.0,
                ..FpiOptions::default()
            },
        ),
    ] {
        let (y, rep) = solve_fpi(&burn, &bc, &flat_guess(&bc), &opts).unwrap();
        let c = counts(&rep);
        println!("{name}: {c:?}, FD - FPI {:e}", max_diff(&y, &exact));
        assert!(max_diff(&y, &exact) < 1e-9, "{name}");
        got.push(c);
    }
    // Inexact inner loops save 40 % of the nodal evaluations of the dissertation's
    // iteration, the defaults 70 % and all but one Jacobian per node.
    assert_eq!(
        got,
        vec![
            (17, 5677, 5677),
            (17, 3343, 3343),
            (10, 1608, 80),
            (9, 1949, 80)
        ]
    );
}

/// A neighbouring problem (p1 moved by 1e-5 relative, as between late junction
/// iterations) started from the first problem's solution. With the first solve's
/// workspace its stored nodal G and Anderson differences save the Jacobians and outer
/// iterations a fresh solve spends. `guess_start` makes the first sweeps start each node
/// from that solution instead of from the neighbouring node: with the dissertation's
/// linearly converging Matrix Norm iteration the first costate sweep then needs K = 5
/// per node instead of 6-7 (with the default chord iteration both take 3).
#[test]
fn workspace_and_guess_start_on_a_neighbouring_problem() {
    let burn = bent();
    let bc = bent_bc();
    let opts = FpiOptions::default();
    let mut work = FpiWorkspace::default();
    let (y1, first) = solve_fpi_with(&burn, &bc, &flat_guess(&bc), &opts, &mut work).unwrap();
    let moved = Boundary {
        p1: bc.p1 * (1.0 + 1e-5),
        ..bc.clone()
    };
    let exact = fd(&burn, &moved);
    let (a, fresh) = solve_fpi(&burn, &moved, &y1, &opts).unwrap();
    let (b, warm) = solve_fpi_with(&burn, &moved, &y1, &opts, &mut work).unwrap();
    let (c, neighbour) = solve_fpi(&burn, &moved, &y1, &FpiOptions::dissertation()).unwrap();
    let guessed = FpiOptions {
        guess_start: true,
        ..FpiOptions::dissertation()
    };
    let (d, guess) = solve_fpi(&burn, &moved, &y1, &guessed).unwrap();
    for (name, y) in [
        ("fresh", &a),
        ("workspace", &b),
        ("neighbour", &c),
        ("guess", &d),
    ] {
        assert!(max_diff(y, &exact) < 1e-9, "{name}");
    }
    let got = [counts(&first), counts(&fresh), counts(&warm)];
    let k = |r: &FpiReport| {
        let s = &r.first_costate_sweep;
        (s.k_max, s.k_min, s.k_avg)
    };
    println!(
        "first, fresh, workspace: {got:?}; first costate sweep K from the neighbour {:?}, \
         from the guess {:?}",
        k(&neighbour),
        k(&guess)
    );
    assert_eq!(got, [(10, 1608, 80), (6, 993, 80), (5, 834, 0)]);
    assert_eq!((k(&neighbour), k(&guess)), ((7, 6, 6.15), (5, 5, 5.0)));
}

/// `outer_reduction` stops once the outer residual has fallen by that factor from the
/// first outer iteration.
#[test]
fn outer_reduction_stops_early() {
    let burn = bent();
    let bc = bent_bc();
    let mut traces = Vec::new();
    for reduction in [0.0, 1e-3] {
        let opts = FpiOptions {
            outer_reduction: reduction,
            ..FpiOptions::default()
        };
        let (_, rep) = solve_fpi(&burn, &bc, &flat_guess(&bc), &opts).unwrap();
        traces.push((rep.outer_iterations, rep.outer_residual));
    }
    println!("{traces:?}");
    let (tight, loose) = (traces[0], traces[1]);
    assert!(tight.1 <= 1e-10 && loose.1 > 1e-10 && loose.0 < tight.0);
    assert_eq!((tight.0, loose.0), (10, 5));
}
