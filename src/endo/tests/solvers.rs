//! FD and FPI on the problems of [`crate::endo::tests::models`]: closed-form answers, second-order
//! convergence, FD = FPI on the same discrete equations, and pinned iteration counts.

use crate::endo::bvp::{join, split, Boundary, Half, Y};
use crate::endo::fd::{solve_fd, FdError, FdOptions};
use crate::endo::fpi::{solve_fpi, Algorithm, FpiError, FpiOptions, Sweep};
use crate::endo::grid::flat_guess;
use crate::endo::nodal::ThetaUpdate;
use crate::endo::relax::Relaxation;
use crate::endo::tests::models::{Burn, Linear};
use crate::endo::EndoError;
use crate::solver::Termination;

fn max_diff(a: &[Y], b: &[Y]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(u, v)| (u - v).amax())
        .fold(0.0, f64::max)
}

fn tight_fd() -> FdOptions {
    FdOptions {
        residual_tol: 1e-13,
        step_tol: 1e-11,
        ..FdOptions::default()
    }
}

/// The dissertation's FPI alone (the iteration counts of Sec. 5.2 and Tables 6.6-6.8 are
/// pinned on it).
fn dissertation() -> FpiOptions {
    FpiOptions::dissertation()
}

fn tight_fpi(algorithm: Algorithm) -> FpiOptions {
    FpiOptions {
        algorithm,
        inner_tol: 1e-14,
        outer_tol: 1e-12,
        ..FpiOptions::default()
    }
}

fn linear_bc(n: usize) -> Boundary {
    Boundary::new(
        0.0,
        1.0,
        n,
        Half::from([1.0, -0.5, 0.2, 0.8, -1.0, 0.3]),
        Half::from([0.1, 0.4, -0.3, 0.2, 0.5, -0.6]),
        &[],
    )
}

/// Max nodal error of a solution against an exact profile.
fn nodal_error(y: &[Y], exact: &[Y]) -> f64 {
    max_diff(y, exact)
}

#[test]
fn linear_bvp_matches_closed_form_at_second_order() {
    let lin = Linear::mild();
    let mut errs = Vec::new();
    for n in [20, 40, 80] {
        let bc = linear_bc(n);
        let exact: Vec<Y> = (0..=n).map(|i| lin.exact(&bc, i as f64 * bc.h())).collect();
        let (fd, rep) = solve_fd(&lin, &bc, &flat_guess(&bc), &tight_fd()).unwrap();
        // Linear: the first Newton step is exact, the second confirms it.
        assert_eq!(rep.iterations, 2, "{rep:?}");
        for alg in [Algorithm::F1, Algorithm::F2] {
            let (fpi, _) = solve_fpi(&lin, &bc, &flat_guess(&bc), &tight_fpi(alg)).unwrap();
            let d = max_diff(&fd, &fpi);
            assert!(d < 1e-11, "N = {n}, {alg:?}: FD - FPI = {d:e}");
        }
        errs.push(nodal_error(&fd, &exact));
    }
    // The box scheme is second order: error ratio 4 per halving of h (3.8-4.2 allows the
    // O(h^4) term at N = 20).
    println!("linear nodal errors at N = 20, 40, 80: {errs:?}");
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!((3.8..4.2).contains(&ratio), "errors {errs:?}");
    }
    assert!(errs[2] < 1e-4, "{errs:?}");
}

#[test]
fn burn_second_order_and_fd_equals_fpi() {
    let burn = Burn::standard();
    let mut errs = Vec::new();
    for n in [20, 40, 80] {
        let bc = burn.boundary(0.2, n);
        let exact = burn.exact_nodes(&bc, 4000 / n);
        let (fd, rep) = solve_fd(&burn, &bc, &flat_guess(&bc), &tight_fd()).unwrap();
        println!(
            "burn N = {n}: FD {} iterations, {:.3} ms",
            rep.iterations, rep.wall_ms
        );
        assert!(rep.residual_norm <= 1e-13);
        let e_fd = nodal_error(&fd, &exact);
        for alg in [Algorithm::F1, Algorithm::F2] {
            let (fpi, r) = solve_fpi(&burn, &bc, &flat_guess(&bc), &tight_fpi(alg)).unwrap();
            let d = max_diff(&fd, &fpi);
            assert!(d < 1e-10, "N = {n}, {alg:?}: FD - FPI = {d:e}, {r:?}");
            let e_fpi = nodal_error(&fpi, &exact);
            assert!((e_fpi - e_fd).abs() < 1e-10);
        }
        errs.push(e_fd);
    }
    println!("burn nodal errors at N = 20, 40, 80: {errs:?}");
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!((3.8..4.2).contains(&ratio), "errors {errs:?}");
    }
    assert!(errs[0] < 1e-4, "{errs:?}");
}

#[test]
fn fd_newton_count_from_perturbed_profile() {
    let burn = Burn::standard();
    let bc = burn.boundary(0.2, 40);
    // The exact profile with a smooth perturbation of size 0.3 in every component.
    let guess: Vec<Y> = burn
        .exact_nodes(&bc, 10)
        .iter()
        .enumerate()
        .map(|(i, y)| {
            let s = (i as f64 / 40.0 * std::f64::consts::PI).sin();
            y + Y::from_fn(|k, _| 0.3 * s * (1.0 + 0.1 * k as f64))
        })
        .collect();
    let (_, rep) = solve_fd(&burn, &bc, &guess, &FdOptions::default()).unwrap();
    assert_eq!((rep.iterations, rep.halvings), (3, 0), "{rep:?}");
    assert_eq!(rep.jacobian_evaluations, 40 * rep.iterations);
    // Quadratic convergence: each residual below the square of the previous (times 10).
    for w in rep.history.windows(2).skip(1) {
        assert!(w[1] < 10.0 * w[0] * w[0] + 1e-14, "{:?}", rep.history);
    }
}

/// The blocks of one solve carried to the next with another p(tau_1) (the next junction
/// iteration): the same solution as a fresh solve, its first iteration a chord iteration
/// (one Jacobian pass fewer); on another grid the carry is not used.
#[test]
fn fd_carries_its_blocks_to_a_solve_with_another_p1() {
    use crate::endo::fd::solve_fd_carried;
    let burn = Burn::standard();
    let bc = burn.boundary(0.2, 40);
    let mut carry = None;
    let (y0, _) = solve_fd_carried(&burn, &bc, &flat_guess(&bc), &tight_fd(), &mut carry).unwrap();
    assert!(carry.is_some());
    let mut moved = bc.clone();
    moved.p1 += Half::repeat(1e-4);
    let (fresh, rf) = solve_fd(&burn, &moved, &y0, &tight_fd()).unwrap();
    let (chord, rc) = solve_fd_carried(&burn, &moved, &y0, &tight_fd(), &mut carry).unwrap();
    assert!(
        max_diff(&fresh, &chord) < 1e-10,
        "{}",
        max_diff(&fresh, &chord)
    );
    assert!(
        rc.jacobian_evaluations < rf.jacobian_evaluations,
        "{rc:?} {rf:?}"
    );
    // Another grid: a fresh start (the same work as without a carry).
    let other = burn.boundary(0.2, 30);
    let guess = flat_guess(&other);
    let (_, ro) = solve_fd_carried(&burn, &other, &guess, &tight_fd(), &mut carry).unwrap();
    let (_, rn) = solve_fd(&burn, &other, &guess, &tight_fd()).unwrap();
    assert_eq!(ro.jacobian_evaluations, rn.jacobian_evaluations);
}

/// The burn without its analytic Jacobian: the trait's central-difference default.
struct NoJacobian(Burn);

impl crate::endo::bvp::Rhs for NoJacobian {
    type Memo = ();
    fn rhs(&self, tau: f64, y: &Y) -> Y {
        self.0.rhs(tau, y)
    }
}

#[test]
fn fd_with_difference_jacobian_matches_analytic() {
    use crate::endo::bvp::Rhs;
    let burn = Burn::standard();
    let bc = burn.boundary(0.2, 30);
    let (a, ra) = solve_fd(&burn, &bc, &flat_guess(&bc), &tight_fd()).unwrap();
    let (b, rb) = solve_fd(
        &NoJacobian(burn.clone()),
        &bc,
        &flat_guess(&bc),
        &tight_fd(),
    )
    .unwrap();
    assert!(max_diff(&a, &b) < 1e-12);
    assert_eq!(ra.iterations, rb.iterations);
    let _ = burn.rhs(0.0, &a[0]);
}

/// f = c y with c = 2/h makes the first reduced block singular; a NaN right-hand side is
/// caught before the first iteration.
#[test]
fn fd_reports_singular_blocks_and_non_finite_residuals() {
    struct Scaled(f64);
    impl crate::endo::bvp::Rhs for Scaled {
        type Memo = ();
        fn rhs(&self, _tau: f64, y: &Y) -> Y {
            y * self.0
        }
        fn jacobian(&self, _tau: f64, _y: &Y) -> crate::endo::bvp::Jac {
            crate::endo::bvp::Jac::identity() * self.0
        }
    }
    let bc = linear_bc(10);
    assert!(matches!(
        solve_fd(
            &Scaled(2.0 / bc.h()),
            &bc,
            &flat_guess(&bc),
            &FdOptions::default()
        )
        .unwrap_err(),
        FdError::SingularBlock {
            interval: 1,
            iteration: 1,
            ..
        }
    ));
    assert!(matches!(
        solve_fd(
            &Scaled(f64::NAN),
            &bc,
            &flat_guess(&bc),
            &FdOptions::default()
        )
        .unwrap_err(),
        FdError::NonFiniteResidual { interval: 1, .. }
    ));
}

#[test]
fn fd_reports_non_convergence_with_numbers() {
    let burn = Burn::standard();
    let bc = burn.boundary(0.2, 20);
    let opts = FdOptions {
        max_iterations: 1,
        ..FdOptions::default()
    };
    let guess: Vec<Y> = flat_guess(&bc).iter().map(|y| y * 1.5).collect();
    match solve_fd(&burn, &bc, &guess, &opts) {
        Err(e @ FdError::NotConverged { step, .. }) => {
            let report = e.report().unwrap();
            assert_eq!(report.solver, "fd");
            assert_eq!(report.termination, Termination::MaxIterations);
            assert_eq!(report.iterations, 1);
            assert_eq!(report.history.len(), 2);
            assert_eq!(report.residual, report.history[1]);
            assert!(report.residual > 0.0 && step > 1e-9, "{report:?}");
            assert!(report.rhs_evaluations >= 2 * 20 && report.jacobian_evaluations == 20);
            let message = e.to_string();
            assert!(
                message.contains("in 1 Newton iterations")
                    && message.contains(&format!("residual {:e}", report.residual)),
                "{message}"
            );
            let up = EndoError::from(e.clone());
            assert_eq!(up.report(), Some(report));
        }
        other => panic!("{other:?}"),
    }
    let bad = FdOptions {
        residual_tol: 0.0,
        ..FdOptions::default()
    };
    assert!(matches!(
        solve_fd(&burn, &bc, &guess, &bad),
        Err(FdError::InvalidOption {
            name: "residual_tol",
            ..
        })
    ));
}

const RULES: [Relaxation; 4] = [
    Relaxation::DirectProportion { c: 0.9 },
    Relaxation::SpectralRadius,
    Relaxation::MatrixNorm,
    Relaxation::None,
];

/// (N, rule, K_max, K_min, K_avg, outer iterations) of the first costate sweep for each
/// rule at N = 100, 60, 40 (None when the solve fails), printed as Tables 6.6-6.8.
/// One row of a K table: N, rule, and (K_max, K_min, K_avg, outer iterations).
type KRow = (usize, &'static str, Option<(usize, usize, f64, usize)>);

fn k_table(
    rhs: &dyn crate::endo::bvp::Rhs<Memo = ()>,
    bc_of: impl Fn(usize) -> Boundary,
    base: FpiOptions,
) -> Vec<KRow> {
    let mut table = Vec::new();
    for n in [100, 60, 40] {
        for r in RULES {
            let bc = bc_of(n);
            let opts = FpiOptions { inner: r, ..base };
            let row = match solve_fpi(rhs, &bc, &flat_guess(&bc), &opts) {
                Ok((_, rep)) => {
                    let s = &rep.first_costate_sweep;
                    println!(
                        "N = {n:3} {:18} K_max {:3} K_min {:3} K_avg {:6.2} outer {} inner {} + {} ({:.3} ms)",
                        r.name(),
                        s.k_max,
                        s.k_min,
                        s.k_avg,
                        rep.outer_iterations,
                        rep.inner_state_iterations,
                        rep.inner_costate_iterations,
                        rep.wall_ms
                    );
                    assert_eq!(s.per_node.len(), n);
                    assert!(s.k_avg.is_finite() && s.k_min >= 1 && s.k_max >= s.k_min);
                    Some((
                        s.k_max,
                        s.k_min,
                        (s.k_avg * 100.0).round() / 100.0,
                        rep.outer_iterations,
                    ))
                }
                Err(e) => {
                    println!("N = {n:3} {:18} N/A: {e}", r.name());
                    None
                }
            };
            table.push((n, r.name(), row));
        }
    }
    table
}

/// K statistics of the first costate sweep on the burn (tau1 = 0.2), as Tables 6.6-6.8.
/// This problem is mild ((h/2)|G| <= 2e-3), so every rule converges in a few iterations;
/// the counts are pinned so any change in the inner loop shows.
#[test]
fn burn_k_statistics_pinned() {
    let burn = Burn::standard();
    let table = k_table(&burn, |n| burn.boundary(0.2, n), dissertation());
    let expected = vec![
        (100, "direct-proportion", Some((5, 5, 5.0, 2))),
        (100, "spectral-radius", Some((5, 5, 5.0, 2))),
        (100, "matrix-norm", Some((5, 5, 5.0, 2))),
        (100, "none", Some((5, 5, 5.0, 2))),
        (60, "direct-proportion", Some((5, 5, 5.0, 2))),
        (60, "spectral-radius", Some((5, 5, 5.0, 2))),
        (60, "matrix-norm", Some((5, 5, 5.0, 2))),
        (60, "none", Some((5, 5, 5.0, 2))),
        (40, "direct-proportion", Some((6, 6, 6.0, 2))),
        (40, "spectral-radius", Some((6, 6, 6.0, 2))),
        (40, "matrix-norm", Some((6, 6, 6.0, 2))),
        (40, "none", Some((6, 6, 6.0, 2))),
    ];
    assert_eq!(table, expected);
}

/// The same table on a problem whose costate fixed points are stiff (d = 100, tau1 = 1:
/// (h/2) 100 = 0.5, 0.83, 1.25 at N = 100, 60, 40), so that, as in Tables 6.7-6.8, the
/// original iteration fails on the coarse grid and the relaxations differ.
#[test]
fn stiff_k_statistics_pinned() {
    let lin = Linear::stiff_costate();
    let table = k_table(&lin, linear_bc, dissertation());
    // MatrixNorm is exact in two iterations (G is diagonal); SpectralRadius tunes its
    // scalar theta to the stiff mode and is slow on the others; DirectProportion is the
    // original iteration while that contracts faster than c = 0.9 and rescues it at N = 40,
    // where the original iteration fails at node 39 (the first costate node), as in
    // Table 6.8.
    let expected = vec![
        (100, "direct-proportion", Some((42, 5, 9.6, 17))),
        (100, "spectral-radius", Some((24, 24, 24.0, 17))),
        (100, "matrix-norm", Some((2, 2, 2.0, 17))),
        (100, "none", Some((42, 5, 9.6, 17))),
        (60, "direct-proportion", Some((160, 6, 22.28, 17))),
        (60, "spectral-radius", Some((33, 33, 33.0, 17))),
        (60, "matrix-norm", Some((2, 2, 2.0, 17))),
        (60, "none", Some((160, 6, 22.28, 17))),
        (40, "direct-proportion", Some((234, 14, 55.0, 16))),
        (40, "spectral-radius", Some((45, 45, 45.0, 16))),
        (40, "matrix-norm", Some((2, 2, 2.0, 16))),
        (40, "none", None),
    ];
    assert_eq!(table, expected);
    let plain = FpiOptions {
        inner: Relaxation::None,
        ..dissertation()
    };
    let bc = linear_bc(40);
    match solve_fpi(&lin, &bc, &flat_guess(&bc), &plain) {
        Err(FpiError::NodeNotConverged {
            sweep: Sweep::Costate,
            node: 39,
            outer_iteration: 1,
            iterations: 300,
            residual,
            report,
        }) => {
            assert!(residual > 1.0);
            assert_eq!(
                (report.iterations, report.termination),
                (0, Termination::InnerFailed)
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn matrix_norm_converges_where_plain_iteration_fails() {
    // Stiff mode a = -50 at N = 20, tau1 = 1: (h/2) 50 = 1.25 > 1.
    let lin = Linear::stiff();
    let bc = linear_bc(20);
    let plain = FpiOptions {
        inner: Relaxation::None,
        ..dissertation()
    };
    match solve_fpi(&lin, &bc, &flat_guess(&bc), &plain) {
        Err(FpiError::NodeNotConverged {
            sweep: Sweep::State,
            node: 1,
            outer_iteration: 1,
            iterations,
            residual,
            ..
        }) => assert!(iterations <= 300 && (residual.is_nan() || residual > 1e-13)),
        other => panic!("{other:?}"),
    }
    let (fd, _) = solve_fd(&lin, &bc, &flat_guess(&bc), &tight_fd()).unwrap();
    for inner in [Relaxation::MatrixNorm, Relaxation::SpectralRadius] {
        for alg in [Algorithm::F1, Algorithm::F2] {
            let opts = FpiOptions {
                inner,
                ..tight_fpi(alg)
            };
            let (y, rep) = solve_fpi(&lin, &bc, &flat_guess(&bc), &opts).unwrap();
            assert!(max_diff(&y, &fd) < 1e-10, "{inner:?} {alg:?}");
            assert_eq!(rep.fallbacks, 0);
        }
    }
}

/// The outer loop on the stiff-costate problem (N = 60, MatrixNorm inner) under each outer
/// rule and both algorithms: (outer iterations, total inner iterations) pinned.
#[test]
fn outer_rules_pinned() {
    let lin = Linear::stiff_costate();
    let bc = linear_bc(60);
    let (fd, _) = solve_fd(&lin, &bc, &flat_guess(&bc), &tight_fd()).unwrap();
    let mut got = Vec::new();
    for alg in [Algorithm::F1, Algorithm::F2] {
        for outer in [
            Relaxation::None,
            Relaxation::Constant { theta: 0.8 },
            Relaxation::DirectProportion { c: 0.9 },
        ] {
            let opts = FpiOptions {
                algorithm: alg,
                outer,
                ..dissertation()
            };
            let (y, rep) = solve_fpi(&lin, &bc, &flat_guess(&bc), &opts).unwrap();
            println!(
                "{alg:?} outer {:18} outer its {} inner {} + {} ({:.3} ms)",
                outer.name(),
                rep.outer_iterations,
                rep.inner_state_iterations,
                rep.inner_costate_iterations,
                rep.wall_ms
            );
            assert!(
                max_diff(&y, &fd) < 1e-9,
                "{alg:?} {outer:?}: {}",
                max_diff(&y, &fd)
            );
            got.push((
                rep.outer_iterations,
                rep.inner_state_iterations + rep.inner_costate_iterations,
            ));
        }
    }
    // DirectProportion reduces to kappa = 1 here (the outer map contracts faster than c).
    assert_eq!(
        got,
        vec![
            (17, 4067),
            (20, 4789),
            (17, 4067),
            (16, 3954),
            (20, 4884),
            (16, 3954)
        ]
    );
}

#[test]
fn fpi_validates_options_and_reports_outer_failure() {
    let burn = Burn::standard();
    let bc = burn.boundary(0.2, 10);
    let g = flat_guess(&bc);
    let outer_sr = FpiOptions {
        outer: Relaxation::MatrixNorm,
        ..FpiOptions::default()
    };
    assert!(matches!(
        solve_fpi(&burn, &bc, &g, &outer_sr),
        Err(FpiError::InnerOnlyRelaxation { .. })
    ));
    let bad_c = FpiOptions {
        inner: Relaxation::DirectProportion { c: 1.5 },
        ..FpiOptions::default()
    };
    assert!(matches!(
        solve_fpi(&burn, &bc, &g, &bad_c),
        Err(FpiError::InvalidOption { name: "inner", .. })
    ));
    let one = FpiOptions {
        max_outer: 1,
        ..FpiOptions::default()
    };
    match solve_fpi(&burn, &bc, &g, &one) {
        Err(e @ FpiError::OuterNotConverged { .. }) => {
            let report = e.report().unwrap();
            assert_eq!(report.solver, "fpi");
            assert_eq!(report.termination, Termination::MaxIterations);
            assert_eq!(report.iterations, 1);
            assert!(
                report.residual.is_finite() && report.residual > 0.0,
                "{report:?}"
            );
            assert!(report.rhs_evaluations > 0 && report.jacobian_evaluations > 0);
            let message = e.to_string();
            assert!(
                message.contains("in 1 iterations")
                    && message.contains(&format!("residual {:e}", report.residual)),
                "{message}"
            );
            let up = EndoError::from(e.clone());
            assert_eq!(up.report(), Some(report));
        }
        other => panic!("{other:?}"),
    }
    let few = FpiOptions {
        max_inner: 2,
        ..dissertation()
    };
    assert!(matches!(
        solve_fpi(&burn, &bc, &g, &few),
        Err(FpiError::NodeNotConverged {
            sweep: Sweep::Costate,
            node: 9,
            iterations: 2,
            ..
        })
    ));
    for (name, opts) in [
        (
            "inner_forcing",
            FpiOptions {
                inner_forcing: 1.0,
                ..FpiOptions::default()
            },
        ),
        (
            "outer_reduction",
            FpiOptions {
                outer_reduction: -0.1,
                ..FpiOptions::default()
            },
        ),
    ] {
        match solve_fpi(&burn, &bc, &g, &opts) {
            Err(FpiError::InvalidOption { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
    }
    let _ = (join, split, ThetaUpdate::FirstIteration);
}

/// The project's options beyond the dissertation on the stiff-costate problem: the
/// full-matrix nodal fallback turns the plain iteration's failure at N = 40 (node 39, see
/// `stiff_k_statistics_pinned`) into a solution, Anderson mixing of the outer loop cuts the
/// outer iterations, and the defaults (full-matrix Theta with stored G, inexact inner
/// loops) need the fewest nodal evaluations. All agree with FD; counts pinned as (outer
/// iterations, nodes by the fallback, nodal evaluations).
#[test]
fn anderson_and_full_matrix_fallback_pinned() {
    let lin = Linear::stiff_costate();
    let mut got = Vec::new();
    let default_with = |inner| FpiOptions {
        inner,
        ..FpiOptions::default()
    };
    for n in [40, 60] {
        let bc = linear_bc(n);
        let (fd, _) = solve_fd(&lin, &bc, &flat_guess(&bc), &tight_fd()).unwrap();
        for (name, opts) in [
            (
                "dissertation, none",
                FpiOptions {
                    inner: Relaxation::None,
                    ..dissertation()
                },
            ),
            ("dissertation, matrix norm", dissertation()),
            (
                "Anderson + fallback, none",
                FpiOptions {
                    inner: Relaxation::None,
                    outer_anderson: 6,
                    newton_fallback: true,
                    ..dissertation()
                },
            ),
            // G is diagonal here, so MatrixNorm is as exact as FullMatrix.
            ("default, matrix norm", default_with(Relaxation::MatrixNorm)),
            ("default", FpiOptions::default()),
        ] {
            match solve_fpi(&lin, &bc, &flat_guess(&bc), &opts) {
                Ok((y, rep)) => {
                    let evals = rep.inner_state_iterations + rep.inner_costate_iterations;
                    println!(
                        "N = {n} {name}: outer {} newton nodes {} restarts {} nodal evaluations \
                         {evals} jacobians {}",
                        rep.outer_iterations,
                        rep.newton_nodes,
                        rep.anderson_restarts,
                        rep.jacobian_evaluations
                    );
                    // The inexact inner loops leave at most ~inner_forcing r in the last
                    // sweep, far below the outer tolerance 1e-10 at the end.
                    assert!(max_diff(&y, &fd) < 1e-9, "N = {n} {name}");
                    got.push(Some((rep.outer_iterations, rep.newton_nodes, evals)));
                }
                Err(e) => {
                    println!("N = {n} {name}: {e}");
                    got.push(None);
                }
            }
        }
    }
    assert_eq!(
        got,
        vec![
            None,
            Some((16, 0, 2560)),
            Some((8, 267, 11602)),
            Some((10, 0, 1530)),
            Some((10, 0, 1530)),
            Some((17, 0, 23762)),
            Some((17, 0, 4067)),
            Some((9, 0, 27865)),
            Some((10, 0, 2312)),
            Some((10, 0, 2312)),
        ]
    );
}
