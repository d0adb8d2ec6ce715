//! The problem both atmospheric solvers see: y' = f(tau, y) (Eq. 5.2) with the control
//! already eliminated through the optimality condition.

use nalgebra::{SMatrix, SVector};

/// y = (r, V, p_r, p_V).
pub type Y = SVector<f64, 12>;
/// A 12x12 Jacobian df/dy.
pub type Jac = SMatrix<f64, 12, 12>;
/// State or costate alone (6).
pub type Half = SVector<f64, 6>;

/// The right-hand side of Eq. 5.2: f = (f1, f2), f1 the state equations (Eq. 3.2), f2 the
/// costate equations (Eq. 3.27).
pub trait Rhs {
    /// What [`Rhs::rhs_memo`] at one (tau, y) found that [`Rhs::jacobian_memo`] at the same
    /// (tau, y) can reuse (the atmospheric model keeps its optimal control, the search of
    /// Eqs. 3.28-3.33 being the dearest part of both); `()` for a model that keeps nothing.
    type Memo: Copy + Default;
    /// f(tau, y).
    fn rhs(&self, tau: f64, y: &Y) -> Y;
    /// df/dy at (tau, y). The default is central differences of [`Rhs::rhs`] with a
    /// relative step of 1e-7 (override with an analytic one where available).
    fn jacobian(&self, tau: f64, y: &Y) -> Jac {
        central_difference_jacobian(|y| self.rhs(tau, y), y)
    }
    /// f(tau, y) with what [`Rhs::jacobian_memo`] at the same (tau, y) can reuse. The
    /// default remembers nothing.
    fn rhs_memo(&self, tau: f64, y: &Y) -> (Y, Self::Memo) {
        (self.rhs(tau, y), Self::Memo::default())
    }
    /// df/dy at (tau, y), given the `memo` that [`Rhs::rhs_memo`] returned at the same
    /// (tau, y) (bitwise; the result is then the same as [`Rhs::jacobian`]'s). The default
    /// ignores it.
    fn jacobian_memo(&self, tau: f64, y: &Y, memo: &Self::Memo) -> Jac {
        let _ = memo;
        self.jacobian(tau, y)
    }
}

/// df/dy by central differences of `f` with a relative step of 1e-7, jump-aware: where the
/// forward and backward differences of an entry disagree by more than a curvature can
/// explain (|fwd - bwd| > 1e-2 (|fwd| + |bwd|) + 1e-4), f jumps inside the step (the
/// density slope at a US76 layer boundary, Eqs. 3.26-3.27) and the entry takes the
/// one-sided difference of smaller magnitude: the derivative of the formula on that side,
/// instead of jump / 2h.
pub fn central_difference_jacobian(f: impl Fn(&Y) -> Y, y: &Y) -> Jac {
    let mut j = Jac::zeros();
    let f0 = f(y);
    for k in 0..12 {
        let h = 1e-7 * (1.0 + y[k].abs());
        let (mut a, mut b) = (*y, *y);
        a[k] += h;
        b[k] -= h;
        let (fa, fb) = (f(&a), f(&b));
        for row in 0..12 {
            let fwd = (fa[row] - f0[row]) / h;
            let bwd = (f0[row] - fb[row]) / h;
            j[(row, k)] = if (fwd - bwd).abs() > 1e-2 * (fwd.abs() + bwd.abs()) + 1e-4 {
                if fwd.abs() < bwd.abs() {
                    fwd
                } else {
                    bwd
                }
            } else {
                (fa[row] - fb[row]) / (2.0 * h)
            };
        }
    }
    j
}

/// Boundary data of the atmospheric problem (Eqs. 5.3-5.4) on a uniform grid of `n`
/// intervals over [tau0, tau1]: tau0 = 0 from lift-off, the current time when guidance
/// re-plans in flight (Sec. 6.3), x0 the state there.
#[derive(Debug, Clone, PartialEq)]
pub struct Boundary {
    pub tau0: f64,
    pub tau1: f64,
    pub n: usize,
    pub x0: Half,
    pub p1: Half,
}

impl Boundary {
    /// The step (tau1 - tau0) / n.
    pub fn h(&self) -> f64 {
        (self.tau1 - self.tau0) / self.n as f64
    }
    /// tau_i = tau0 + i h.
    pub fn tau(&self, i: usize) -> f64 {
        self.tau0 + i as f64 * self.h()
    }
}

/// Split y into (x, p).
pub fn split(y: &Y) -> (Half, Half) {
    (
        y.fixed_rows::<6>(0).into_owned(),
        y.fixed_rows::<6>(6).into_owned(),
    )
}

/// Join (x, p) into y.
pub fn join(x: &Half, p: &Half) -> Y {
    let mut y = Y::zeros();
    y.fixed_rows_mut::<6>(0).copy_from(x);
    y.fixed_rows_mut::<6>(6).copy_from(p);
    y
}
