//! Event specifications and the bracketed root finder that locates events on the dense
//! output (Brent's method, R. P. Brent, "Algorithms for Minimization without
//! Derivatives", Prentice-Hall 1973, Ch. 4, procedure `zero`).

/// Which sign changes of g count as an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Direction {
    /// g goes from negative to zero or positive.
    Rising,
    /// g goes from positive to zero or negative.
    Falling,
    /// Either.
    #[default]
    Any,
}

/// Direction and terminal flag of one event function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct EventSpec {
    pub direction: Direction,
    /// A terminal event stops the integration at the event: the integrator's state is
    /// moved back to the located root.
    pub terminal: bool,
}

impl EventSpec {
    pub fn new(direction: Direction, terminal: bool) -> Self {
        Self {
            direction,
            terminal,
        }
    }
    /// True when g going from `g0` to `g1` is an event of this direction. A start value of
    /// exactly zero never triggers (the system started on, or was stopped at, the event).
    pub fn triggers(&self, g0: f64, g1: f64) -> bool {
        let rising = g0 < 0.0 && g1 >= 0.0;
        let falling = g0 > 0.0 && g1 <= 0.0;
        match self.direction {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Any => rising || falling,
        }
    }
}

/// Result of [`brent`]: the root estimate on the far side of the sign change (where g has
/// the sign of g(b), or is zero), the value there, and the evaluations used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    pub t: f64,
    pub g: f64,
    pub evaluations: usize,
}

/// Most iterations of [`brent`]; bisection alone halves [a, b] 200 times, far below any
/// tolerance representable in f64.
const MAX_ITER: usize = 200;

/// Find a root of `g` in [a, b] with g(a) = ga and g(b) = gb of opposite sign (or gb = 0),
/// to a bracket width of `tol` + 4 eps |t|. The returned point lies on b's side of the
/// root so that the sign of g there equals the sign of gb (or g = 0). `g` returning an
/// error stops the search.
pub fn brent<E>(
    mut g: impl FnMut(f64) -> Result<f64, E>,
    a: f64,
    b: f64,
    ga: f64,
    gb: f64,
    tol: f64,
) -> Result<Root, E> {
    let side = gb.signum();
    let same_side = |v: f64| v == 0.0 || v.signum() == side;
    let (mut a, mut b, mut fa, mut fb) = (a, b, ga, gb);
    let (mut c, mut fc) = (a, fa);
    let (mut d, mut e) = (b - a, b - a);
    let mut evaluations = 0;
    for _ in 0..MAX_ITER {
        if fb != 0.0 && fc != 0.0 && fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            break;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            // Inverse quadratic (or secant) interpolation.
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = g(b)?;
        evaluations += 1;
    }
    // b and c bracket the root (or fb = 0); report the point on the far side.
    let (t, v) = if same_side(fb) { (b, fb) } else { (c, fc) };
    Ok(Root {
        t,
        g: v,
        evaluations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_cosine_root_on_far_side() {
        let g = |t: f64| Ok::<f64, ()>(t.cos());
        let r = brent(g, 1.0, 2.0, 1f64.cos(), 2f64.cos(), 1e-14).unwrap();
        assert!((r.t - std::f64::consts::FRAC_PI_2).abs() < 1e-14, "{}", r.t);
        assert!(r.g <= 0.0, "root estimate on the falling side, g = {}", r.g);
        assert!(r.evaluations < 12, "{} evaluations", r.evaluations);
    }

    #[test]
    fn brent_rising_side_and_exact_zero() {
        let g = |t: f64| Ok::<f64, ()>(t * t * t - 2.0);
        let r = brent(g, 0.0, 3.0, -2.0, 25.0, 1e-13).unwrap();
        assert!((r.t - 2f64.cbrt()).abs() < 1e-13);
        assert!(r.g >= 0.0);
        let r = brent(|t: f64| Ok::<f64, ()>(t - 1.0), 0.0, 1.0, -1.0, 0.0, 1e-13).unwrap();
        assert_eq!(r.t, 1.0);
    }

    #[test]
    fn triggers_by_direction() {
        let rise = EventSpec::new(Direction::Rising, false);
        assert!(rise.triggers(-1.0, 1.0) && rise.triggers(-1.0, 0.0));
        assert!(!rise.triggers(1.0, -1.0) && !rise.triggers(0.0, 1.0));
        let fall = EventSpec::new(Direction::Falling, true);
        assert!(fall.triggers(1.0, -1.0) && !fall.triggers(-1.0, 1.0));
        let any = EventSpec::default();
        assert!(any.triggers(1.0, -1.0) && any.triggers(-1.0, 1.0) && !any.triggers(1.0, 2.0));
    }
}
