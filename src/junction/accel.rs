//! Acceleration of the junction fixed point x(tau_1) -> x~(tau_1) (Sec. 5.1).
//!
//! The plain relaxation of Eq. 5.1 converges linearly at the rate of the junction map's
//! slowest mode (measured ~0.86 per iteration on Mission 4: 60 iterations to 1e-8). Anderson
//! acceleration (type II, depth m) extrapolates from the last m differences of iterates and
//! residuals f = x~ - x and needs no derivative; with depth 0 it is Eq. 5.1 exactly.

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
}

impl Anderson {
    pub fn new(depth: usize, relaxation: f64) -> Self {
        Self {
            depth,
            relaxation,
            x: VecDeque::new(),
            f: VecDeque::new(),
        }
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
        let m = self.x.len() - 1;
        let plain = x + f * self.relaxation;
        if m == 0 {
            return plain;
        }
        // Least squares for gamma: min |f_k - dF gamma|, dF_j = f_{j+1} - f_j.
        let mut df = DMatrix::zeros(6, m);
        let mut dx = DMatrix::zeros(6, m);
        for j in 0..m {
            df.set_column(j, &(self.f[j + 1] - self.f[j]));
            dx.set_column(j, &(self.x[j + 1] - self.x[j]));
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
}
