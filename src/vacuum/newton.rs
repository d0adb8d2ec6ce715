//! Modified Newton method with step halving, Eqs. 5.85-5.87.
//!
//! Direction: J dz = -S (Eq. 5.85 prints J dz = S with the update z + sigma dz; the sign
//! is that of a Newton step). Step: sigma = 2^-j, the largest for which |S|^2 decreases
//! (Eq. 5.86), and the trial point must keep every free duration non-negative and the last
//! burn within [`OVERSHOOT`] times its propellant limit: the iterates may pass the limit
//! (the thrust law runs on past it), so an optimum that ends just inside the limit is
//! reached from either side. Convergence: |S| <= tolerance; a converged burn longer than its
//! limit is [`Termination::PropellantLimit`] (the target is out of reach with that load).

use super::shooting::Problem;
use nalgebra::DVector;
use serde::Serialize;
use std::time::Instant;

pub use crate::solver::Termination;
use crate::solver::{Reported, SolveReport};

/// How far past its propellant limit the last burn may run during the iterations.
pub const OVERSHOOT: f64 = 1.25;

/// Statistics of a solve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NewtonReport {
    pub termination: Termination,
    pub iterations: usize,
    pub residual_norm: f64,
    pub wall_ms: f64,
    /// |S| after each iteration, starting with the initial guess.
    pub history: Vec<f64>,
}

impl NewtonReport {
    pub fn converged(&self) -> bool {
        self.termination == Termination::Converged
    }
}

impl Reported for NewtonReport {
    /// The Newton iteration in the common shape (the residual is |S|).
    fn solve_report(&self) -> SolveReport {
        SolveReport {
            termination: self.termination,
            iterations: self.iterations,
            residual: self.residual_norm,
            wall_ms: self.wall_ms,
            history: self.history.clone(),
            ..SolveReport::new("ams")
        }
    }
}

/// Solve S(z) = 0 from z0.
pub fn solve(
    problem: &Problem,
    z0: DVector<f64>,
    tolerance: f64,
    max_iterations: usize,
) -> (DVector<f64>, NewtonReport) {
    let start = Instant::now();
    let bounds = problem.duration_bounds();
    let feasible = |z: &DVector<f64>| {
        bounds
            .iter()
            .all(|&(i, max)| z[i] >= 0.0 && z[i] <= OVERSHOOT * max)
    };
    let within = |z: &DVector<f64>| bounds.iter().all(|&(i, max)| z[i] <= max * (1.0 + 1e-12));
    let mut z = z0;
    let mut report = NewtonReport {
        termination: Termination::MaxIterations,
        iterations: 0,
        residual_norm: f64::NAN,
        wall_ms: 0.0,
        history: Vec::new(),
    };
    let finish = |mut r: NewtonReport, term: Termination, z: DVector<f64>| {
        r.termination = term;
        r.wall_ms = start.elapsed().as_secs_f64() * 1e3;
        (z, r)
    };
    // The Jacobian is formed only where a step is taken: the residual alone (the same
    // numbers, [`Problem::evaluate`] without partials) decides convergence, at the start
    // and at each accepted trial point, whose residual the step search already has.
    let Ok((mut s, _)) = problem.evaluate(&z, false) else {
        return finish(report, Termination::PropagationFailed, z);
    };
    let mut norm2 = s.norm_squared();
    report.residual_norm = norm2.sqrt();
    report.history.push(report.residual_norm);
    while report.iterations < max_iterations {
        if report.residual_norm <= tolerance {
            let term = if within(&z) {
                Termination::Converged
            } else {
                Termination::PropellantLimit
            };
            return finish(report, term, z);
        }
        let Ok((_, jac)) = problem.evaluate(&z, true) else {
            return finish(report, Termination::PropagationFailed, z);
        };
        let Some(dz) = jac.and_then(|j| j.lu().solve(&(-&s))) else {
            return finish(report, Termination::SingularJacobian, z);
        };
        report.iterations += 1;
        let mut sigma = 1.0;
        let mut accepted = None;
        for _ in 0..=40 {
            let trial = &z + &dz * sigma;
            if feasible(&trial) {
                if let Ok((st, _)) = problem.evaluate(&trial, false) {
                    if st.norm_squared() < norm2 {
                        accepted = Some((trial, st));
                        break;
                    }
                }
            }
            sigma *= 0.5;
        }
        let Some((trial, st)) = accepted else {
            return finish(report, Termination::LineSearchFailed, z);
        };
        (z, s) = (trial, st);
        norm2 = s.norm_squared();
        report.residual_norm = norm2.sqrt();
        report.history.push(report.residual_norm);
    }
    let term = if report.residual_norm <= tolerance && within(&z) {
        Termination::Converged
    } else if report.residual_norm <= tolerance {
        Termination::PropellantLimit
    } else {
        Termination::MaxIterations
    };
    finish(report, term, z)
}
