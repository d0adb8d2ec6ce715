//! Anderson mixing of the FPI outer loop (an option of [`super::fpi::FpiOptions`]; not in
//! the dissertation).
//!
//! The outer loop of Algorithm F1 is the fixed-point iteration x = xi(theta(x)) of
//! Eq. 5.21, relaxed by Eq. 5.14 / 5.23 with a scalar kappa (F2: Eq. 5.28). A scalar kappa
//! contracts only if every eigenvalue lambda of D_x (Eq. 5.22) gives
//! |1 + kappa (lambda - 1)| < 1, and converges at the rate of the worst mode. The
//! atmospheric problem has modes near lambda = 1 (on ch6-m4 the lift-off yaw of the primer
//! creeps by about 5e-4 rad per iteration) next to modes with lambda < -1 (kappa = 1 then
//! cycles), so no kappa is fast. Anderson mixing (type II, depth m) keeps the last m
//! differences of iterates dZ and residuals dR, r = f(z) - z, and steps
//!
//!   z^{j+1} = z^j + kappa r^j - (dZ + kappa dR) gamma,  gamma = argmin |r^j - dR gamma|_2,
//!
//! a multisecant quasi-Newton step that needs no derivative. The fixed point is that of
//! Eq. 5.21; with no history (or depth 0) the step is Eq. 5.14 exactly.

use super::bvp::Half;
use nalgebra::{DMatrix, DVector};
use std::collections::VecDeque;

/// Singular values below this fraction of the largest are dropped in the least-squares
/// problem for gamma (the differences become nearly collinear near convergence).
const RCOND: f64 = 1e-12;

/// Anderson mixing over profiles of nodes (`Half` per node).
#[derive(Debug, Clone, Default)]
pub struct Anderson {
    depth: usize,
    /// The last iterate and its residual, from which the next differences are formed.
    last: Option<(DVector<f64>, DVector<f64>)>,
    /// Differences of consecutive iterates and of their residuals, oldest first.
    dz: VecDeque<DVector<f64>>,
    dr: VecDeque<DVector<f64>>,
}

fn flat(v: &[Half]) -> DVector<f64> {
    DVector::from_iterator(6 * v.len(), v.iter().flat_map(|h| h.iter().copied()))
}

impl Anderson {
    /// Mixing over the last `depth` differences (0: the plain Eq. 5.14).
    pub fn new(depth: usize) -> Self {
        Self {
            depth,
            ..Self::default()
        }
    }

    /// The depth given to [`Anderson::new`].
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// The differences held (at most the depth).
    pub fn len(&self) -> usize {
        self.dz.len()
    }

    /// Whether no differences are held.
    pub fn is_empty(&self) -> bool {
        self.dz.is_empty()
    }

    /// Forget the history: the next step is the plain one.
    pub fn reset(&mut self) {
        self.last = None;
        self.dz.clear();
        self.dr.clear();
    }

    /// Keep the differences but not the last iterate: the next iterate belongs to a
    /// neighbouring problem (another boundary value, say), whose map has nearly the same
    /// Jacobian but another offset, so its residual must not be differenced against the
    /// old one. The secant information of the old problem then starts the new one.
    pub fn new_problem(&mut self) {
        self.last = None;
    }

    /// The next iterate from z^j and f(z^j) with mixing parameter `kappa`. Falls back to
    /// the plain step when the least-squares problem has no finite solution.
    pub fn next(&mut self, z: &[Half], fz: &[Half], kappa: f64) -> Vec<Half> {
        let zv = flat(z);
        let rv = flat(fz) - &zv;
        let plain = &zv + &rv * kappa;
        if let Some((lz, lr)) = self.last.take() {
            if lz.len() == zv.len() && self.depth > 0 {
                self.dz.push_back(&zv - lz);
                self.dr.push_back(&rv - lr);
            }
        }
        while self.dz.len() > self.depth || self.dz.front().is_some_and(|d| d.len() != zv.len()) {
            self.dz.pop_front();
            self.dr.pop_front();
        }
        self.last = Some((zv, rv.clone()));
        let m = self.dz.len();
        let mut next = plain.clone();
        if m > 0 {
            let mut dr = DMatrix::zeros(rv.len(), m);
            let mut dz = DMatrix::zeros(rv.len(), m);
            for j in 0..m {
                dr.set_column(j, &self.dr[j]);
                dz.set_column(j, &self.dz[j]);
            }
            if let Some(gamma) = least_squares(&dr, &rv) {
                next = &plain - (dz + dr * kappa) * gamma;
            }
        }
        if !next.iter().all(|v| v.is_finite()) {
            next = plain;
        }
        next.as_slice()
            .chunks(6)
            .map(Half::from_column_slice)
            .collect()
    }
}

/// min |A gamma - b| for a tall A (n x m, m <= depth), singular values below RCOND times
/// the largest dropped: A = Q R (Householder), then the truncated SVD of the m x m R on
/// Q^T b. The same solution as the truncated SVD of A itself (the singular values and
/// right vectors of R are those of A), for about a third of the work at n = 1212, m = 10.
fn least_squares(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    let qr = a.clone().qr();
    let mut qtb = b.clone();
    qr.q_tr_mul(&mut qtb);
    let m = a.ncols();
    let r = qr.r();
    let svd = r.svd(true, true);
    let tol = RCOND * svd.singular_values.max();
    svd.solve(&qtb.rows(0, m).into_owned(), tol).ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// A linear outer map f(z) = A z + b on two nodes with the spectrum of the atmospheric
    /// problem: a slow mode (0.999), a mode below -1 (-1.5, kappa = 1 diverges) and fast
    /// ones.
    fn map() -> (DMatrix<f64>, DVector<f64>) {
        let diag = [
            0.999, -1.5, 0.3, 0.1, -0.2, 0.5, 0.0, 0.05, -0.4, 0.7, 0.2, 0.6,
        ];
        let mut a = DMatrix::from_diagonal(&DVector::from_column_slice(&diag));
        // Couple the modes so that no diagonal rule sees them separately.
        let q = DMatrix::from_fn(12, 12, |i, j| ((i * 7 + j * 3) % 5) as f64 * 0.05)
            + DMatrix::identity(12, 12);
        let qi = q.clone().try_inverse().unwrap();
        a = &q * a * qi;
        let b = DVector::from_fn(12, |i, _| 1.0 + i as f64);
        (a, b)
    }

    fn apply(a: &DMatrix<f64>, b: &DVector<f64>, z: &[Half]) -> Vec<Half> {
        let v = a * flat(z) + b;
        v.as_slice()
            .chunks(6)
            .map(Half::from_column_slice)
            .collect()
    }

    /// The QR route gives the truncated-SVD least-squares solution of the tall matrix
    /// itself, full rank and rank deficient (a repeated column: the minimum-norm solution),
    /// to 1e-12 relative.
    #[test]
    fn least_squares_equals_the_svd_of_the_tall_matrix() {
        let a = DMatrix::from_fn(60, 5, |i, j| {
            ((i * 13 + j * 7) % 11) as f64 - 5.0 + 0.1 * j as f64
        });
        let b = DVector::from_fn(60, |i, _| (i as f64 * 0.37).sin());
        let mut deficient = a.clone();
        let c1 = a.column(1).into_owned();
        deficient.set_column(3, &c1);
        for a in [a, deficient] {
            let svd = a.clone().svd(true, true);
            let tol = RCOND * svd.singular_values.max();
            let want = svd.solve(&b, tol).unwrap();
            let got = least_squares(&a, &b).unwrap();
            assert!(
                (&got - &want).norm() <= 1e-12 * want.norm(),
                "{got} vs {want}"
            );
        }
    }

    #[test]
    fn depth_zero_is_eq_5_14() {
        let (a, b) = map();
        let z = vec![Half::repeat(0.3), Half::repeat(-0.1)];
        let fz = apply(&a, &b, &z);
        let next = Anderson::new(0).next(&z, &fz, 0.4);
        for (k, n) in next.iter().enumerate() {
            assert!((n - (z[k] + (fz[k] - z[k]) * 0.4)).amax() < 1e-15);
        }
    }

    /// The plain Eq. 5.14 needs kappa < 0.8 for the mode -1.5 (|1 + kappa (-2.5)| < 1), and
    /// then contracts the slow mode by only 1 - 0.001 kappa per iteration: 2000 iterations
    /// leave it far from converged. Anderson of depth 12 (the dimension) behaves like a
    /// secant method on the whole space; depth 6 restarts but still converges. Counts
    /// pinned.
    #[test]
    fn anderson_solves_slow_and_oscillating_modes() {
        let (a, b) = map();
        let exact = (DMatrix::identity(12, 12) - &a).lu().solve(&b).unwrap();
        let err = |z: &[Half]| (flat(z) - &exact).amax();
        let run = |depth: usize, kappa: f64, max: usize| {
            let mut acc = Anderson::new(depth);
            let mut z = vec![Half::zeros(); 2];
            for j in 0..max {
                if err(&z) < 1e-8 {
                    return j;
                }
                let fz = apply(&a, &b, &z);
                z = acc.next(&z, &fz, kappa);
            }
            max
        };
        assert_eq!(
            run(0, 0.7, 2000),
            2000,
            "plain Eq. 5.14 is far from converged"
        );
        let (n12, n6) = (run(12, 1.0, 2000), run(6, 1.0, 2000));
        println!("Anderson depth 12: {n12} iterations, depth 6: {n6}");
        assert_eq!((n12, n6), (13, 29));
    }

    /// A neighbouring problem, f'(z) = A z + b', started from the solution of f: the
    /// differences kept from f (same A) make the first steps on f' secant steps, where a
    /// fresh history starts over with plain steps. Counts pinned (carried: 16 with the SVD
    /// of the tall matrix, 15 by the QR route of [`least_squares`]: rounding).
    #[test]
    fn differences_carry_over_to_a_neighbouring_problem() {
        let (a, b) = map();
        let b2 = &b + DVector::from_fn(12, |i, _| 0.01 * (i as f64 - 5.0));
        let solve = |acc: &mut Anderson, b: &DVector<f64>, z0: Vec<Half>| {
            let exact = (DMatrix::identity(12, 12) - &a).lu().solve(b).unwrap();
            let mut z = z0;
            for j in 0..500 {
                if (flat(&z) - &exact).amax() < 1e-8 {
                    return (z, j);
                }
                let fz = apply(&a, b, &z);
                z = acc.next(&z, &fz, 1.0);
            }
            (z, 500)
        };
        let mut acc = Anderson::new(6);
        let (z1, first) = solve(&mut acc, &b, vec![Half::zeros(); 2]);
        let mut kept = acc.clone();
        kept.new_problem();
        assert_eq!(kept.len(), 6);
        let (_, carried) = solve(&mut kept, &b2, z1.clone());
        let (_, fresh) = solve(&mut Anderson::new(6), &b2, z1);
        println!("first {first}, then carried {carried}, fresh {fresh}");
        assert_eq!((first, carried, fresh), (29, 15, 27));
    }
}
