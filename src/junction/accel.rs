//! Acceleration of the junction fixed point x(tau_1) -> x~(tau_1) (Sec. 5.1).
//!
//! The plain relaxation of Eq. 5.1 converges linearly at the rate of the junction map's
//! slowest mode (measured ~0.86 per iteration on Mission 4: 60 iterations to 1e-8). Anderson
//! acceleration (type II, depth m) extrapolates from the last m differences of iterates and
//! residuals f = x~ - x and needs no derivative; with depth 0 it is Eq. 5.1 exactly.
//!
//! The differences are secant information on the junction map's Jacobian. An in-flight
//! re-plan solves nearly the same map as the cycle before (the start one second on), so
//! it starts from that cycle's differences ([`Anderson::seeded`]): its first step is
//! already a multisecant quasi-Newton step instead of the plain Eq. 5.1.

use crate::endo::bvp::Half;
use nalgebra::{DMatrix, DVector};
use std::collections::VecDeque;

/// Anderson mixing over the last `depth` iterates, with the relaxation eps of Eq. 5.1.
#[derive(Debug, Clone)]
pub struct Anderson {
    depth: usize,
    relaxation: f64,
    x: VecDeque<Half>,
    f: VecDeque<Half>,
    /// Differences (dx, df) carried from an earlier solve of a nearby map, oldest first;
    /// used before this solve's own and dropped first when the depth is exceeded.
    prior: VecDeque<(Half, Half)>,
}

/// One secant pair of the junction map: a difference of iterates and of their residuals.
pub type SecantPair = (Half, Half);

impl Anderson {
    pub fn new(depth: usize, relaxation: f64) -> Self {
        Self {
            depth,
            relaxation,
            x: VecDeque::new(),
            f: VecDeque::new(),
            prior: VecDeque::new(),
        }
    }

    /// [`Anderson::new`] starting from the secant pairs of an earlier solve (the newest
    /// `depth` of them).
    pub fn seeded(depth: usize, relaxation: f64, prior: &[SecantPair]) -> Self {
        let mut a = Self::new(depth, relaxation);
        let skip = prior.len().saturating_sub(depth);
        a.prior = prior[skip..].iter().copied().collect();
        a
    }

    /// Forget the carried pairs (they no longer describe the map).
    pub fn drop_prior(&mut self) {
        self.prior.clear();
    }

    /// The secant pairs (carried and own, oldest first, at most `depth`) including the
    /// final iterate x with g(x) = `g`, for the next solve of a nearby map.
    pub fn secant_pairs(&self, x: &Half, g: &Half) -> Vec<SecantPair> {
        let mut xs: Vec<Half> = self.x.iter().copied().collect();
        let mut fs: Vec<Half> = self.f.iter().copied().collect();
        xs.push(*x);
        fs.push(g - x);
        let own = xs
            .windows(2)
            .zip(fs.windows(2))
            .map(|(a, b)| (a[1] - a[0], b[1] - b[0]));
        let mut all: Vec<SecantPair> = self.prior.iter().copied().chain(own).collect();
        let skip = all.len().saturating_sub(self.depth);
        all.drain(..skip);
        all
    }

    /// The next iterate from x_k and g(x_k) = x~_k.
    pub fn next(&mut self, x: &Half, g: &Half) -> Half {
        let f = g - x;
        self.x.push_back(*x);
        self.f.push_back(f);
        if self.x.len() > self.depth + 1 {
            self.x.pop_front();
            self.f.pop_front();
        }
        let own = self.x.len() - 1;
        while !self.prior.is_empty() && self.prior.len() + own > self.depth {
            self.prior.pop_front();
        }
        let np = self.prior.len();
        let m = np + own;
        let plain = x + f * self.relaxation;
        if m == 0 {
            return plain;
        }
        // Least squares for gamma: min |f_k - dF gamma|, dF_j = f_{j+1} - f_j (after the
        // carried columns).
        let mut df = DMatrix::zeros(6, m);
        let mut dx = DMatrix::zeros(6, m);
        for (j, (px, pf)) in self.prior.iter().enumerate() {
            df.set_column(j, pf);
            dx.set_column(j, px);
        }
        for j in 0..own {
            df.set_column(np + j, &(self.f[j + 1] - self.f[j]));
            dx.set_column(np + j, &(self.x[j + 1] - self.x[j]));
        }
        let rhs = DVector::from_column_slice(f.as_slice());
        let Ok(gamma) = df.clone().svd(true, true).solve(&rhs, 1e-12) else {
            return plain;
        };
        let corr_x = &dx * &gamma;
        let corr_f = &df * &gamma;
        let next = x + f * self.relaxation
            - Half::from_column_slice((&corr_x + &corr_f * self.relaxation).as_slice());
        if next.iter().all(|v| v.is_finite()) {
            next
        } else {
            plain
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_zero_is_eq_5_1_and_anderson_solves_a_slow_linear_map_fast() {
        // g(x) = A x + b with a slow mode (0.86) converges in a few Anderson steps.
        let a = nalgebra::Matrix6::from_diagonal(&Half::new(0.86, 0.5, 0.2, -0.3, 0.1, 0.0));
        let b = Half::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
        let fixed = (nalgebra::Matrix6::identity() - a).try_inverse().unwrap() * b;
        let mut plain = Anderson::new(0, 0.5);
        let x0 = Half::zeros();
        let x1 = plain.next(&x0, &(a * x0 + b));
        assert!((x1 - (x0 + (a * x0 + b - x0) * 0.5)).norm() < 1e-15);
        let mut acc = Anderson::new(6, 1.0);
        let mut x = Half::zeros();
        let mut it = 0;
        while (a * x + b - x).norm() > 1e-10 && it < 30 {
            x = acc.next(&x, &(a * x + b));
            it += 1;
        }
        assert!((x - fixed).norm() < 1e-9 && it <= 10, "{it} iterations");
    }

    #[test]
    fn carried_secant_pairs_make_the_first_step_of_a_shifted_map_a_newton_step() {
        // Two affine maps with the same A and different b (the next cycle's map): seeded
        // with the first solve's pairs, the second converges in far fewer steps than
        // from scratch, its first step already close to the fixed point.
        let a = nalgebra::Matrix6::from_diagonal(&Half::new(0.86, 0.7, 0.2, -0.3, 0.1, 0.05));
        let b1 = Half::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
        let b2 = b1 + Half::new(1e-3, -2e-3, 1e-3, 0.0, 3e-3, -1e-3);
        let fixed = |b: &Half| (nalgebra::Matrix6::identity() - a).try_inverse().unwrap() * b;
        let solve = |acc: &mut Anderson, b: &Half, x0: Half| {
            let (mut x, mut it) = (x0, 0);
            while (a * x + b - x).norm() > 1e-12 && it < 40 {
                x = acc.next(&x, &(a * x + b));
                it += 1;
            }
            (x, it)
        };
        let mut first = Anderson::new(6, 1.0);
        let (x1, _) = solve(&mut first, &b1, Half::zeros());
        let pairs = first.secant_pairs(&x1, &(a * x1 + b1));
        assert_eq!(pairs.len(), 6);
        let (_, cold) = solve(&mut Anderson::new(6, 1.0), &b2, x1);
        let mut seeded = Anderson::seeded(6, 1.0, &pairs);
        let step = seeded.next(&x1, &(a * x1 + b1 + (b2 - b1)));
        assert!((step - fixed(&b2)).norm() < 1e-6 * (x1 - fixed(&b2)).norm());
        let (x2, warm) = solve(&mut Anderson::seeded(6, 1.0, &pairs), &b2, x1);
        assert!((x2 - fixed(&b2)).norm() < 1e-10);
        assert!(warm + 3 <= cold, "seeded {warm}, cold {cold} iterations");
        // Depth 0 carries nothing: Eq. 5.1.
        assert!(Anderson::new(0, 1.0).secant_pairs(&x1, &x1).is_empty());
    }
}
