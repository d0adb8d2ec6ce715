//! Initial guesses for the vacuum problem, built from the mission alone (no number is
//! tuned per case).
//!
//! 1. The target plane: for five constraints, the plane of 1_H1 (Eq. 4.27); for four, the
//!    plane through the current position with the target inclination whose normal is
//!    nearest the current angular momentum.
//! 2. The primer at the start, p_V0 = cos(theta0) 1_h + sin(theta0) 1_r (1_h horizontal,
//!    downrange in the target plane), and p_r0 = k 1_r with k such that the primer's
//!    elevation above the start horizontal falls by theta0 + 15 deg over the powered
//!    flight: the linear-tangent shape of optimal vacuum steering (p_V' = -p_r, Eq. 4.7).
//!    theta0 runs through a fixed ladder (20, 35, 10, 0 deg) until one converges.
//! 3. Durations: each coast ends where the ballistic orbit from the end of the previous
//!    burn reaches the target radius (or its apoapsis, if lower); the last burn is the
//!    rocket-equation time for the speed deficit at the start of the burn, bounded by its
//!    propellant.
//! 4. The costate scale is set so that H(tau_f) = 0 holds at the guess (H is linear in the
//!    scale, Eq. 4.6); the nodes are filled by single shooting ([`Problem::shoot`]).

use super::burn::State;
use super::costate::{self, Costate};
use super::elements_target::ElementConstraint;
use super::shooting::{Arc, Duration, Problem};
use super::terminal;
use crate::mission::TargetKind;
use nalgebra::{DVector, Vector3};

/// The fixed ladder of initial primer elevations (deg).
pub const ELEVATION_LADDER_DEG: [f64; 4] = [20.0, 35.0, 10.0, 0.0];

/// Unit normal of the target plane (step 1).
pub fn target_plane_normal(problem: &Problem) -> Vector3<f64> {
    let t = &problem.target;
    let r0 = Vector3::new(problem.x0[0], problem.x0[1], problem.x0[2]);
    let v0 = Vector3::new(problem.x0[3], problem.x0[4], problem.x0[5]);
    let h0 = r0.cross(&v0).normalize();
    if t.kind == TargetKind::Five || t.h1.norm() > 0.5 {
        return t.h1;
    }
    if t.kind == TargetKind::Elements
        && !t
            .set
            .iter()
            .any(|c| matches!(c, ElementConstraint::Inclination(_)))
    {
        return h0;
    }
    planes_through(&r0, t.inclination_rad)
        .and_then(|[n_asc, n_desc]| {
            [n_asc, n_desc]
                .into_iter()
                .max_by(|a, b| a.dot(&h0).total_cmp(&b.dot(&h0)))
        })
        .unwrap_or(h0)
}

/// Unit normals of the two planes of inclination `inclination_rad` through `r0`, as
/// [ascending pass, descending pass]: the plane in which a prograde motion through `r0`
/// heads north (launch azimuth of Eq. 3.9 from a pad at `r0`) and the one in which it
/// heads south (Eq. 3.10). Their nodes are Omega = phi + a and phi + pi - a, with phi the
/// right ascension of `r0` and sin a = -tan(lat) cot(i). `None` when no such plane exists
/// (|lat| > i, or i = 0).
pub fn planes_through(r0: &Vector3<f64>, inclination_rad: f64) -> Option<[Vector3<f64>; 2]> {
    let (si, ci) = inclination_rad.sin_cos();
    let rho = r0.x.hypot(r0.y);
    let phi = r0.y.atan2(r0.x);
    let arg = -r0.z * ci / (rho * si);
    if !(-1.0..=1.0).contains(&arg) || si.abs() < 1e-9 {
        return None;
    }
    let a = arg.asin();
    let normal = |om: f64| Vector3::new(om.sin() * si, -om.cos() * si, ci);
    Some([normal(phi + a), normal(phi + std::f64::consts::PI - a)])
}

/// Longitude of the ascending node of the plane with unit normal `n` (rad, in (-pi, pi]):
/// n = (sin Omega sin i, -cos Omega sin i, cos i).
pub fn node_of_normal(n: &Vector3<f64>) -> f64 {
    n.x.atan2(-n.y)
}

/// Time for the ballistic orbit from (r, v) to reach radius `r_target` going up, or its
/// apoapsis if it does not get there (mu = 1).
fn time_to_radius(r: &Vector3<f64>, v: &Vector3<f64>, r_target: f64) -> f64 {
    let (rn, vr) = (r.norm(), r.dot(v) / r.norm());
    let energy = 0.5 * v.norm_squared() - 1.0 / rn;
    let h = r.cross(v).norm();
    if energy >= 0.0 {
        return ((r_target - rn) / vr.max(1e-3)).max(0.0);
    }
    let a = -0.5 / energy;
    let e = (1.0 - h * h / a).max(0.0).sqrt();
    let ra = a * (1.0 + e);
    let rt = r_target.min(ra);
    let ecc_anom = |rr: f64| ((1.0 - rr / a) / e.max(1e-12)).clamp(-1.0, 1.0).acos();
    let (e0, e1) = (ecc_anom(rn), ecc_anom(rt));
    let e0 = if vr >= 0.0 { e0 } else { -e0 };
    let m = |ea: f64| ea - e * ea.sin();
    ((m(e1) - m(e0)) * a.powf(1.5)).max(0.0)
}

/// A full initial z for one primer elevation `theta0_rad` (steps 2-4).
pub fn guess(problem: &Problem, theta0_rad: f64) -> Option<DVector<f64>> {
    guess_in_plane(problem, &target_plane_normal(problem), theta0_rad)
}

/// [`guess`] with the target plane of step 1 given: unit normal `n`.
pub fn guess_in_plane(
    problem: &Problem,
    n: &Vector3<f64>,
    theta0_rad: f64,
) -> Option<DVector<f64>> {
    let r0 = Vector3::new(problem.x0[0], problem.x0[1], problem.x0[2]);
    let ur = r0.normalize();
    let uh = n.cross(&ur).normalize();
    // Durations, found by flying the guessed steering arc by arc.
    let mut durations: Vec<f64> = Vec::with_capacity(problem.arcs.len());
    let powered: f64 = problem
        .arcs
        .iter()
        .map(|a| match a {
            Arc::Burn {
                duration: Duration::Fixed(t),
                ..
            } => *t,
            Arc::Burn { thrust, .. } => 0.3 * thrust.mass0_kg / thrust.flow_kg,
            Arc::Coast { .. } => 0.0,
        })
        .sum();
    let k = (theta0_rad + 15f64.to_radians()) / powered.max(1e-3);
    let mut p0 = costate::join(&(k * ur), &(theta0_rad.cos() * uh + theta0_rad.sin() * ur));
    let (mut x, mut p): (State, Costate) = (problem.x0, p0);
    for (i, arc) in problem.arcs.iter().enumerate() {
        let r = Vector3::new(x[0], x[1], x[2]);
        let v = Vector3::new(x[3], x[4], x[5]);
        let t = match arc {
            Arc::Burn {
                duration: Duration::Fixed(t),
                ..
            } => *t,
            Arc::Coast { .. } => time_to_radius(&r, &v, problem.target.r_star),
            Arc::Burn {
                thrust,
                duration: Duration::Free { max },
                ..
            } => {
                let c = thrust.force_kg / thrust.flow_kg;
                let dv = (problem.target.v_star - v.norm()).max(0.02);
                let m1 = thrust.mass0_kg * (-dv / c).exp();
                ((thrust.mass0_kg - m1) / thrust.flow_kg).min(0.95 * max)
            }
        };
        durations.push(t);
        let end = problem.propagate_arc(i, &x, &p, t).ok()?;
        (x, p) = (end.x, end.p);
    }
    // Scale the costate so that H(tau_f) = 0 (H is affine in the scale).
    if let Some(Arc::Burn { thrust, .. }) = problem.arcs.last() {
        let tf = *durations.last()?;
        let omega = problem.arcs[problem.arcs.len() - 1].gravity().omega_at(tf);
        let base = terminal::final_hamiltonian(omega, &x, &p, thrust.accel(tf).0, 0.0);
        if base > 0.0 {
            p0 *= thrust.throttle(tf) / base;
        }
    }
    problem.shoot(&p0, &durations).ok()
}
