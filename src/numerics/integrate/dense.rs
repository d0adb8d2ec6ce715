//! Shampine's continuous extension of DOPRI5 (the `CONTD5` coefficients of `dopri5.f`).

use super::tableau as tb;
use nalgebra::SVector;

/// The interpolating polynomial over one accepted step [t0, t0 + h]; `t1` is where the
/// step ends for the caller (t0 + h, or an earlier terminal event).
#[derive(Debug, Clone)]
pub struct DenseStep<const N: usize> {
    pub t0: f64,
    pub t1: f64,
    pub h: f64,
    r: [SVector<f64, N>; 5],
}

impl<const N: usize> DenseStep<N> {
    /// From the step (t0, h, y0 -> y1) and its stages `k` = [k1, k3, k4, k5, k6, k7].
    pub fn new(
        t0: f64,
        t1: f64,
        h: f64,
        y0: &SVector<f64, N>,
        y1: &SVector<f64, N>,
        k: &[SVector<f64, N>; 6],
    ) -> Self {
        let [k1, k3, k4, k5, k6, k7] = k;
        let ydiff = y1 - y0;
        let bspl = k1 * h - ydiff;
        let r3 = ydiff - k7 * h - bspl;
        let r4 = (k1 * tb::D[0]
            + k3 * tb::D[2]
            + k4 * tb::D[3]
            + k5 * tb::D[4]
            + k6 * tb::D[5]
            + k7 * tb::D[6])
            * h;
        Self {
            t0,
            t1,
            h,
            r: [*y0, ydiff, bspl, r3, r4],
        }
    }

    /// y(t) = r0 + s (r1 + (1-s) (r2 + s (r3 + (1-s) r4))), s = (t - t0)/h.
    pub fn eval(&self, t: f64) -> SVector<f64, N> {
        let s = (t - self.t0) / self.h;
        let s1 = 1.0 - s;
        let [r0, r1, r2, r3, r4] = &self.r;
        r0 + (r1 + (r2 + (r3 + r4 * s1) * s) * s1) * s
    }
}
