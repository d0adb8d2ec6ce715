//! Parts dropped at a flight condition (a payload fairing jettisoned at an altitude, or
//! once the dynamic pressure has fallen below a value), and how such a drop is placed into
//! a vehicle's thrust segments once its time is known.
//!
//! Sec. 3.2 prescribes thrust and mass as functions of time: a drop is a mass jump at a
//! segment end. A condition drop's time depends on the trajectory, so the planner finds it
//! by a fixed point (`crate::app::drops`): plan, find where the planned flight meets the
//! condition, place the drop there ([`Vehicle::with_drops_at`]), plan again.

use super::vehicle::{
    BurnLength, ConditionDrop, DropCondition, DropPlacementError, Vehicle, SAME_TIME_S,
};

/// Why the condition drops could not be placed by the planner's fixed point
/// (`crate::app::drops`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DropError {
    #[error(
        "part \"{part}\" drops at a flight condition, which needs a plan from lift-off; from a [start] state give its drop as {{ time_s = ... }}"
    )]
    NeedsLiftoff { part: String },
    #[error(
        "part \"{part}\" drops at {condition}, which the planned flight never meets ({reached})"
    )]
    NeverMet {
        part: String,
        condition: DropCondition,
        reached: String,
    },
    #[error(
        "part \"{part}\" drops at a flight condition the planned flight meets at {t_s:.3} s, outside the burns (in a coast); a condition drop must fall inside a burn: give it {{ after = \"part\" }} or {{ time_s = ... }}"
    )]
    InCoast { part: String, t_s: f64 },
    #[error(
        "the drop times did not converge in {plans} plans: part \"{part}\" is flown {gap_s:.4} s from where its condition is met (tolerance {tol_s} s)"
    )]
    NotConverged {
        part: String,
        plans: usize,
        gap_s: f64,
        tol_s: f64,
    },
    #[error(transparent)]
    Placement(#[from] DropPlacementError),
}

impl Vehicle {
    /// The vehicle with each of `condition_drops` placed at its time `times_s[k]` (s after
    /// lift-off, on the full-throttle timeline of the segments): the segment burning then
    /// is split in two there (the propellant shared by its mass flow; the second piece
    /// `continues_previous`, and keeps a free cut-off), or, at a segment end, that end's
    /// jettison grows. Each drop of the returned vehicle records its `placed_segment`.
    pub fn with_drops_at(&self, times_s: &[f64]) -> Result<Vehicle, DropPlacementError> {
        if times_s.len() != self.condition_drops.len() {
            return Err(DropPlacementError::Count {
                given: times_s.len(),
                expected: self.condition_drops.len(),
            });
        }
        let mut v = self.clone();
        for (j, &t) in times_s.iter().enumerate() {
            let drop = v.condition_drops[j].clone();
            let (k, split) = v.place(&drop, t)?;
            if split {
                for d in &mut v.condition_drops {
                    if let Some(s) = d.placed_segment.as_mut().filter(|s| **s > k) {
                        *s += 1;
                    }
                }
            }
            v.condition_drops[j].placed_segment = Some(k);
        }
        Ok(v)
    }

    /// Whether a condition drop still waits for its time.
    pub fn has_unplaced_drops(&self) -> bool {
        self.condition_drops
            .iter()
            .any(|d| d.placed_segment.is_none())
    }

    /// Place one drop at `t_s`: the segment it ends, and whether that segment was split.
    fn place(
        &mut self,
        drop: &ConditionDrop,
        t_s: f64,
    ) -> Result<(usize, bool), DropPlacementError> {
        let mut a = 0.0;
        for k in 0..self.segments.len() {
            let b = a + self.segments[k].full_throttle_burn_s();
            if t_s > SAME_TIME_S && (t_s - b).abs() <= SAME_TIME_S {
                self.segments[k].jettison_kg += drop.mass_kg;
                return Ok((k, false));
            }
            if t_s > a + SAME_TIME_S && t_s < b {
                let seg = &self.segments[k];
                let mut first = seg.clone();
                first.propellant_kg = seg.mass_flow_kg_s * (t_s - a);
                first.jettison_kg = drop.mass_kg;
                first.burn = BurnLength::Depletion;
                let mut second = seg.clone();
                second.name = format!("{} ({} off)", seg.name, drop.part);
                second.propellant_kg = seg.propellant_kg - first.propellant_kg;
                second.continues_previous = true;
                self.segments[k] = first;
                self.segments.insert(k + 1, second);
                return Ok((k, true));
            }
            a = b;
        }
        Err(DropPlacementError::OutsidePoweredFlight {
            part: drop.part.clone(),
            t_s,
            end_s: a,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::aero::AeroModel;
    use crate::model::vehicle::{ThrottleLimits, ThrustSegment};

    fn seg(name: &str, flow: f64, prop: f64, burn: BurnLength) -> ThrustSegment {
        ThrustSegment {
            name: name.into(),
            vacuum_thrust_n: 3000.0 * flow,
            mass_flow_kg_s: flow,
            propellant_kg: prop,
            jettison_kg: 0.0,
            burn,
            atmospheric: false,
            back_pressure: None,
            continues_previous: false,
        }
    }

    fn vehicle() -> Vehicle {
        Vehicle {
            name: "v".into(),
            liftoff_mass_kg: 10_000.0,
            reference_area_m2: 1.0,
            segments: vec![
                seg("one", 10.0, 1000.0, BurnLength::Depletion),
                seg("two", 5.0, 2000.0, BurnLength::Free),
            ],
            aero: AeroModel::DragOnly { cd: 0.5 },
            limits: ThrottleLimits {
                nominal: 1.0,
                min: 0.4,
                max_dynamic_pressure_pa: None,
                max_axial_accel_mps2: None,
            },
            condition_drops: vec![ConditionDrop {
                part: "fairing".into(),
                mass_kg: 300.0,
                condition: DropCondition::Altitude { altitude_m: 100e3 },
                placed_segment: None,
            }],
        }
    }

    #[test]
    fn a_drop_inside_a_burn_splits_it_by_its_mass_flow() {
        // "one" burns 0-100 s, "two" 100-500 s at most.
        let v = vehicle().with_drops_at(&[160.0]).unwrap();
        assert!(!v.has_unplaced_drops());
        assert_eq!(v.condition_drops[0].placed_segment, Some(1));
        let names: Vec<&str> = v.segments.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, ["one", "two", "two (fairing off)"]);
        let (a, b) = (&v.segments[1], &v.segments[2]);
        assert_eq!(a.propellant_kg, 300.0);
        assert_eq!(a.jettison_kg, 300.0);
        assert_eq!(a.burn, BurnLength::Depletion);
        assert!(!a.continues_previous);
        assert_eq!(b.propellant_kg, 1700.0);
        assert_eq!(b.burn, BurnLength::Free);
        assert!(b.continues_previous);
        assert_eq!(b.jettison_kg, 0.0);
    }

    #[test]
    fn a_drop_at_a_segment_end_adds_to_its_jettison() {
        let v = vehicle().with_drops_at(&[100.0]).unwrap();
        assert_eq!(v.segments.len(), 2);
        assert_eq!(v.condition_drops[0].placed_segment, Some(0));
        assert_eq!(v.segments[0].jettison_kg, 300.0);
    }

    #[test]
    fn a_later_split_moves_an_earlier_placement() {
        let mut v = vehicle();
        let mut second = v.condition_drops[0].clone();
        second.part = "shroud".into();
        v.condition_drops.push(second);
        // The first drop splits "two" at 300 s; the second then splits "one" at 50 s.
        let v = v.with_drops_at(&[300.0, 50.0]).unwrap();
        let names: Vec<&str> = v.segments.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(
            names,
            ["one", "one (shroud off)", "two", "two (fairing off)"]
        );
        assert_eq!(v.condition_drops[0].placed_segment, Some(2));
        assert_eq!(v.condition_drops[1].placed_segment, Some(0));
    }

    #[test]
    fn a_drop_outside_the_powered_flight_is_refused() {
        for t in [0.0, 500.5, f64::NAN] {
            assert!(matches!(
                vehicle().with_drops_at(&[t]),
                Err(DropPlacementError::OutsidePoweredFlight { .. })
            ));
        }
        assert!(matches!(
            vehicle().with_drops_at(&[]),
            Err(DropPlacementError::Count { .. })
        ));
    }
}
