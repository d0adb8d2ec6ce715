//! The nodal iteration with the full-matrix Theta and stored G
//! ([`Relaxation::FullMatrix`], [`ThetaUpdate::Reuse`]) on a nonlinear map in R^6 whose
//! Jacobian has eigenvalues on both sides of 1 (as at the atmospheric nodes where p_V
//! nearly parallels V_r), so that the plain iteration diverges. Evaluation and Jacobian
//! counts pinned.

use crate::endo::bvp::Half;
use crate::endo::nodal::{iterate, NodeSettings, SweepCount, ThetaUpdate, REUSE_RATIO};
use crate::endo::relax::{Mat6, Relaxation};
use std::cell::Cell;

/// g(z) = b + A z + q (z .* z), G = A + 2 q diag(z); A has eigenvalues 3, 0.5, -0.4,
/// 0.2, 0.1, 0 (coupled).
fn map() -> (Half, Mat6, f64) {
    let mut a = Mat6::from_diagonal(&Half::from([3.0, 0.5, -0.4, 0.2, 0.1, 0.0]));
    a[(0, 1)] = 0.3;
    a[(2, 0)] = 0.2;
    a[(4, 3)] = -0.1;
    (Half::from([0.1, -0.2, 0.3, 0.05, 0.0, 1.0]), a, 0.05)
}

fn settings(update: ThetaUpdate) -> NodeSettings {
    NodeSettings {
        relax: Relaxation::FullMatrix,
        update,
        tol: 1e-13,
        max_iter: 300,
        newton_fallback: false,
    }
}

/// Solve from z0 with `slot`; returns (z, K, Jacobians taken).
fn solve(z0: Half, update: ThetaUpdate, slot: &mut Option<Mat6>) -> (Half, usize, usize) {
    let (b, a, q) = map();
    let jacobians = Cell::new(0);
    let g = |z: &Half, need: bool| {
        let gz = b + a * z + z.component_mul(z) * q;
        let jac = if need {
            jacobians.set(jacobians.get() + 1);
            a + Mat6::from_diagonal(&(z * (2.0 * q)))
        } else {
            Mat6::zeros()
        };
        (gz, jac)
    };
    let mut count = SweepCount::default();
    let (z, k) = iterate(g, z0, z0, &settings(update), slot, &mut count).expect("converges");
    let (gz, _) = g(&z, false);
    assert!(
        (gz - z).amax() < 1e-12,
        "fixed point: {:e}",
        (gz - z).amax()
    );
    (z, k, jacobians.get())
}

#[test]
fn full_matrix_theta_with_stored_jacobian() {
    let z0 = Half::from([-0.2, 0.0, 0.3, 0.1, 0.0, 1.0]);
    // Newton (G at every iterate): quadratic, one Jacobian per evaluation.
    let (star, k_newton, j_newton) = solve(z0, ThetaUpdate::EveryIteration, &mut None);
    // Reuse from an empty slot: G at z0 only, then the chord iteration (linear at the
    // rate |(I - G0)^{-1} (G - G0)|, below REUSE_RATIO from this start).
    let mut slot = None;
    let (z, k_first, j_first) = solve(z0, ThetaUpdate::Reuse, &mut slot);
    assert!((z - star).amax() < 1e-12);
    assert!(slot.is_some());
    // A second solve from a nearby start with the stored G: no Jacobian at all.
    let near = star + Half::repeat(1e-4);
    let (_, k_again, j_again) = solve(near, ThetaUpdate::Reuse, &mut slot);
    // A stored G of the wrong map (zero: the plain iteration, which diverges along the
    // eigenvalue 3): the first step raises the residual, so the iteration goes back to
    // z0, takes G there and goes on as from an empty slot.
    let mut wrong = Some(Mat6::zeros());
    let (_, k_wrong, j_wrong) = solve(z0, ThetaUpdate::Reuse, &mut wrong);
    println!(
        "Newton K {k_newton} ({j_newton} G); reuse K {k_first} ({j_first} G), again {k_again} \
         ({j_again} G), from a wrong G {k_wrong} ({j_wrong} G); REUSE_RATIO {REUSE_RATIO}"
    );
    // The wrong start costs two evaluations more than the empty slot: the rejected step
    // and the evaluation at z0 that takes G.
    assert_eq!(
        [k_newton, j_newton, k_first, j_first, k_again, j_again, k_wrong, j_wrong],
        [5, 5, 12, 1, 9, 0, 14, 1]
    );
}
