//! Steering input of the truth simulator: the body axis 1_b (thrust direction) and the
//! commanded throttle eta_c, as a function of time and state.
//!
//! The command is evaluated inside the derivative function, so a closed-form law
//! (e.g. a gravity turn, 1_b along V_r) is flown continuously. The integrator calls
//! [`Steering::command`] at every Runge-Kutta stage, including stages of steps it rejects,
//! at times that are not monotone, and again at output-sample times. A law with internal
//! state must therefore treat `command` as a pure function of its arguments and update its
//! state only in [`Steering::step_accepted`], which is called once per accepted step with
//! the state at the end of that step.
//!
//! Both phases that meet at a boundary evaluate the command at the boundary time (the
//! last stage of one, the first of the next). A law that switches there should switch on
//! the phase, which [`Steering::phase_started`] announces, rather than on the time.

use super::error::TruthError;
use super::state::{Phase, TruthState};
use nalgebra::Vector3;

/// One steering command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Body axis 1_b in ECI; any non-zero length (the simulator normalises it).
    pub body_axis_eci: Vector3<f64>,
    /// Commanded throttle eta_c in [eta_min, 1]; the truth may lower it further through the
    /// dynamic-pressure and axial-acceleration laws.
    pub throttle: f64,
}

/// A steering law.
pub trait Steering {
    /// The command at time `t_s` and state `state` (see the module docs on purity).
    fn command(&mut self, t_s: f64, state: &TruthState) -> Command;
    /// Called once per accepted integration step with the state at its end.
    fn step_accepted(&mut self, _t_s: f64, _state: &TruthState) {}
    /// Called when schedule phase `index` starts from `state`.
    fn phase_started(&mut self, _index: usize, _phase: &Phase, _state: &TruthState) {}
    /// A commanded cut-off condition for burns: the burn ends (event
    /// [`super::EventKind::CutoffCondition`]) where this value rises through zero, located
    /// on the dense output to [`super::EVENT_TOL_S`]. None (the default): no condition.
    /// Like [`Steering::command`], a pure function of its arguments.
    fn cutoff_value(&mut self, _t_s: f64, _state: &TruthState) -> Option<f64> {
        None
    }
}

impl<F> Steering for F
where
    F: FnMut(f64, &TruthState) -> Command,
{
    fn command(&mut self, t_s: f64, state: &TruthState) -> Command {
        self(t_s, state)
    }
}

/// A tabulated steering history: linear interpolation in time of the body axis (then
/// renormalised) and of the throttle; the first and last rows hold outside the table.
#[derive(Debug, Clone, PartialEq)]
pub struct SteeringTable {
    t_s: Vec<f64>,
    body_axis_eci: Vec<Vector3<f64>>,
    throttle: Vec<f64>,
}

impl SteeringTable {
    /// Rows (t_s, body axis in ECI, throttle). Times must be finite and strictly
    /// increasing, axes finite and non-zero, throttles finite; at least one row.
    pub fn new(rows: &[(f64, Vector3<f64>, f64)]) -> Result<Self, TruthError> {
        let bad = |row: usize, message: &str| {
            Err(TruthError::SteeringTable {
                row,
                message: message.to_string(),
            })
        };
        if rows.is_empty() {
            return bad(0, "the table needs at least one row");
        }
        for (k, (t, ub, eta)) in rows.iter().enumerate() {
            if !t.is_finite() || (k > 0 && *t <= rows[k - 1].0) {
                return bad(k, "times must be finite and strictly increasing");
            }
            let n = ub.norm();
            if !(n.is_finite() && n > 0.0) {
                return bad(k, "the body axis must be finite and non-zero");
            }
            if !eta.is_finite() {
                return bad(k, "the throttle must be finite");
            }
        }
        Ok(Self {
            t_s: rows.iter().map(|r| r.0).collect(),
            body_axis_eci: rows.iter().map(|r| r.1.normalize()).collect(),
            throttle: rows.iter().map(|r| r.2).collect(),
        })
    }

    /// The interpolated command at `t_s` (body axis renormalised to unit length; zero if
    /// two consecutive axes are opposite and `t_s` is at the midpoint).
    pub fn at(&self, t_s: f64) -> Command {
        let n = self.t_s.len();
        let (k, w) = if n == 1 || t_s <= self.t_s[0] {
            (0, 0.0)
        } else if t_s >= self.t_s[n - 1] {
            (n - 2, 1.0)
        } else {
            let k = self.t_s.partition_point(|&x| x <= t_s) - 1;
            (k, (t_s - self.t_s[k]) / (self.t_s[k + 1] - self.t_s[k]))
        };
        let j = (k + 1).min(n - 1);
        let ub = self.body_axis_eci[k] * (1.0 - w) + self.body_axis_eci[j] * w;
        let norm = ub.norm();
        Command {
            body_axis_eci: if norm > 0.0 { ub / norm } else { ub },
            throttle: self.throttle[k] * (1.0 - w) + self.throttle[j] * w,
        }
    }
}

impl Steering for SteeringTable {
    fn command(&mut self, t_s: f64, _state: &TruthState) -> Command {
        self.at(t_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_interpolates_and_renormalises() {
        let x = Vector3::x();
        let y = Vector3::y() * 2.0;
        let table = SteeringTable::new(&[(0.0, x, 1.0), (10.0, y, 0.5)]).unwrap();
        let c = table.at(5.0);
        let s = 0.5f64.sqrt();
        assert!((c.body_axis_eci - Vector3::new(s, s, 0.0)).norm() < 1e-15);
        assert!((c.throttle - 0.75).abs() < 1e-15);
        assert_eq!(table.at(-1.0).body_axis_eci, x);
        assert_eq!(table.at(20.0).body_axis_eci, Vector3::y());
        assert_eq!(table.at(20.0).throttle, 0.5);
        let one = SteeringTable::new(&[(3.0, y, 0.8)]).unwrap();
        assert_eq!(one.at(100.0).body_axis_eci, Vector3::y());
    }

    #[test]
    fn table_rejects_bad_rows() {
        let x = Vector3::x();
        assert!(SteeringTable::new(&[]).is_err());
        let e = SteeringTable::new(&[(0.0, x, 1.0), (0.0, x, 1.0)]).unwrap_err();
        assert!(matches!(e, TruthError::SteeringTable { row: 1, .. }), "{e}");
        let e = SteeringTable::new(&[(0.0, Vector3::zeros(), 1.0)]).unwrap_err();
        assert!(matches!(e, TruthError::SteeringTable { row: 0, .. }));
        assert!(SteeringTable::new(&[(0.0, x, f64::NAN)]).is_err());
    }
}
