//! The shape every solver shares: a termination reason from one enum, a [`SolveReport`]
//! (iterations, residual, evaluations, wall time, residual history), and an [`Observer`]
//! that watches iterations and events for diagnostics.
//!
//! FD (Sec. 5.2.1), FPI (Sec. 5.2.2-5.2.5), AMS (Sec. 5.3), the junction iteration
//! (Sec. 5.1) and the continuations each return their result with a report of this shape
//! (their own report types add what only they count and convert with [`Reported`]); an
//! error that ends a solve carries the report of the iterations done.

use serde::Serialize;
use std::fmt;

/// Why a solver stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// The residual reached the tolerance.
    Converged,
    /// The iteration limit was reached first.
    MaxIterations,
    /// The iteration stopped making progress (FD: six or more step halvings in a row; the
    /// junction: no decrease of the jump).
    Stalled,
    /// No step 2^-j (j <= 40) decreased the residual inside the bounds (AMS, Eq. 5.87).
    LineSearchFailed,
    /// The Newton matrix could not be factorised.
    SingularJacobian,
    /// A residual or an iterate was not finite.
    NonFinite,
    /// An arc could not be propagated (a Kepler solve failed, a burn ran out of mass).
    PropagationFailed,
    /// An inner solve (a node of FPI, an atmospheric solve inside the junction) failed.
    InnerFailed,
}

impl Termination {
    pub fn converged(self) -> bool {
        self == Termination::Converged
    }
}

impl fmt::Display for Termination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Termination::Converged => "converged",
            Termination::MaxIterations => "iteration limit reached",
            Termination::Stalled => "stalled",
            Termination::LineSearchFailed => "line search failed",
            Termination::SingularJacobian => "singular Jacobian",
            Termination::NonFinite => "non-finite residual",
            Termination::PropagationFailed => "propagation failed",
            Termination::InnerFailed => "inner solve failed",
        })
    }
}

/// What one solve did, in the solver's own residual norm.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolveReport {
    /// `fd`, `fpi`, `ams`, `junction`, `continuation`, ...
    pub solver: &'static str,
    pub termination: Termination,
    pub iterations: usize,
    /// The residual norm at the returned iterate.
    pub residual: f64,
    pub rhs_evaluations: usize,
    pub jacobian_evaluations: usize,
    pub wall_ms: f64,
    /// The residual norm of the initial iterate and after each iteration.
    pub history: Vec<f64>,
}

impl SolveReport {
    /// A report with nothing done yet.
    pub fn new(solver: &'static str) -> Self {
        Self {
            solver,
            termination: Termination::MaxIterations,
            iterations: 0,
            residual: f64::NAN,
            rhs_evaluations: 0,
            jacobian_evaluations: 0,
            wall_ms: 0.0,
            history: Vec::new(),
        }
    }
    pub fn converged(&self) -> bool {
        self.termination.converged()
    }
    /// Several solves of one solver as one: iterations, evaluations and wall time summed,
    /// the last residual and termination, the histories joined.
    pub fn absorb(&mut self, other: &SolveReport) {
        self.termination = other.termination;
        self.iterations += other.iterations;
        self.residual = other.residual;
        self.rhs_evaluations += other.rhs_evaluations;
        self.jacobian_evaluations += other.jacobian_evaluations;
        self.wall_ms += other.wall_ms;
        self.history.extend_from_slice(&other.history);
    }
}

/// A solver-specific report that has the common shape inside it.
pub trait Reported {
    fn solve_report(&self) -> SolveReport;
}

impl Reported for SolveReport {
    fn solve_report(&self) -> SolveReport {
        self.clone()
    }
}

/// Watches solvers: one call per iteration and per notable event. The default methods
/// ignore everything.
pub trait Observer: Sync {
    fn iteration(&self, solver: &str, iteration: usize, residual: f64) {
        let _ = (solver, iteration, residual);
    }
    fn event(&self, solver: &str, message: fmt::Arguments<'_>) {
        let _ = (solver, message);
    }
}

/// Observes nothing.
pub struct Silent;
impl Observer for Silent {}

/// Prints every iteration and event on stderr, one line each (`ASCENT_DEBUG=1`).
pub struct Stderr;
impl Observer for Stderr {
    fn iteration(&self, solver: &str, iteration: usize, residual: f64) {
        eprintln!("[{solver}] iteration {iteration}: residual {residual:.3e}");
    }
    fn event(&self, solver: &str, message: fmt::Arguments<'_>) {
        eprintln!("[{solver}] {message}");
    }
}

/// The process's diagnostics observer: [`Stderr`] when the environment variable
/// `ASCENT_DEBUG` is set, else [`Silent`] (read once).
pub fn diagnostics() -> &'static dyn Observer {
    static DEBUG: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    if *DEBUG.get_or_init(|| std::env::var_os("ASCENT_DEBUG").is_some()) {
        &Stderr
    } else {
        &Silent
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absorb_sums_work_and_keeps_the_last_state() {
        let mut a = SolveReport::new("fd");
        a.iterations = 3;
        a.wall_ms = 1.0;
        a.history = vec![1.0, 0.1];
        let mut b = SolveReport::new("fd");
        b.termination = Termination::Converged;
        b.iterations = 2;
        b.residual = 1e-12;
        b.rhs_evaluations = 7;
        b.wall_ms = 0.5;
        b.history = vec![0.1, 1e-12];
        a.absorb(&b);
        assert_eq!(a.iterations, 5);
        assert_eq!(a.rhs_evaluations, 7);
        assert!(a.converged() && a.residual == 1e-12 && a.wall_ms == 1.5);
        assert_eq!(a.history.len(), 4);
    }

    #[test]
    fn terminations_read_as_words() {
        assert_eq!(
            Termination::MaxIterations.to_string(),
            "iteration limit reached"
        );
        assert_eq!(
            serde_json::to_string(&Termination::LineSearchFailed).unwrap(),
            "\"line_search_failed\""
        );
    }
}
