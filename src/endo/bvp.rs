//! The problem both atmospheric solvers see: y' = f(tau, y) (Eq. 5.2) with the control
//! already eliminated through the optimality condition.

use nalgebra::{SMatrix, SVector};
use std::sync::Arc;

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

/// Boundary data of the atmospheric problem (Eqs. 5.3-5.4) on a grid of `n` intervals over
/// [tau0, tau1]: tau0 = 0 from lift-off, the current time when guidance re-plans in flight
/// (Sec. 6.3), x0 the state there.
///
/// The grid is the uniform one of Sec. 5.2.1 (tau_i = tau0 + i h) unless `events` holds
/// times strictly inside (tau0, tau1) (staging inside the atmospheric phase): then every
/// event is a node, and each piece between events (and the ends) gets its share of the n
/// intervals in proportion to its length, at least one, uniform inside the piece. The
/// thrust and the mass (prescribed functions of time, Sec. 3.2) then never jump inside an
/// interval, so the midpoint rule of Eq. 5.5 keeps its second order through a staging;
/// on the uniform grid an event inside an interval is a first-order error whose sign
/// depends on where it falls. Build with [`Boundary::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct Boundary {
    pub tau0: f64,
    pub tau1: f64,
    pub n: usize,
    pub x0: Half,
    pub p1: Half,
    /// Times that must be nodes (the grid above); those outside (tau0, tau1) are ignored.
    pub events: Vec<f64>,
    /// The node times when the grid is not uniform (n + 1 of them), else None.
    pub(crate) nodes: Option<Arc<[f64]>>,
}

impl Boundary {
    /// The boundary on n intervals with a node on every event strictly inside
    /// (tau0, tau1) (the uniform grid when there is none, or when n is smaller than the
    /// number of pieces the events cut).
    pub fn new(tau0: f64, tau1: f64, n: usize, x0: Half, p1: Half, events: &[f64]) -> Self {
        let mut bc = Self {
            tau0,
            tau1,
            n,
            x0,
            p1,
            events: events.to_vec(),
            nodes: None,
        };
        bc.nodes = event_grid(tau0, tau1, n, events);
        bc
    }
    /// The same problem on `n` intervals (the grid rebuilt on the same events).
    pub fn with_n(&self, n: usize) -> Self {
        Self::new(self.tau0, self.tau1, n, self.x0, self.p1, &self.events)
    }
    /// True when the grid is the uniform one.
    pub fn is_uniform(&self) -> bool {
        self.nodes.is_none()
    }
    /// The mean step (tau1 - tau0) / n (the step of the uniform grid).
    pub fn h(&self) -> f64 {
        (self.tau1 - self.tau0) / self.n as f64
    }
    /// The width h_i = tau_i - tau_{i-1} of interval i = 1..N.
    pub fn step(&self, i: usize) -> f64 {
        match &self.nodes {
            None => self.h(),
            Some(t) => t[i] - t[i - 1],
        }
    }
    /// tau_i (tau0 + i h on the uniform grid).
    pub fn tau(&self, i: usize) -> f64 {
        match &self.nodes {
            None => self.tau0 + i as f64 * self.h(),
            Some(t) => t[i],
        }
    }
    /// The midpoint tau_{i-1/2} of interval i = 1..N (Eq. 5.5).
    pub fn tau_mid(&self, i: usize) -> f64 {
        match &self.nodes {
            None => self.tau0 + (i as f64 - 0.5) * self.h(),
            Some(t) => 0.5 * (t[i - 1] + t[i]),
        }
    }
    /// (tau_i - tau0) / (tau1 - tau0) (i / n on the uniform grid).
    pub fn fraction(&self, i: usize) -> f64 {
        match &self.nodes {
            None => i as f64 / self.n as f64,
            Some(t) => (t[i] - self.tau0) / (self.tau1 - self.tau0),
        }
    }
    /// The interval j (0-based: between nodes j and j + 1) holding `tau` (clamped to
    /// [tau0, tau1]) and the weight w of node j + 1 for linear interpolation in time.
    pub fn locate(&self, tau: f64) -> (usize, f64) {
        match &self.nodes {
            None => {
                let s = ((tau - self.tau0) / self.h()).clamp(0.0, self.n as f64);
                let j = (s.floor() as usize).min(self.n - 1);
                (j, s - j as f64)
            }
            Some(t) => {
                let tau = tau.clamp(self.tau0, self.tau1);
                let j = (t.partition_point(|&x| x <= tau).max(1) - 1).min(self.n - 1);
                (j, ((tau - t[j]) / (t[j + 1] - t[j])).clamp(0.0, 1.0))
            }
        }
    }
}

/// The node times of [`Boundary`]'s event grid, or None for the uniform grid: the events
/// strictly inside (tau0, tau1) (closer than 1e-9 of the span to an end or to each other
/// count once) cut it into pieces; piece j of length L_j gets n_j = max(1, floor(n L_j / L))
/// intervals, the rest of the n going one each to the pieces of largest remainder.
fn event_grid(tau0: f64, tau1: f64, n: usize, events: &[f64]) -> Option<Arc<[f64]>> {
    let span = tau1 - tau0;
    if !(span > 0.0 && span.is_finite()) {
        return None;
    }
    let eps = 1e-9 * span;
    let mut cuts: Vec<f64> = events
        .iter()
        .copied()
        .filter(|&t| t.is_finite() && t > tau0 + eps && t < tau1 - eps)
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|b, a| *b - *a <= eps);
    if cuts.is_empty() || n < cuts.len() + 1 {
        return None;
    }
    let mut ends = vec![tau0];
    ends.extend(cuts);
    ends.push(tau1);
    let pieces = ends.len() - 1;
    let ideal: Vec<f64> = (0..pieces)
        .map(|j| n as f64 * (ends[j + 1] - ends[j]) / span)
        .collect();
    let mut count: Vec<usize> = ideal.iter().map(|&c| (c.floor() as usize).max(1)).collect();
    let mut total: usize = count.iter().sum();
    while total < n {
        let j = (0..pieces)
            .max_by(|&a, &b| (ideal[a] - count[a] as f64).total_cmp(&(ideal[b] - count[b] as f64)))
            .expect("pieces");
        count[j] += 1;
        total += 1;
    }
    while total > n {
        let j = (0..pieces)
            .filter(|&j| count[j] > 1)
            .max_by(|&a, &b| (count[a] as f64 - ideal[a]).total_cmp(&(count[b] as f64 - ideal[b])))
            .expect("a piece with more than one interval");
        count[j] -= 1;
        total -= 1;
    }
    let mut t = Vec::with_capacity(n + 1);
    t.push(tau0);
    for j in 0..pieces {
        let (a, b, m) = (ends[j], ends[j + 1], count[j]);
        for k in 1..m {
            t.push(a + (b - a) * k as f64 / m as f64);
        }
        t.push(b);
    }
    Some(t.into())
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
