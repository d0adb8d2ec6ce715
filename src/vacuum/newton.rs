//! Modified Newton method with step halving, Eqs. 5.85-5.87.
//!
//! Direction: J dz = -S (Eq. 5.85 prints J dz = S with the update z + sigma dz; the sign
//! is that of a Newton step). Step: sigma = 2^-j, the largest for which |S|^2 decreases
//! (Eq. 5.86), and the trial point must keep every free duration inside its bounds
//! (coasts >= 0, last burn within its propellant). Convergence: |S| <= tolerance.

use super::shooting::Problem;
use nalgebra::DVector;
use serde::Serialize;
use std::time::Instant;

pub use crate::solver::Termination;
use crate::solver::{Reported, SolveReport};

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
    let feasible = |z: &DVector<f64>| bounds.iter().all(|&(i, max)| z[i] >= 0.0 && z[i] <= max);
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
    let Ok((mut s, mut jac)) = problem.evaluate(&z, true) else {
        return finish(report, Termination::PropagationFailed, z);
    };
    let mut norm2 = s.norm_squared();
    report.residual_norm = norm2.sqrt();
    report.history.push(report.residual_norm);
    while report.iterations < max_iterations {
        if report.residual_norm <= tolerance {
            return finish(report, Termination::Converged, z);
        }
        let Some(dz) = jac.take().and_then(|j| j.lu().solve(&(-&s))) else {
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
                        accepted = Some(trial);
                        break;
                    }
                }
            }
            sigma *= 0.5;
        }
        let Some(trial) = accepted else {
            return finish(report, Termination::LineSearchFailed, z);
        };
        z = trial;
        let Ok((s2, j2)) = problem.evaluate(&z, true) else {
            return finish(report, Termination::PropagationFailed, z);
        };
        (s, jac) = (s2, j2);
        norm2 = s.norm_squared();
        report.residual_norm = norm2.sqrt();
        report.history.push(report.residual_norm);
    }
    let term = if report.residual_norm <= tolerance {
        Termination::Converged
    } else {
        Termination::MaxIterations
    };
    finish(report, term, z)
}
