//! Anderson mixing (type II, depth m) of a fixed-point iteration z = f(z): the one mixer of
//! the crate, used by the FPI outer loop (Eq. 5.14 / 5.28) and the junction iteration
//! (Eq. 5.1). Not in the dissertation.
//!
//! The mixer keeps the last m differences of iterates dZ and of residuals dR, r = f(z) - z,
//! and steps
//!
//!   z^{j+1} = z^j + kappa r^j - (dZ + kappa dR) gamma,  gamma = argmin |r^j - dR gamma|_2,
//!
//! a multisecant quasi-Newton step that needs no derivative; with no history (or depth 0)
//! it is the plain relaxation z + kappa r exactly. On a linear map of dimension n with
//! depth >= n it is a secant method on the whole space: it reaches the fixed point in about
//! n + 1 steps.
//!
//! The differences are secant information on the map's Jacobian, so they can outlive one
//! solve: [`Mixer::new_problem`] keeps them for a neighbouring map (another boundary
//! value, the next guidance cycle) and [`Mixer::seed`] / [`Mixer::secant_pairs`] hand them
//! from one mixer to the next; [`Mixer::drop_carried`] forgets them when they no longer
//! describe the map.
//!
//! How gamma is found, with which regularisation, is a parameter ([`LeastSquares`]): the
//! differences become nearly collinear near convergence, and the two callers cut them off
//! differently (see there why).

use nalgebra::{DMatrix, DVector};
use std::collections::VecDeque;

/// One secant pair: a difference of iterates and the difference of their residuals.
pub type Pair = (DVector<f64>, DVector<f64>);

/// How the least-squares problem min |r - dR gamma|_2 is solved and regularised: singular
/// directions of dR below a cut-off are dropped (the minimum-norm truncated-SVD solution),
/// so that a degenerate difference (a repeated or vanishing column) does not blow gamma up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LeastSquares {
    /// Singular values below `rcond` times the largest dropped: scale-free. dR = Q R
    /// (Householder), then the truncated SVD of the m x m R on Q^T r (the same solution as
    /// the truncated SVD of dR, whose singular values and right vectors are those of R, for
    /// about a third of the work at n = 1212, m = 10); the correction is evaluated as one
    /// product (dZ + kappa dR) gamma. The FPI outer loop uses it ([`FPI`]): its differences
    /// are whole profiles (6N numbers) whose size shrinks with the outer residual from 1e-1
    /// to 1e-9 and below, so only a relative cut-off keeps the secant information at every
    /// scale, and the tall matrix makes the QR route pay.
    Relative { rcond: f64 },
    /// Singular values at most `cutoff` dropped (an absolute floor), by the SVD of dR
    /// itself; the correction evaluated as dZ gamma + kappa (dR gamma). The junction
    /// iteration uses it ([`JUNCTION`]): its differences are 6-vectors x(tau_1) in the
    /// units of Sec. 3.2, and once the jumps are near 1e-12 (far below the junction
    /// tolerance 1e-9) their secant directions are rounding noise; the absolute floor drops
    /// them and the step falls back towards the plain Eq. 5.1. On 6 rows the QR route
    /// saves nothing.
    Absolute { cutoff: f64 },
}

/// The FPI outer loop's regularisation (see [`LeastSquares::Relative`]).
pub const FPI: LeastSquares = LeastSquares::Relative { rcond: 1e-12 };
/// The junction iteration's regularisation (see [`LeastSquares::Absolute`]).
pub const JUNCTION: LeastSquares = LeastSquares::Absolute { cutoff: 1e-12 };

impl LeastSquares {
    /// gamma = argmin |b - a gamma|_2, truncated as the variant says; `None` when the
    /// solve fails.
    fn solve(&self, a: &DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
        match *self {
            LeastSquares::Relative { rcond } => {
                let qr = a.clone().qr();
                let mut qtb = b.clone();
                qr.q_tr_mul(&mut qtb);
                let m = a.ncols();
                let svd = qr.r().svd(true, true);
                let tol = rcond * svd.singular_values.max();
                svd.solve(&qtb.rows(0, m).into_owned(), tol).ok()
            }
            LeastSquares::Absolute { cutoff } => a.clone().svd(true, true).solve(b, cutoff).ok(),
        }
    }

    /// The correction (dZ + kappa dR) gamma, evaluated in the variant's order.
    fn correction(
        &self,
        dz: DMatrix<f64>,
        dr: DMatrix<f64>,
        gamma: &DVector<f64>,
        kappa: f64,
    ) -> DVector<f64> {
        match self {
            LeastSquares::Relative { .. } => (dz + dr * kappa) * gamma,
            LeastSquares::Absolute { .. } => {
                let corr_z = &dz * gamma;
                let corr_r = &dr * gamma;
                &corr_z + &corr_r * kappa
            }
        }
    }
}

/// Anderson mixing over the last `depth` secant pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct Mixer {
    depth: usize,
    least_squares: LeastSquares,
    /// The last iterate and its residual, from which the next pair is formed.
    last: Option<(DVector<f64>, DVector<f64>)>,
    /// Secant pairs (dz, dr), oldest first; at most `depth`.
    pairs: VecDeque<Pair>,
    /// How many of the oldest pairs were carried from an earlier problem.
    carried: usize,
}

impl Mixer {
    /// Mixing over the last `depth` differences (0: the plain relaxation), gamma by
    /// `least_squares`.
    pub fn new(depth: usize, least_squares: LeastSquares) -> Self {
        Self {
            depth,
            least_squares,
            last: None,
            pairs: VecDeque::new(),
            carried: 0,
        }
    }

    /// The depth given to [`Mixer::new`].
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// The pairs held (at most the depth).
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Whether no pairs are held.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// Forget the history: the next step is the plain one.
    pub fn reset(&mut self) {
        self.last = None;
        self.pairs.clear();
        self.carried = 0;
    }

    /// Keep the pairs but not the last iterate: the next iterate belongs to a neighbouring
    /// problem (another boundary value, say), whose map has nearly the same Jacobian but
    /// another offset, so its residual must not be differenced against the old one. The
    /// pairs of the old problem, now carried, start the new one.
    pub fn new_problem(&mut self) {
        self.last = None;
        self.carried = self.pairs.len();
    }

    /// Start a new problem from the pairs of an earlier solve (the newest `depth` of them),
    /// carried, before any of this mixer's own.
    pub fn seed(&mut self, pairs: impl IntoIterator<Item = Pair>) {
        self.reset();
        self.pairs.extend(pairs);
        self.trim(None);
        self.carried = self.pairs.len();
    }

    /// Forget the carried pairs (they no longer describe the map); keep this problem's own.
    pub fn drop_carried(&mut self) {
        self.pairs.drain(..self.carried);
        self.carried = 0;
    }

    /// The pairs held (carried and own, oldest first) and the one the iterate `z` with map
    /// value `fz` would add, the newest `depth` of them: the secant information for the
    /// next solve of a nearby map.
    pub fn secant_pairs(&self, z: &DVector<f64>, fz: &DVector<f64>) -> Vec<Pair> {
        let mut all: Vec<Pair> = self.pairs.iter().cloned().collect();
        if let Some((lz, lr)) = &self.last {
            if lz.len() == z.len() {
                let r = fz - z;
                all.push((z - lz, r - lr));
            }
        }
        let skip = all.len().saturating_sub(self.depth);
        all.drain(..skip);
        all
    }

    /// Drop the oldest pairs beyond the depth, and those of another dimension than `n`.
    fn trim(&mut self, n: Option<usize>) {
        while self.pairs.len() > self.depth
            || n.is_some_and(|n| self.pairs.front().is_some_and(|(d, _)| d.len() != n))
        {
            self.pairs.pop_front();
            self.carried = self.carried.saturating_sub(1);
        }
    }

    /// The next iterate from z^j and f(z^j) with mixing parameter `kappa`. Falls back to
    /// the plain step z + kappa (f(z) - z) when the least-squares problem has no finite
    /// solution.
    pub fn next(&mut self, z: &DVector<f64>, fz: &DVector<f64>, kappa: f64) -> DVector<f64> {
        let r = fz - z;
        let plain = z + &r * kappa;
        if let Some((lz, lr)) = self.last.take() {
            if lz.len() == z.len() && self.depth > 0 {
                self.pairs.push_back((z - lz, &r - lr));
            }
        }
        self.trim(Some(z.len()));
        let m = self.pairs.len();
        let mut next = None;
        if m > 0 {
            let mut dr = DMatrix::zeros(r.len(), m);
            let mut dz = DMatrix::zeros(r.len(), m);
            for (j, (pz, pr)) in self.pairs.iter().enumerate() {
                dr.set_column(j, pr);
                dz.set_column(j, pz);
            }
            if let Some(gamma) = self.least_squares.solve(&dr, &r) {
                next = Some(&plain - self.least_squares.correction(dz, dr, &gamma, kappa));
            }
        }
        self.last = Some((z.clone(), r));
        match next {
            Some(n) if n.iter().all(|v| v.is_finite()) => n,
            _ => plain,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A linear map f(z) = A z + b in 12 dimensions with the spectrum of the atmospheric
    /// outer loop: a slow mode (0.999), a mode below -1 (-1.5, kappa = 1 diverges) and fast
    /// ones, coupled so that no diagonal rule sees them separately.
    fn map() -> (DMatrix<f64>, DVector<f64>) {
        let diag = [
            0.999, -1.5, 0.3, 0.1, -0.2, 0.5, 0.0, 0.05, -0.4, 0.7, 0.2, 0.6,
        ];
        let q = DMatrix::from_fn(12, 12, |i, j| ((i * 7 + j * 3) % 5) as f64 * 0.05)
            + DMatrix::identity(12, 12);
        let qi = q.clone().try_inverse().unwrap();
        let a = &q * DMatrix::from_diagonal(&DVector::from_column_slice(&diag)) * qi;
        let b = DVector::from_fn(12, |i, _| 1.0 + i as f64);
        (a, b)
    }

    /// Steps of `mixer` on z -> A z + b from z0 until |z - z*|_inf < tol (at most `max`).
    fn run(
        mixer: &mut Mixer,
        (a, b): (&DMatrix<f64>, &DVector<f64>),
        z0: DVector<f64>,
        kappa: f64,
        (tol, max): (f64, usize),
    ) -> (DVector<f64>, usize) {
        let n = b.len();
        let exact = (DMatrix::identity(n, n) - a).lu().solve(b).unwrap();
        let mut z = z0;
        for j in 0..max {
            if (&z - &exact).amax() < tol {
                return (z, j);
            }
            let fz = a * &z + b;
            z = mixer.next(&z, &fz, kappa);
        }
        (z, max)
    }

    /// The QR route gives the truncated-SVD least-squares solution of the tall matrix
    /// itself, full rank and rank deficient (a repeated column: the minimum-norm solution),
    /// to 1e-12 relative.
    #[test]
    fn relative_qr_equals_the_svd_of_the_tall_matrix() {
        let a = DMatrix::from_fn(60, 5, |i, j| {
            ((i * 13 + j * 7) % 11) as f64 - 5.0 + 0.1 * j as f64
        });
        let b = DVector::from_fn(60, |i, _| (i as f64 * 0.37).sin());
        let mut deficient = a.clone();
        let c1 = a.column(1).into_owned();
        deficient.set_column(3, &c1);
        for a in [a, deficient] {
            let svd = a.clone().svd(true, true);
            let want = svd.solve(&b, 1e-12 * svd.singular_values.max()).unwrap();
            let got = FPI.solve(&a, &b).unwrap();
            assert!(
                (&got - &want).norm() <= 1e-12 * want.norm(),
                "{got} vs {want}"
            );
        }
    }

    /// A degenerate difference (a pair repeated, so dR has two equal columns) is cut off by
    /// either regularisation: gamma is the minimum-norm solution, finite and split evenly
    /// between the two columns, and the step stays the secant step of the one direction.
    #[test]
    fn the_regularisation_drops_a_degenerate_difference() {
        let d = DVector::from_column_slice(&[1.0, 2.0, 0.5, -1.0, 0.0, 3.0]);
        let dr = DMatrix::from_columns(&[d.clone(), d.clone()]);
        let r = &d * 0.8;
        for ls in [FPI, JUNCTION] {
            let gamma = ls.solve(&dr, &r).unwrap();
            assert!(
                (gamma[0] - 0.4).abs() < 1e-12 && (gamma[1] - 0.4).abs() < 1e-12,
                "{ls:?}: {gamma}"
            );
        }
        // Below the absolute floor, a column is noise: the junction's solve ignores it, the
        // relative one (scale-free) keeps it.
        let tiny = DMatrix::from_columns(&[&d * 1e-14]);
        assert_eq!(JUNCTION.solve(&tiny, &(&d * 1e-14)).unwrap()[0], 0.0);
        assert!((FPI.solve(&tiny, &(&d * 1e-14)).unwrap()[0] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn depth_zero_is_the_plain_relaxation() {
        let (a, b) = map();
        let z = DVector::from_fn(12, |i, _| 0.3 - 0.05 * i as f64);
        let fz = &a * &z + &b;
        for ls in [FPI, JUNCTION] {
            let mut mixer = Mixer::new(0, ls);
            let first = mixer.next(&z, &fz, 0.4);
            let second = mixer.next(&first, &(&a * &first + &b), 0.4);
            assert!((first - (&z + (&fz - &z) * 0.4)).amax() < 1e-15);
            assert!(mixer.is_empty() && second.iter().all(|v| v.is_finite()));
        }
    }

    /// On a linear map of dimension 12 with depth 12, the mixer is a secant method on the
    /// whole space: the fixed point to 1e-8 in 13 = n + 1 steps (with either regularisation),
    /// where the plain relaxation (kappa < 0.8 for the mode -1.5) is far from it after 2000;
    /// depth 6 restarts but still converges. Counts pinned.
    #[test]
    fn a_linear_fixed_point_in_n_plus_one_steps() {
        let (a, b) = map();
        let z0 = DVector::zeros(12);
        let steps = |depth: usize, ls: LeastSquares, kappa: f64, max: usize| {
            run(
                &mut Mixer::new(depth, ls),
                (&a, &b),
                z0.clone(),
                kappa,
                (1e-8, max),
            )
            .1
        };
        assert_eq!(
            steps(0, FPI, 0.7, 2000),
            2000,
            "plain is far from converged"
        );
        assert_eq!(steps(12, FPI, 1.0, 2000), 13);
        assert_eq!(steps(12, JUNCTION, 1.0, 2000), 13);
        assert_eq!(steps(6, FPI, 1.0, 2000), 29);
    }

    /// A neighbouring problem, f'(z) = A z + b', started from the solution of f: the pairs
    /// kept from f (same A) make the first steps on f' secant steps, where a fresh history
    /// starts over with plain steps; handing the pairs to a new mixer by `secant_pairs` and
    /// `seed` does the same; dropping them is a fresh start. Counts pinned.
    #[test]
    fn pairs_carry_over_to_a_neighbouring_problem() {
        let (a, b) = map();
        let b2 = &b + DVector::from_fn(12, |i, _| 0.01 * (i as f64 - 5.0));
        let tol = (1e-8, 500);
        let mut mixer = Mixer::new(6, FPI);
        let (z1, first) = run(&mut mixer, (&a, &b), DVector::zeros(12), 1.0, tol);
        let mut kept = mixer.clone();
        kept.new_problem();
        assert_eq!(kept.len(), 6);
        let (_, carried) = run(&mut kept, (&a, &b2), z1.clone(), 1.0, tol);
        let (_, fresh) = run(&mut Mixer::new(6, FPI), (&a, &b2), z1.clone(), 1.0, tol);
        assert_eq!((first, carried, fresh), (29, 15, 27));
        let mut dropped = mixer.clone();
        dropped.new_problem();
        dropped.drop_carried();
        assert!(dropped.is_empty());
        let (_, again) = run(&mut dropped, (&a, &b2), z1.clone(), 1.0, tol);
        assert_eq!(again, fresh);
        let pairs = mixer.secant_pairs(&z1, &(&a * &z1 + &b));
        assert_eq!(pairs.len(), 6);
        let mut seeded = Mixer::new(6, FPI);
        seeded.seed(pairs);
        let (_, handed) = run(&mut seeded, (&a, &b2), z1, 1.0, tol);
        assert!(handed < fresh, "seeded {handed}, fresh {fresh}");
    }
}
