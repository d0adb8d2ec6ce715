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
use crate::numerics::anderson::{self, Mixer, Pair};
use nalgebra::DVector;

/// Anderson mixing over the last `depth` iterates, with the relaxation eps of Eq. 5.1: the
/// crate's one mixer ([`Mixer`], regularised by [`anderson::JUNCTION`]) on x(tau_1).
#[derive(Debug, Clone)]
pub struct Anderson {
    mixer: Mixer,
    relaxation: f64,
}

/// One secant pair of the junction map: a difference of iterates and of their residuals.
pub type SecantPair = (Half, Half);

fn column(h: &Half) -> DVector<f64> {
    DVector::from_column_slice(h.as_slice())
}

fn half(v: &DVector<f64>) -> Half {
    Half::from_column_slice(v.as_slice())
}

impl Anderson {
    pub fn new(depth: usize, relaxation: f64) -> Self {
        Self {
            mixer: Mixer::new(depth, anderson::JUNCTION),
            relaxation,
        }
    }

    /// [`Anderson::new`] starting from the secant pairs of an earlier solve (the newest
    /// `depth` of them).
    pub fn seeded(depth: usize, relaxation: f64, prior: &[SecantPair]) -> Self {
        let mut a = Self::new(depth, relaxation);
        let pairs = prior
            .iter()
            .map(|(dx, df)| -> Pair { (column(dx), column(df)) });
        a.mixer.seed(pairs);
        a
    }

    /// Forget the carried pairs (they no longer describe the map).
    pub fn drop_prior(&mut self) {
        self.mixer.drop_carried();
    }

    /// The secant pairs (carried and own, oldest first, at most `depth`) including the
    /// final iterate x with g(x) = `g`, for the next solve of a nearby map.
    pub fn secant_pairs(&self, x: &Half, g: &Half) -> Vec<SecantPair> {
        self.mixer
            .secant_pairs(&column(x), &column(g))
            .iter()
            .map(|(dx, df)| (half(dx), half(df)))
            .collect()
    }

    /// The next iterate from x_k and g(x_k) = x~_k.
    pub fn next(&mut self, x: &Half, g: &Half) -> Half {
        half(&self.mixer.next(&column(x), &column(g), self.relaxation))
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
