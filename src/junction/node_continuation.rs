//! Dog-leg ascents: a continuation on the target's node where the cold start fails.
//!
//! A target that fixes the node (kind `five`, or `elements` with `"raan"`) has a plane
//! that misses the launch site at lift-off unless its node was chosen for the site: the
//! vehicle must turn its plane in flight (a dog-leg). The cold start of Sec. 7.3 flies
//! its lift-off guess in a plane through the pad ([`liftoff::guess_plane`]), so from that
//! guess's x(tau_1) the first vacuum solve of the junction iteration (Sec. 5.1) must make
//! the whole plane change with the upper stages alone. Past a few degrees it does not
//! converge, or finds the target out of reach, where the optimal ascent turns part of the
//! plane during the atmospheric phase (the dog-leg mission of `missions/dogleg.toml` with
//! its node 11 deg east of the site's plane: the cold vacuum solve says 189 kg short, the
//! continuation plans it).
//!
//! So when the junction iteration fails at iteration 0 on such a target, the plan is
//! continued in the node: Omega(s) = Omega_pad + s (Omega* - Omega_pad), s from 0 (the
//! node of the plane through the pad, [`liftoff::pad_plane_node_rad`]: an in-plane ascent,
//! which the cold start solves) to 1 (the target), each plan warm-started from the last
//! converged one (its vacuum solution, its atmospheric nodes and junction secants). The
//! steps are those of the aerodynamic continuation ([`super::homotopy`]): the first
//! [`FIRST_STEP`], doubled after a converged plan, halved after a failed one; below
//! [`MIN_STEP`] the continuation stops and reports the node it reached and why the next
//! step failed (for a target beyond the vehicle, the propellant shortfall there).

use super::{plan_with_history, AscentPlan, JunctionError, JunctionInput, JunctionOptions};
use crate::endo::problem::ThrustHistory;
use crate::mission::{OrbitElement, Target, TargetKind};
use crate::solver::diagnostics;
use crate::vacuum::liftoff;

/// The first step in s.
pub const FIRST_STEP: f64 = 0.25;
/// Factor on the step after a converged plan.
pub const GROWTH: f64 = 2.0;
/// Smallest step before the continuation gives up.
pub const MIN_STEP: f64 = 1.0 / 64.0;
/// Node offsets (rad) below which there is nothing to continue in.
pub const MIN_NODE_OFFSET_RAD: f64 = 1e-6;

/// Whether `target` fixes the node (the only case this continuation serves).
pub fn fixes_node(target: &Target) -> bool {
    match target.kind {
        TargetKind::Five => true,
        TargetKind::Elements => target.elements.contains(&OrbitElement::Raan),
        TargetKind::Four => false,
    }
}

/// The plan of the cold start that failed with `direct`, continued in the node; `direct`
/// itself when the continuation does not apply (the node is free, the failure is not the
/// vacuum solve of junction iteration 0, no plane of the target's inclination passes
/// through the pad, the target's node is that plane's) or cannot start (the in-plane
/// ascent from the same guess fails too: the guess, not the dog-leg, is the trouble).
pub fn rescue(
    input: &JunctionInput,
    opts: &JunctionOptions,
    history: &ThrustHistory,
    direct: JunctionError,
) -> Result<AscentPlan, JunctionError> {
    let v = &input.vacuum;
    let applies =
        matches!(direct, JunctionError::Vacuum { iteration: 0, .. }) && fixes_node(&v.target);
    let (Some(target_deg), Some(pad_rad), true) = (
        v.target.raan_deg,
        liftoff::pad_plane_node_rad(&v.planet, &v.site, &v.target),
        applies,
    ) else {
        return Err(direct);
    };
    let pad_deg = pad_rad.to_degrees();
    // The offset the short way round.
    let d = (target_deg - pad_deg).to_radians();
    let offset_deg = d.sin().atan2(d.cos()).to_degrees();
    if offset_deg.abs() < MIN_NODE_OFFSET_RAD.to_degrees() {
        return Err(direct);
    }
    let at = |s: f64| {
        let mut i = input.clone();
        i.vacuum.target.raan_deg = Some(pad_deg + s * offset_deg);
        i
    };
    let mut plans = 1;
    // Where the in-plane start fails too, the guess fails whatever the node: its own
    // failure says more than the continuation's.
    let Ok(mut warm) = plan_with_history(&at(0.0), history.clone(), opts, None) else {
        return Err(direct);
    };
    let (mut s, mut step) = (0.0, FIRST_STEP);
    loop {
        let next = (s + step).min(1.0);
        plans += 1;
        match plan_with_history(&at(next), history.clone(), opts, Some(&warm)) {
            Ok(p) => {
                diagnostics().event(
                    "node continuation",
                    format_args!("s = {next:.4}: node {:.4} deg", pad_deg + next * offset_deg),
                );
                warm = p;
                s = next;
                if s >= 1.0 {
                    return Ok(warm);
                }
                step *= GROWTH;
            }
            Err(e) => {
                if step / 2.0 < MIN_STEP {
                    return Err(JunctionError::NodeContinuation {
                        pad_deg,
                        target_deg,
                        reached_deg: pad_deg + s * offset_deg,
                        plans,
                        direct: Box::new(direct),
                        last: Box::new(e),
                    });
                }
                step /= 2.0;
            }
        }
    }
}
