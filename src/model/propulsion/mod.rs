//! Propulsion: thrust and mass flow (Eqs. 3.1, 3.5), the back-pressure spline (Sec. 3.2),
//! the throttle laws of the path constraints (Eqs. 3.37, 3.39-3.42, 4.36) and the
//! constant-acceleration arc (Sec. 4.3.2, Eqs. 4.38-4.47).
//!
//! Thrust goes through [`Engine`], built once per segment, so that the DeltaT(h) spline
//! is fitted once rather than at every evaluation.

mod arc;
mod spline;
mod throttle;

pub use arc::ConstantAccelArc;
pub use spline::BackPressureSpline;
pub use throttle::{axial_limited_throttle, q_limited_throttle, q_rate_coefficients, QRateInputs};

use crate::model::vehicle::ThrustSegment;

/// Mass flow (kg/s) at throttle `throttle`: eta times the full-throttle flow (docs/model.md;
/// Eq. 3.1 with the segment's full flow standing for T_vac / (g0 Isp)).
pub fn mass_flow_kg_s(seg: &ThrustSegment, throttle: f64) -> f64 {
    throttle * seg.mass_flow_kg_s
}

/// One thrust segment's engine, ready to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    /// Full-throttle vacuum thrust T_vac (N).
    pub vacuum_thrust_n: f64,
    /// Full-throttle mass flow (kg/s).
    pub full_mass_flow_kg_s: f64,
    back_pressure: Option<BackPressureSpline>,
}

impl Engine {
    /// Builds the engine of a segment: T_vac and the mass flow must be finite and > 0,
    /// and a back-pressure table must fit ([`BackPressureSpline::new`]).
    pub fn new(seg: &ThrustSegment) -> Result<Self, String> {
        for (name, v) in [
            ("vacuum_thrust_n", seg.vacuum_thrust_n),
            ("mass_flow_kg_s", seg.mass_flow_kg_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "segment {}: {name} = {v}: must be finite and > 0",
                    seg.name
                ));
            }
        }
        let back_pressure = match &seg.back_pressure {
            Some(t) => {
                Some(BackPressureSpline::new(t).map_err(|e| format!("segment {}: {e}", seg.name))?)
            }
            None => None,
        };
        Ok(Self {
            vacuum_thrust_n: seg.vacuum_thrust_n,
            full_mass_flow_kg_s: seg.mass_flow_kg_s,
            back_pressure,
        })
    }

    /// DeltaT(h) (N) and its slope (N/m); zero without a table.
    pub fn delta_thrust_n(&self, altitude_m: f64) -> (f64, f64) {
        self.back_pressure
            .as_ref()
            .map_or((0.0, 0.0), |s| s.eval(altitude_m))
    }

    /// Thrust (N) T = eta T_vac + DeltaT(h), Eq. 3.5 (dimensional).
    pub fn thrust_n(&self, throttle: f64, altitude_m: f64) -> f64 {
        throttle * self.vacuum_thrust_n + self.delta_thrust_n(altitude_m).0
    }

    /// dT/dh (N/m) = dDeltaT/dh (the throttle term does not depend on altitude).
    pub fn thrust_slope_n_per_m(&self, altitude_m: f64) -> f64 {
        self.delta_thrust_n(altitude_m).1
    }

    /// Mass flow (kg/s) at `throttle`.
    pub fn mass_flow_kg_s(&self, throttle: f64) -> f64 {
        throttle * self.full_mass_flow_kg_s
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::model::vehicle::{BackPressure, BurnLength};

    /// Stage 2 of the generic vehicle (Table 6.1).
    pub(crate) fn stage2() -> ThrustSegment {
        ThrustSegment {
            name: "stage 2".into(),
            vacuum_thrust_n: 1_535_333.33,
            mass_flow_kg_s: 183.33,
            propellant_kg: 38_168.39,
            jettison_kg: 0.0,
            burn: BurnLength::Depletion,
            atmospheric: false,
            back_pressure: None,
            continues_previous: false,
        }
    }

    #[test]
    fn thrust_and_flow_follow_eq_3_5() {
        let mut seg = stage2();
        let e = Engine::new(&seg).unwrap();
        assert_eq!(e.thrust_n(0.5, 1e4), 0.5 * 1_535_333.33);
        assert_eq!(e.thrust_slope_n_per_m(1e4), 0.0);
        assert_eq!(e.mass_flow_kg_s(0.4), 0.4 * 183.33);
        assert_eq!(mass_flow_kg_s(&seg, 0.4), 0.4 * 183.33);
        seg.back_pressure = Some(BackPressure {
            altitude_m: vec![0.0, 10_000.0, 20_000.0],
            delta_thrust_n: vec![-2.0e5, -5.0e4, 0.0],
        });
        let e = Engine::new(&seg).unwrap();
        assert_eq!(e.thrust_n(1.0, 0.0), 1_535_333.33 - 2.0e5);
        assert_eq!(e.thrust_n(1.0, 3.0e4), 1_535_333.33);
        let (h, step) = (7_000.0, 0.01);
        let fd = (e.thrust_n(0.7, h + step) - e.thrust_n(0.7, h - step)) / (2.0 * step);
        // Step 0.01 m on a cubic: rounding eps 1.5e6 / 0.01 ~ 3e-8 N/m; tolerance 1e-6 N/m.
        assert!((e.thrust_slope_n_per_m(h) - fd).abs() < 1e-6);
    }

    #[test]
    fn engine_rejects_bad_segments() {
        let mut seg = stage2();
        seg.mass_flow_kg_s = 0.0;
        assert!(Engine::new(&seg)
            .unwrap_err()
            .contains("mass_flow_kg_s = 0"));
        let mut seg = stage2();
        seg.back_pressure = Some(BackPressure {
            altitude_m: vec![0.0],
            delta_thrust_n: vec![0.0],
        });
        assert!(Engine::new(&seg)
            .unwrap_err()
            .starts_with("segment stage 2: back pressure"));
    }
}
