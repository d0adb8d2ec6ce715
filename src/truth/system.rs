//! One flight phase as an ODE system for the integrator: Eq. 3.1 in scaled variables.
//!
//! State y = (r / R0, V / sqrt(R0 g0), m / m_ref) with R0 and sqrt(R0 g0) the Sec. 3.2
//! units ([`crate::model::units::Scales`]) and m_ref the mass at the start of the flight, so that
//! every component is O(1) and one relative and one absolute tolerance fit them all. Time
//! stays in seconds, so event times and the stop time are exact in seconds.

use super::error::TruthError;
use super::model::{Flow, TruthModel};
use super::state::{Sample, TruthState};
use super::steering::Steering;
use crate::model::units::{Scales, G_STD_MPS2};
use crate::numerics::integrate::{Direction, EventSpec, OdeSystem};
use nalgebra::{SVector, Vector3};

/// Dimension of the integrated state.
pub const DIM: usize = 7;
pub type Y = SVector<f64, DIM>;

/// Index of the depletion event (used propellant reaches the load; burns only).
pub const EVENT_DEPLETION: usize = 0;
/// Index of the ground-impact event (altitude falls below -1 m).
pub const EVENT_IMPACT: usize = 1;
/// Index of the steering's cut-off condition ([`Steering::cutoff_value`]; burns only).
pub const EVENT_CUTOFF: usize = 2;

/// Units of the integrated state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateScale {
    pub length_m: f64,
    pub speed_mps: f64,
    pub mass_kg: f64,
}

impl StateScale {
    pub fn new(scales: &Scales, mass_kg: f64) -> Self {
        Self {
            length_m: scales.length_m,
            speed_mps: scales.speed_mps,
            mass_kg,
        }
    }
    pub fn encode(&self, s: &TruthState) -> Y {
        let r = s.position_m / self.length_m;
        let v = s.velocity_mps / self.speed_mps;
        Y::from_column_slice(&[r.x, r.y, r.z, v.x, v.y, v.z, s.mass_kg / self.mass_kg])
    }
}

/// One phase: a burn of `segment` or, with `segment` None, a coast.
pub struct PhaseSystem<'a> {
    pub model: &'a TruthModel,
    pub steering: &'a mut dyn Steering,
    pub phase: usize,
    pub segment: Option<usize>,
    pub scale: StateScale,
    /// Segment index carried by the states of this phase.
    pub state_segment: usize,
    /// Propellant used and mass at the phase start: used = used0 + (m0 - m).
    pub used0_kg: f64,
    pub m0_kg: f64,
    /// The first model error met inside the derivative (the integrator then sees NaN).
    pub fault: Option<TruthError>,
}

impl PhaseSystem<'_> {
    /// The SI state at (t, y).
    pub fn state(&self, t_s: f64, y: &Y) -> TruthState {
        let mass_kg = y[6] * self.scale.mass_kg;
        let used = match self.segment {
            Some(_) => self.used0_kg + (self.m0_kg - mass_kg),
            None => self.used0_kg,
        };
        TruthState {
            t_s,
            position_m: Vector3::new(y[0], y[1], y[2]) * self.scale.length_m,
            velocity_mps: Vector3::new(y[3], y[4], y[5]) * self.scale.speed_mps,
            mass_kg,
            segment: self.state_segment,
            segment_propellant_used_kg: used,
        }
    }

    /// The model at a state, with the steering command in a burn.
    pub fn flow(&mut self, s: &TruthState) -> Result<Flow, TruthError> {
        if s.mass_kg.is_nan() || s.mass_kg <= 0.0 {
            return Err(TruthError::NoMass {
                phase: self.phase,
                t_s: s.t_s,
                mass_kg: s.mass_kg,
            });
        }
        let command = self.segment.map(|_| self.steering.command(s.t_s, s));
        self.model.flow(self.segment, command.as_ref(), s)
    }

    /// An output sample at (t, y).
    pub fn sample(&mut self, t_s: f64, y: &Y) -> Result<Sample, TruthError> {
        let s = self.state(t_s, y);
        let f = self.flow(&s)?;
        Ok(Sample {
            t_s,
            phase: self.phase,
            segment: self.segment,
            r_m: s.position_m,
            v_mps: s.velocity_mps,
            mass_kg: s.mass_kg,
            throttle: f.throttle,
            thrust_n: f.thrust_n,
            ub: f.body_axis,
            altitude_m: f.altitude_m,
            speed_mps: s.velocity_mps.norm(),
            vrel_mps: f.vrel_mps.norm(),
            fpa_deg: s.flight_path_angle_deg(),
            alpha_deg: f.alpha_rad.to_degrees(),
            q_pa: f.q_pa,
            axial_accel_g: f.thrust_n / s.mass_kg / G_STD_MPS2,
            mach: f.mach,
        })
    }
}

impl OdeSystem<DIM> for PhaseSystem<'_> {
    /// Eq. 3.1: r' = V, V' = -mu r/|r|^3 + (T 1_b + A + N)/m, m' = -mdot, scaled.
    fn derivative(&mut self, t_s: f64, y: &Y) -> Y {
        let s = self.state(t_s, y);
        match self.flow(&s) {
            Ok(f) => {
                let v = s.velocity_mps / self.scale.length_m;
                let a = f.accel_mps2 / self.scale.speed_mps;
                Y::from_column_slice(&[
                    v.x,
                    v.y,
                    v.z,
                    a.x,
                    a.y,
                    a.z,
                    -f.mass_flow_kg_s / self.scale.mass_kg,
                ])
            }
            Err(e) => {
                self.fault.get_or_insert(e);
                Y::repeat(f64::NAN)
            }
        }
    }

    fn event_count(&self) -> usize {
        3
    }

    fn event_spec(&self, index: usize) -> EventSpec {
        match index {
            EVENT_DEPLETION | EVENT_CUTOFF => EventSpec::new(Direction::Rising, true),
            _ => EventSpec::new(Direction::Falling, true),
        }
    }

    fn event_value(&mut self, index: usize, t_s: f64, y: &Y) -> f64 {
        match (index, self.segment) {
            (EVENT_DEPLETION, Some(k)) => {
                let s = self.state(t_s, y);
                (s.segment_propellant_used_kg - self.model.vehicle.segments[k].propellant_kg)
                    / self.scale.mass_kg
            }
            (EVENT_DEPLETION, None) | (EVENT_CUTOFF, None) => -1.0,
            (EVENT_CUTOFF, Some(_)) => {
                let s = self.state(t_s, y);
                self.steering.cutoff_value(t_s, &s).unwrap_or(-1.0)
            }
            _ => {
                let r = Vector3::new(y[0], y[1], y[2]).norm() * self.scale.length_m;
                (r - self.model.planet.radius_m + 1.0) / self.scale.length_m
            }
        }
    }

    fn step_accepted(&mut self, t_s: f64, y: &Y) {
        let s = self.state(t_s, y);
        self.steering.step_accepted(t_s, &s);
    }
}
