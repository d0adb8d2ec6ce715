//! Where the junction iteration of Sec. 5.1 starts: the first x(tau_1) and the first
//! atmospheric profile. From lift-off without a plan, the lift-off vacuum guess of
//! Sec. 7.3 ([`crate::vacuum::liftoff`]), its time rescaled onto the grid, the costates by
//! Eq. 5.66 run back from p(tau_1); with a plan (a throttle update, an in-flight re-plan)
//! that plan's nodes on the new grid.

use super::{AscentPlan, InFlightStart, JunctionError, JunctionInput};
use crate::endo::bvp::{join, split, Boundary, Half, Y};
use crate::endo::problem::{EndoModel, ThrustHistory};
use crate::vacuum::costate;
use crate::vacuum::liftoff::{self, LiftoffSolution};
use crate::vacuum::plan::VacuumPlan;

/// The first iterate of the junction iteration.
pub(super) struct FirstIterate {
    /// x(tau_1)^(0).
    pub x1: Half,
    /// The atmospheric solver's first guess at the nodes of the grid.
    pub profile: Vec<Y>,
    /// The vacuum solution the first vacuum solve warm-starts from (the warm plan's).
    pub vacuum: Option<VacuumPlan>,
}

/// The first iterate on `grid` (whose p1 is not used): from `warm` when given (resampled
/// in time in flight, by burned propellant from lift-off, with x(tau0) = x0 in flight),
/// else from the lift-off guess of Sec. 7.3 (the mission's `[guess]` or the default
/// one). An in-flight start needs `warm`.
pub(super) fn first_iterate(
    input: &JunctionInput,
    model: &EndoModel,
    grid: &Boundary,
    warm: Option<&AscentPlan>,
    start: Option<&InFlightStart>,
) -> Result<FirstIterate, JunctionError> {
    match warm {
        Some(w) => {
            let profile = match start {
                Some(_) => {
                    let mut p = resample_in_time(w, grid);
                    let (_, p0) = split(&p[0]);
                    p[0] = join(&grid.x0, &p0);
                    p
                }
                None => resample_by_burn(w, model.history(), grid),
            };
            Ok(FirstIterate {
                x1: split(profile.last().expect("nodes")).0,
                profile,
                vacuum: Some(w.vacuum.clone()),
            })
        }
        None if start.is_some() => Err(JunctionError::NoFlownPlan),
        None => {
            let g = input
                .guess
                .clone()
                .unwrap_or_else(|| liftoff::default_guess(&input.vacuum));
            let sol = liftoff::solve(&input.vacuum, &g).map_err(JunctionError::Guess)?;
            Ok(FirstIterate {
                x1: sol.state_at_fraction(1.0),
                profile: initial_profile(&sol, grid),
                vacuum: None,
            })
        }
    }
}

/// `plan`'s nodes interpolated linearly in time at the n + 1 nodes of `bc`
/// (clamped to its own grid where the new one reaches beyond it).
fn resample_in_time(plan: &AscentPlan, bc: &Boundary) -> Vec<Y> {
    (0..=bc.n)
        .map(|i| {
            plan.node_at(if bc.is_uniform() {
                bc.tau0 + (bc.tau1 - bc.tau0) * i as f64 / bc.n as f64
            } else {
                bc.tau(i)
            })
        })
        .collect()
}

/// `plan`'s nodes at the n + 1 nodes of [0, tau_1] of `history` (a new throttle history of
/// the same vehicle from lift-off), each taken where `plan` had burned the same propellant
/// ([`ThrustHistory::time_at_same_burn`]), interpolated linearly in time: a throttle change
/// stretches the trajectory where it acts, not uniformly.
fn resample_by_burn(plan: &AscentPlan, history: &ThrustHistory, bc: &Boundary) -> Vec<Y> {
    let old = plan.model.history();
    let tau1 = history.tau1();
    (0..=bc.n)
        .map(|i| {
            let tau = if bc.is_uniform() {
                tau1 * i as f64 / bc.n as f64
            } else {
                tau1 * bc.fraction(i)
            };
            plan.node_at(old.time_at_same_burn(history, tau))
        })
        .collect()
}

/// The initial atmospheric profile from the lift-off guess: states rescaled in time onto
/// the grid, costates by Eq. 5.66 run back from p1 (Schuler frequency at the pad).
fn initial_profile(guess: &LiftoffSolution, bc: &Boundary) -> Vec<Y> {
    let r_pad = bc.x0.fixed_rows::<3>(0).norm();
    let w = r_pad.powf(-1.5);
    (0..=bc.n)
        .map(|i| {
            let s = bc.fraction(i);
            let x = guess.state_at_fraction(s);
            let p = costate::propagate(w, &bc.p1, bc.tau1 * (s - 1.0));
            join(&x, &p)
        })
        .collect()
}
