//! Block elimination of the Newton system of the FD equations (Sec. 5.2.1), in the manner
//! of Numerical Recipes' `solvde` (reduce each block against the previous one, pivot inside
//! the block, back-substitute): the (12(N+1))^2 Jacobian is never formed.
//!
//! Write the correction at node i as dy_i = (a_i, b_i), a = dx and b = dp. The system is
//!
//! ```text
//!   a_0                        = r_0          (6 rows, Eq. 5.3)
//!   S_k dy_{k-1} + T_k dy_k    = r_k          (12 rows each, k = 1..N, Eq. 5.5 linearised)
//!   b_N                        = r_{N+1}      (6 rows, Eq. 5.4)
//! ```
//!
//! Forward: with a_{k-1} = c^a_{k-1} - A_{k-1} b_{k-1} known from the previous block
//! (c^a_0 = r_0, A_0 = 0), block k reads
//! `[S^b_k - S^a_k A_{k-1} | T^a_k] (b_{k-1}; a_k) = r_k - S^a_k c^a_{k-1} - T^b_k b_k`,
//! a 12x12 system solved by LU with partial pivoting for `(b_{k-1}; a_k) = c_k - D_k b_k`.
//! Backward: b_N = r_{N+1}, then `(b_{k-1}; a_k) = c_k - D_k b_k` for k = N..1.
//! Work and storage are linear in N: one 12x12 LU and a 12x6 block per interval.

use super::bvp::{Half, Y};
use nalgebra::{Const, SMatrix, SVector, LU};

/// A 12x12 block.
pub type Block = SMatrix<f64, 12, 12>;
type Couple = SMatrix<f64, 12, 6>;
type Rhs7 = SMatrix<f64, 12, 7>;

/// The reduced block k could not be factored (zero pivot or non-finite entries).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularBlock {
    /// Interval index k = 1..N.
    pub interval: usize,
}

/// Workspace of the elimination, reused across Newton iterations (no allocation per
/// solve once sized).
#[derive(Debug, Clone)]
pub struct Staircase {
    c: Vec<SVector<f64, 12>>,
    d: Vec<Couple>,
    /// The factored reduced blocks and the S^a of each block, for [`Staircase::resolve`].
    lu: Vec<LU<f64, Const<12>, Const<12>>>,
    s_a: Vec<Couple>,
    /// c^a and A of the last pushed block.
    ca: Half,
    a: SMatrix<f64, 6, 6>,
    r0: Half,
}

impl Staircase {
    /// Workspace for `n` intervals.
    pub fn new(n: usize) -> Self {
        Self {
            c: Vec::with_capacity(n),
            d: Vec::with_capacity(n),
            lu: Vec::with_capacity(n),
            s_a: Vec::with_capacity(n),
            ca: Half::zeros(),
            a: SMatrix::zeros(),
            r0: Half::zeros(),
        }
    }

    /// Begin a solve: the first six rows, a_0 = r0.
    pub fn start(&mut self, r0: &Half) {
        self.c.clear();
        self.d.clear();
        self.lu.clear();
        self.s_a.clear();
        self.ca = *r0;
        self.a = SMatrix::zeros();
        self.r0 = *r0;
    }

    /// Reduce block k = 1, 2, ... (in order): `s dy_{k-1} + t dy_k = r`.
    pub fn push(
        &mut self,
        s: &Block,
        t: &Block,
        r: &SVector<f64, 12>,
    ) -> Result<(), SingularBlock> {
        let interval = self.c.len() + 1;
        let s_a = s.fixed_view::<12, 6>(0, 0);
        let s_b = s.fixed_view::<12, 6>(0, 6);
        let mut m = Block::zeros();
        m.fixed_view_mut::<12, 6>(0, 0)
            .copy_from(&(s_b - s_a * self.a));
        m.fixed_view_mut::<12, 6>(0, 6)
            .copy_from(&t.fixed_view::<12, 6>(0, 0));
        let mut rhs = Rhs7::zeros();
        rhs.fixed_view_mut::<12, 1>(0, 0)
            .copy_from(&(r - s_a * self.ca));
        rhs.fixed_view_mut::<12, 6>(0, 1)
            .copy_from(&t.fixed_view::<12, 6>(0, 6));
        let finite = |x: &[f64]| x.iter().all(|v| v.is_finite());
        if !(finite(m.as_slice()) && finite(rhs.as_slice())) {
            return Err(SingularBlock { interval });
        }
        let lu = m.lu();
        let sol = lu.solve(&rhs).ok_or(SingularBlock { interval })?;
        if !finite(sol.as_slice()) {
            return Err(SingularBlock { interval });
        }
        let c: SVector<f64, 12> = sol.fixed_view::<12, 1>(0, 0).into_owned();
        let d: Couple = sol.fixed_view::<12, 6>(0, 1).into_owned();
        self.ca = c.fixed_rows::<6>(6).into_owned();
        self.a = d.fixed_view::<6, 6>(6, 0).into_owned();
        self.c.push(c);
        self.d.push(d);
        self.lu.push(lu);
        self.s_a.push(s_a.into_owned());
        Ok(())
    }

    /// The same blocks as the last solve (all pushed, none since changed) with new right
    /// sides: `r0`, `r[k - 1]` for block k, then `rn`; only the right-hand column is
    /// reduced again (the chord iterations of [`super::fd`] reuse the factorisation), and
    /// the result is back-substituted into `dy` as by [`Staircase::finish`].
    pub fn resolve(
        &mut self,
        r0: &Half,
        r: &[SVector<f64, 12>],
        rn: &Half,
        dy: &mut [Y],
    ) -> Result<(), SingularBlock> {
        debug_assert_eq!(r.len(), self.c.len());
        self.r0 = *r0;
        let mut ca = *r0;
        for (k, rk) in r.iter().enumerate() {
            let rhs = rk - self.s_a[k] * ca;
            let c = self.lu[k]
                .solve(&rhs)
                .filter(|c| c.iter().all(|v| v.is_finite()))
                .ok_or(SingularBlock { interval: k + 1 })?;
            ca = c.fixed_rows::<6>(6).into_owned();
            self.c[k] = c;
        }
        self.finish(rn, dy);
        Ok(())
    }

    /// Close with the last six rows, b_N = rn, and back-substitute into `dy` (N + 1 nodes,
    /// N the number of blocks pushed).
    pub fn finish(&self, rn: &Half, dy: &mut [Y]) {
        let n = self.c.len();
        debug_assert_eq!(dy.len(), n + 1);
        let mut b = *rn;
        for k in (1..=n).rev() {
            let v = self.c[k - 1] - self.d[k - 1] * b;
            dy[k].fixed_rows_mut::<6>(6).copy_from(&b);
            dy[k]
                .fixed_rows_mut::<6>(0)
                .copy_from(&v.fixed_rows::<6>(6));
            b = v.fixed_rows::<6>(0).into_owned();
        }
        dy[0].fixed_rows_mut::<6>(0).copy_from(&self.r0);
        dy[0].fixed_rows_mut::<6>(6).copy_from(&b);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// A deterministic pseudo-random number in [-1, 1) (64-bit LCG).
    fn rnd(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// Against a dense LU of the whole system on random blocks shaped like Eq. 5.5
    /// (S = -I - hJ/2, T = I - hJ/2, h = 0.3): agreement to 1e-11 (condition numbers here
    /// are O(10^2), so round-off stays far below that).
    #[test]
    fn matches_dense_solve() {
        let n = 7;
        let mut st = 12345u64;
        let mut blocks = Vec::new();
        for _ in 0..n {
            let j = Block::from_fn(|_, _| 2.0 * rnd(&mut st));
            let h = 0.3;
            let s = -Block::identity() - j * (h / 2.0);
            let t = Block::identity() - j * (h / 2.0);
            let r = SVector::<f64, 12>::from_fn(|_, _| rnd(&mut st));
            blocks.push((s, t, r));
        }
        let r0 = Half::from_fn(|_, _| rnd(&mut st));
        let rn = Half::from_fn(|_, _| rnd(&mut st));
        let mut ws = Staircase::new(n);
        ws.start(&r0);
        for (s, t, r) in &blocks {
            ws.push(s, t, r).unwrap();
        }
        let mut dy = vec![Y::zeros(); n + 1];
        ws.finish(&rn, &mut dy);

        let size = 12 * (n + 1);
        let mut m = DMatrix::<f64>::zeros(size, size);
        let mut b = nalgebra::DVector::<f64>::zeros(size);
        for i in 0..6 {
            m[(i, i)] = 1.0;
            b[i] = r0[i];
        }
        for (k, (s, t, r)) in blocks.iter().enumerate() {
            let row = 6 + 12 * k;
            m.view_mut((row, 12 * k), (12, 12)).copy_from(s);
            m.view_mut((row, 12 * (k + 1)), (12, 12)).copy_from(t);
            b.rows_mut(row, 12).copy_from(r);
        }
        for i in 0..6 {
            m[(size - 6 + i, 12 * n + 6 + i)] = 1.0;
            b[size - 6 + i] = rn[i];
        }
        let dense = m.lu().solve(&b).unwrap();
        // New right sides on the kept factorisation: as a fresh elimination with them.
        let rs: Vec<SVector<f64, 12>> = (0..n)
            .map(|_| SVector::from_fn(|_, _| rnd(&mut st)))
            .collect();
        let (r0b, rnb) = (
            Half::from_fn(|_, _| rnd(&mut st)),
            Half::from_fn(|_, _| rnd(&mut st)),
        );
        let mut fresh = Staircase::new(n);
        fresh.start(&r0b);
        for ((s, t, _), r) in blocks.iter().zip(&rs) {
            fresh.push(s, t, r).unwrap();
        }
        let (mut want, mut got) = (vec![Y::zeros(); n + 1], vec![Y::zeros(); n + 1]);
        fresh.finish(&rnb, &mut want);
        ws.resolve(&r0b, &rs, &rnb, &mut got).unwrap();
        assert_eq!(got, want);
        for (i, y) in dy.iter().enumerate() {
            for c in 0..12 {
                let e = (y[c] - dense[12 * i + c]).abs();
                assert!(
                    e < 1e-11,
                    "node {i} comp {c}: {} vs {}",
                    y[c],
                    dense[12 * i + c]
                );
            }
        }
    }

    #[test]
    fn zero_block_is_reported() {
        let mut ws = Staircase::new(1);
        ws.start(&Half::zeros());
        let z = Block::zeros();
        assert_eq!(
            ws.push(&z, &z, &SVector::zeros()),
            Err(SingularBlock { interval: 1 })
        );
    }
}
