//! Engine cut-off on a target condition: the specific orbital energy reaching the
//! target's, and the steering the truth simulator flies in one stretch of a cycle (the
//! plan's commands plus that condition in the last burn).

use super::plan::PlanSteering;
use crate::mission::{Mission, OrbitElement, TargetKind};
use crate::truth::{Command, Steering, TruthState};

/// Cut-off where the energy E = V^2/2 - mu/r rises through the target's
/// E* = -mu/(2 a*) (vis-viva), a* = r*/(1 - e*) for insertion at perigee (Eq. 4.16).
/// Fixing E fixes a exactly; the other elements are what guidance made of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyCutoff {
    pub mu_m3_s2: f64,
    /// Target semi-major axis a* (m).
    pub semi_major_axis_m: f64,
}

impl EnergyCutoff {
    /// The condition for a mission's target, if the target fixes a* (kinds `four` and
    /// `five`; `elements` only with `a` among its elements).
    pub fn for_mission(mission: &Mission) -> Option<Self> {
        let t = &mission.target;
        let fixes_a = match t.kind {
            TargetKind::Four | TargetKind::Five => true,
            TargetKind::Elements => t.elements.contains(&OrbitElement::SemiMajorAxis),
        };
        let r_star = t.insertion_radius_m(&mission.planet);
        fixes_a.then(|| Self {
            mu_m3_s2: mission.planet.mu_m3_s2,
            semi_major_axis_m: r_star / (1.0 - t.eccentricity),
        })
    }

    /// (E - E*) / |E*|: negative before the cut-off, zero at it.
    pub fn value(&self, state: &TruthState) -> f64 {
        let target = -self.mu_m3_s2 / (2.0 * self.semi_major_axis_m);
        let e = 0.5 * state.velocity_mps.norm_squared() - self.mu_m3_s2 / state.position_m.norm();
        (e - target) / target.abs()
    }
}

/// The plan's steering, with the cut-off condition armed while `cutoff_segment` burns.
pub struct CycleSteering<'a> {
    pub plan: &'a dyn PlanSteering,
    pub cutoff: Option<EnergyCutoff>,
    pub cutoff_segment: usize,
}

impl Steering for CycleSteering<'_> {
    fn command(&mut self, t_s: f64, state: &TruthState) -> Command {
        self.plan.command(t_s, state)
    }

    fn cutoff_value(&mut self, _t_s: f64, state: &TruthState) -> Option<f64> {
        if state.segment == self.cutoff_segment {
            self.cutoff.map(|c| c.value(state))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn energy_condition_changes_sign_at_the_target_semi_major_axis() {
        let c = EnergyCutoff {
            mu_m3_s2: 3.986004418e14,
            semi_major_axis_m: 6.6e6,
        };
        // At perigee r = a(1 - e) of an e = 0.01 orbit: vis-viva V^2 = mu (2/r - 1/a).
        let r = 6.6e6 * 0.99;
        let v = (c.mu_m3_s2 * (2.0 / r - 1.0 / 6.6e6)).sqrt();
        let at = |speed: f64| TruthState {
            t_s: 0.0,
            position_m: Vector3::new(r, 0.0, 0.0),
            velocity_mps: Vector3::new(0.0, speed, 0.0),
            mass_kg: 1.0,
            segment: 0,
            segment_propellant_used_kg: 0.0,
        };
        assert!(c.value(&at(v)).abs() < 1e-14);
        assert!(c.value(&at(v - 1.0)) < 0.0 && c.value(&at(v + 1.0)) > 0.0);
        // dValue/dV = V/|E*| (central difference, h = 1e-3 m/s, tolerance 1e-9 relative).
        let h = 1e-3;
        let d = (c.value(&at(v + h)) - c.value(&at(v - h))) / (2.0 * h);
        let e_star = c.mu_m3_s2 / (2.0 * 6.6e6);
        assert!((d / (v / e_star) - 1.0).abs() < 1e-9, "{d}");
    }
}
