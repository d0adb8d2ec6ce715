//! What both atmospheric solvers share: the grid of Sec. 5.2.1 (tau_i = i h,
//! tau_{i-1/2} = tau_i - h/2, or nodes on the staging events: [`Boundary`]), the checks of a [`Boundary`] and of an initial profile, and
//! evaluation counting.

use super::bvp::{Boundary, Jac, Rhs, Y};
use crate::solver::{SolveReport, Termination};
use std::cell::Cell;
use std::time::Instant;
use thiserror::Error;

/// A boundary or an initial profile the solvers cannot start from.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SetupError {
    /// A field of [`Boundary`] outside its range (the message quotes the range).
    #[error("boundary {name} = {value}: {expected}")]
    InvalidBoundary {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// The initial profile must hold one y per node, N + 1 in all.
    #[error("initial profile has {got} nodes, the grid has {expected} (N + 1)")]
    GuessLength { expected: usize, got: usize },
    /// A NaN or infinite component in the initial profile.
    #[error("initial profile: non-finite component {component} at node {node}")]
    NonFiniteGuess { node: usize, component: usize },
}

/// Check `bc` (tau1 in (0, inf), n in [1, 1e6], finite x0 and p1) and that `guess` has
/// N + 1 finite nodes.
pub fn check(bc: &Boundary, guess: &[Y]) -> Result<(), SetupError> {
    if !(bc.tau1 > 0.0 && bc.tau1.is_finite()) {
        return Err(SetupError::InvalidBoundary {
            name: "tau1",
            value: bc.tau1,
            expected: "range (0, inf)",
        });
    }
    if !(bc.tau0 >= 0.0 && bc.tau0 < bc.tau1) {
        return Err(SetupError::InvalidBoundary {
            name: "tau0",
            value: bc.tau0,
            expected: "range [0, tau1)",
        });
    }
    if !(1..=1_000_000).contains(&bc.n) {
        return Err(SetupError::InvalidBoundary {
            name: "n",
            value: bc.n as f64,
            expected: "range [1, 1000000]",
        });
    }
    for (name, v) in [("x0", &bc.x0), ("p1", &bc.p1)] {
        if let Some(k) = v.iter().position(|c| !c.is_finite()) {
            return Err(SetupError::InvalidBoundary {
                name,
                value: v[k],
                expected: "finite components",
            });
        }
    }
    if guess.len() != bc.n + 1 {
        return Err(SetupError::GuessLength {
            expected: bc.n + 1,
            got: guess.len(),
        });
    }
    for (node, y) in guess.iter().enumerate() {
        if let Some(component) = y.iter().position(|c| !c.is_finite()) {
            return Err(SetupError::NonFiniteGuess { node, component });
        }
    }
    Ok(())
}

/// The midpoint tau_{i-1/2} = (i - 1/2) h of interval i = 1..N (Eq. 5.5).
pub fn tau_mid(bc: &Boundary, i: usize) -> f64 {
    bc.tau_mid(i)
}

/// The flat profile y_i = (x0, p1) at every node: a start for either solver when nothing
/// better is known.
pub fn flat_guess(bc: &Boundary) -> Vec<Y> {
    vec![super::bvp::join(&bc.x0, &bc.p1); bc.n + 1]
}

/// A [`Rhs`] that counts the calls made through it.
pub(crate) struct Counted<'a, R: ?Sized> {
    pub inner: &'a R,
    pub rhs_calls: Cell<usize>,
    pub jacobian_calls: Cell<usize>,
}

impl<'a, R: Rhs + ?Sized> Counted<'a, R> {
    pub fn new(inner: &'a R) -> Self {
        Self {
            inner,
            rhs_calls: Cell::new(0),
            jacobian_calls: Cell::new(0),
        }
    }

    /// The work of a solve that started at `start`, in the common shape, with the
    /// evaluations counted so far.
    pub fn report(
        &self,
        solver: &'static str,
        termination: Termination,
        (iterations, residual): (usize, f64),
        start: Instant,
        history: Vec<f64>,
    ) -> SolveReport {
        SolveReport {
            solver,
            termination,
            iterations,
            residual,
            rhs_evaluations: self.rhs_calls.get(),
            jacobian_evaluations: self.jacobian_calls.get(),
            wall_ms: start.elapsed().as_secs_f64() * 1e3,
            history,
        }
    }
}

impl<R: Rhs + ?Sized> Rhs for Counted<'_, R> {
    type Memo = R::Memo;
    fn rhs(&self, tau: f64, y: &Y) -> Y {
        self.rhs_calls.set(self.rhs_calls.get() + 1);
        self.inner.rhs(tau, y)
    }
    fn jacobian(&self, tau: f64, y: &Y) -> Jac {
        self.jacobian_calls.set(self.jacobian_calls.get() + 1);
        self.inner.jacobian(tau, y)
    }
    fn rhs_memo(&self, tau: f64, y: &Y) -> (Y, R::Memo) {
        self.rhs_calls.set(self.rhs_calls.get() + 1);
        self.inner.rhs_memo(tau, y)
    }
    fn jacobian_memo(&self, tau: f64, y: &Y, memo: &R::Memo) -> Jac {
        self.jacobian_calls.set(self.jacobian_calls.get() + 1);
        self.inner.jacobian_memo(tau, y, memo)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::endo::bvp::Half;

    fn bc(n: usize) -> Boundary {
        Boundary::new(0.0, 0.2, n, Half::repeat(1.0), Half::repeat(2.0), &[])
    }

    #[test]
    fn checks_name_the_bad_field() {
        let b = bc(4);
        assert_eq!(check(&b, &flat_guess(&b)), Ok(()));
        let e = check(&bc(0), &[]).unwrap_err();
        assert!(
            matches!(e, SetupError::InvalidBoundary { name: "n", .. }),
            "{e}"
        );
        let mut b2 = bc(4);
        b2.tau1 = -1.0;
        assert!(matches!(
            check(&b2, &flat_guess(&b)),
            Err(SetupError::InvalidBoundary { name: "tau1", .. })
        ));
        b2 = bc(4);
        b2.p1[3] = f64::NAN;
        assert!(matches!(
            check(&b2, &flat_guess(&b)),
            Err(SetupError::InvalidBoundary { name: "p1", .. })
        ));
        assert_eq!(
            check(&b, &flat_guess(&bc(3))),
            Err(SetupError::GuessLength {
                expected: 5,
                got: 4
            })
        );
        let mut g = flat_guess(&b);
        g[2][7] = f64::INFINITY;
        assert_eq!(
            check(&b, &g),
            Err(SetupError::NonFiniteGuess {
                node: 2,
                component: 7
            })
        );
        assert!((tau_mid(&b, 1) - 0.025).abs() < 1e-15);
    }
}
