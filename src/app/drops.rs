//! Parts dropped at a flight condition (a fairing at an altitude, or once the dynamic
//! pressure has fallen below a value after max-q): the fixed point that finds their times.
//!
//! Thrust and mass are prescribed functions of time (Sec. 3.2), so a drop must sit at a
//! known time, while a condition drop's time depends on the flight. The fixed point:
//! 1. plan without the condition parts (as if dropped at lift-off: the lightest vehicle, so
//!    this plan is feasible whenever a placed one is);
//! 2. find where that planned flight (the profile: flown atmospheric states, then the
//!    vacuum arcs) meets each condition, t_c, and place the drop there
//!    (in the segment burning at t_c, after the propellant that plan burned in it by t_c);
//! 3. plan again, and find t_c again;
//!
//! until the drop is flown within [`DROP_TIME_TOL_S`] of t_c, for every drop. A drop's mass changes the
//! flight little, so the iteration contracts fast (2-4 plans).

use crate::error::Error;
use crate::mission::{Mission, Start};
use crate::model::vehicle::{ConditionDrop, DropCondition};
use crate::model::vehicle_drops::DropError;
use crate::output::profile::ProfileRow;
use crate::output::summary::DropEvent;

/// A drop is placed when the planned flight meets its condition within this (s) of it.
pub const DROP_TIME_TOL_S: f64 = 1e-3;
/// Plans the fixed point may take (the first flies without the condition parts).
pub const MAX_DROP_PLANS: usize = 10;

/// A plan whose condition drops are placed.
#[derive(Debug, Clone)]
pub struct Placed<P> {
    /// The last plan (of `mission`).
    pub out: P,
    /// The mission with the drops placed (its vehicle has no condition drops left).
    pub mission: Mission,
    /// The drops where the plan flies them.
    pub drops: Vec<DropEvent>,
    /// The fixed point: plans taken, and the largest |t_c - t_f| of the last (s).
    pub plans: usize,
    pub gap_s: f64,
}

/// Plan `mission` with `plan_once`, placing its condition drops by the fixed point above;
/// `rows` gives a plan's profile. A mission without condition drops is planned once.
pub fn plan_with_condition_drops<P>(
    mission: &Mission,
    plan_once: impl Fn(&Mission) -> Result<P, Error>,
    rows: impl Fn(&P) -> &[ProfileRow],
) -> Result<Placed<P>, Error> {
    let drops = mission.vehicle.condition_drops.clone();
    if !mission.vehicle.has_unplaced_drops() {
        return Ok(Placed {
            out: plan_once(mission)?,
            mission: mission.clone(),
            drops: Vec::new(),
            plans: 1,
            gap_s: 0.0,
        });
    }
    let fail = |source: DropError| Error::Drop {
        mission: mission.name.clone(),
        source: Box::new(source),
    };
    if mission.start != Start::Liftoff {
        return Err(fail(DropError::NeedsLiftoff {
            part: drops[0].part.clone(),
        }));
    }
    // The first plan flies without the condition parts (as if dropped at lift-off): the
    // lightest vehicle, so the first plan is feasible whenever a placed one is.
    let mut placed_mission = mission.clone();
    placed_mission.vehicle.condition_drops.clear();
    placed_mission.vehicle.liftoff_mass_kg -= drops.iter().map(|d| d.mass_kg).sum::<f64>();
    // Per drop: its full-throttle placement time and the last plan's (t_f, t_c) for the
    // secant step. The segment it ends is the placed vehicle's `placed_segment`.
    let mut nominal: Vec<f64> = Vec::new();
    let mut history: Vec<Option<(f64, f64)>> = vec![None; drops.len()];
    let mut worst = (0.0, 0);
    for plans in 1..=MAX_DROP_PLANS {
        let out = plan_once(&placed_mission)?;
        let profile = rows(&out);
        let met: Vec<f64> = drops
            .iter()
            .map(|d| condition_met_s(profile, d))
            .collect::<Result<_, _>>()
            .map_err(fail)?;
        // The segment each drop ends and when this plan flies that end (none in the
        // first plan, which flies without the parts).
        let ends: Vec<(usize, f64)> = placed_mission
            .vehicle
            .condition_drops
            .iter()
            .filter_map(|d| d.placed_segment)
            .map(|k| (k, segment_end_s(profile, &placed_mission, k)))
            .collect();
        if !ends.is_empty() {
            worst = (0.0, 0);
            for (j, (m, (_, f))) in met.iter().zip(&ends).enumerate() {
                if (m - f).abs() >= worst.0 {
                    worst = ((m - f).abs(), j);
                }
            }
            if worst.0 <= DROP_TIME_TOL_S {
                let events = drops
                    .iter()
                    .zip(&ends)
                    .map(|(d, &(_, t))| drop_event(profile, d, t))
                    .collect();
                return Ok(Placed {
                    out,
                    mission: placed_mission,
                    drops: events,
                    plans,
                    gap_s: worst.0,
                });
            }
        }
        // Where to place each drop next, on the full-throttle timeline of the segments.
        // Once placed, by the miss in flown time (t_c - t_f), when t_c falls in the drop's
        // own burn (the segment it ends or the piece after it): that carries over the shift
        // of the flown timeline against the full-throttle one (a throttled first stage
        // burns longer). Otherwise by where this plan is at t_c ([`nominal_time_s`]); the
        // first plan (the lightest vehicle) may meet a condition in a coast that the placed
        // vehicle meets in the burn before it: start from that burn's end then.
        let segs = &placed_mission.vehicle.segments;
        let mut next = Vec::with_capacity(drops.len());
        for (j, (d, &t)) in drops.iter().zip(&met).enumerate() {
            let at = phase_at(profile, t);
            let is = |i: usize| segs.get(i).is_some_and(|s| Some(s.name.as_str()) == at);
            let own_burn = ends
                .get(j)
                .filter(|&&(k, _)| is(k) || (is(k + 1) && segs[k + 1].continues_previous));
            let t_next = match own_burn {
                Some(&(_, flown)) => nominal[j] + (secant(&mut history[j], flown, t) - flown),
                None => nominal_time_s(profile, &placed_mission.vehicle, d, t)
                    .or_else(|e| {
                        let before = profile
                            .iter()
                            .rev()
                            .find(|r| r.t_s <= t && r.phase != "coast");
                        match (plans, before) {
                            (1, Some(r)) => {
                                nominal_time_s(profile, &placed_mission.vehicle, d, r.t_s)
                            }
                            _ => Err(e),
                        }
                    })
                    .map_err(fail)?,
            };
            next.push(t_next);
        }
        placed_mission.vehicle = mission
            .vehicle
            .with_drops_at(&next)
            .map_err(|e| fail(e.into()))?;
        nominal = next;
    }
    Err(fail(DropError::NotConverged {
        part: drops[worst.1].part.clone(),
        plans: MAX_DROP_PLANS,
        gap_s: worst.0,
        tol_s: DROP_TIME_TOL_S,
    }))
}

/// Where the planned flight is at `t_s` on the full-throttle timeline of the segments
/// (the time [`crate::model::vehicle::Vehicle::with_drops_at`] takes): the nominal start
/// of the segment burning then plus its propellant burned by `t_s` over its full mass
/// flow (the mass between rows is linear). Coasts are not on that timeline.
fn nominal_time_s(
    rows: &[ProfileRow],
    vehicle: &crate::model::vehicle::Vehicle,
    drop: &ConditionDrop,
    t_s: f64,
) -> Result<f64, DropError> {
    let w = window_at(rows, t_s)
        .or_else(|| rows.windows(2).last())
        .ok_or_else(|| DropError::InCoast {
            part: drop.part.clone(),
            t_s,
        })?;
    let (a, b) = (&w[0], &w[1]);
    let Some(k) = vehicle.segments.iter().position(|s| s.name == a.phase) else {
        return Err(DropError::InCoast {
            part: drop.part.clone(),
            t_s,
        });
    };
    let first = rows.iter().find(|r| r.phase == a.phase).unwrap_or(a);
    let s = ((t_s - a.t_s) / (b.t_s - a.t_s)).clamp(0.0, 1.0);
    let mass = a.mass_kg + s * (b.mass_kg - a.mass_kg);
    let start: f64 = vehicle.segments[..k]
        .iter()
        .map(|s| s.full_throttle_burn_s())
        .sum();
    Ok(start + (first.mass_kg - mass) / vehicle.segments[k].mass_flow_kg_s)
}

/// The flown drop time that should meet the condition, from this plan's (t_f, t_c) and
/// the last one's: the secant root of g(t_f) = t_c(t_f) - t_f (the condition's time moves
/// with the drop's, as the plan re-optimises: for ch6-m3-fairing dt_c/dt_f ~ -0.25, which
/// the plain step t_c would take ~8 plans to settle); the plain step t_c when there is no
/// last pair or the secant is ill-conditioned or leaves the bracket of the plain step.
fn secant(last: &mut Option<(f64, f64)>, flown: f64, met: f64) -> f64 {
    let g1 = met - flown;
    let step = last.and_then(|(f0, c0)| {
        let g0 = c0 - f0;
        let slope = (g1 - g0) / (flown - f0);
        (slope.is_finite() && slope < -0.1 && (flown - f0).abs() > 1e-9)
            .then(|| flown - g1 / slope)
            .filter(|t| (t - flown).abs() <= 2.0 * g1.abs())
    });
    *last = Some((flown, met));
    step.unwrap_or(met)
}

/// The two rows around `t_s` (the first at or before it).
fn window_at(rows: &[ProfileRow], t_s: f64) -> Option<&[ProfileRow]> {
    rows.windows(2).find(|w| w[0].t_s <= t_s && t_s < w[1].t_s)
}

/// The phase (segment name or "coast") the planned flight is in at `t_s`.
fn phase_at(rows: &[ProfileRow], t_s: f64) -> Option<&str> {
    window_at(rows, t_s).map(|w| w[0].phase.as_str())
}

/// When the planned flight ends segment `k` (s): the first profile row after segment k's
/// rows that is not of segment k (each segment's first row is at its start), or the
/// flight's end for the last segment.
fn segment_end_s(rows: &[ProfileRow], mission: &Mission, k: usize) -> f64 {
    let name = &mission.vehicle.segments[k].name;
    let first = rows.iter().position(|r| &r.phase == name);
    let after = first.and_then(|i| rows[i..].iter().find(|r| &r.phase != name));
    after.or(rows.last()).map_or(f64::NAN, |r| r.t_s)
}

/// The radial speed dh/dt of a row (m/s).
fn climb_mps(r: &ProfileRow) -> f64 {
    let rr = (r.x_m * r.x_m + r.y_m * r.y_m + r.z_m * r.z_m).sqrt();
    (r.x_m * r.vx_mps + r.y_m * r.vy_mps + r.z_m * r.vz_mps) / rr
}

/// When the planned flight first meets `drop`'s condition (s after lift-off).
/// Altitude: the first rise through it, on the cubic Hermite interpolant of h and dh/dt
/// between two rows (fourth order in the row spacing). Dynamic pressure: the first fall
/// through it after a row above it, linear between rows.
fn condition_met_s(rows: &[ProfileRow], drop: &ConditionDrop) -> Result<f64, DropError> {
    let pairs = rows.windows(2).filter(|w| w[1].t_s > w[0].t_s);
    match drop.condition {
        DropCondition::Altitude { altitude_m } => {
            for w in pairs {
                let (a, b) = (&w[0], &w[1]);
                if a.altitude_m < altitude_m && b.altitude_m >= altitude_m {
                    return Ok(hermite_crossing(a, b, altitude_m));
                }
            }
            let top = rows.iter().map(|r| r.altitude_m).fold(f64::MIN, f64::max);
            Err(DropError::NeverMet {
                part: drop.part.clone(),
                condition: drop.condition,
                reached: format!("its highest altitude is {:.3} km", top / 1e3),
            })
        }
        DropCondition::DynamicPressure {
            dynamic_pressure_pa: q,
        } => {
            let mut above = false;
            for w in pairs {
                let (a, b) = (&w[0], &w[1]);
                above |= a.q_pa > q;
                if above && a.q_pa >= q && b.q_pa < q {
                    let s = (a.q_pa - q) / (a.q_pa - b.q_pa);
                    return Ok(a.t_s + s * (b.t_s - a.t_s));
                }
            }
            let peak = rows.iter().map(|r| r.q_pa).fold(0.0, f64::max);
            Err(DropError::NeverMet {
                part: drop.part.clone(),
                condition: drop.condition,
                reached: format!("its dynamic pressure peaks at {peak:.1} Pa"),
            })
        }
    }
}

/// The cubic Hermite interpolant of the altitude between rows `a` and `b` (values and
/// dh/dt at both ends) at the fraction `s` of the interval.
fn hermite_altitude(a: &ProfileRow, b: &ProfileRow, s: f64) -> f64 {
    let dt = b.t_s - a.t_s;
    let (d0, d1) = (climb_mps(a) * dt, climb_mps(b) * dt);
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * a.altitude_m
        + (s3 - 2.0 * s2 + s) * d0
        + (-2.0 * s3 + 3.0 * s2) * b.altitude_m
        + (s3 - s2) * d1
}

/// The time in [a.t_s, b.t_s] where [`hermite_altitude`] equals `h` (bisection;
/// a.h < h <= b.h).
fn hermite_crossing(a: &ProfileRow, b: &ProfileRow, h: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if hermite_altitude(a, b, mid) < h {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    a.t_s + 0.5 * (lo + hi) * (b.t_s - a.t_s)
}

/// The drop as flown at `t_s`: the altitude (cubic Hermite) and dynamic pressure (linear)
/// there, between the rows around it.
pub(crate) fn drop_event(rows: &[ProfileRow], drop: &ConditionDrop, t_s: f64) -> DropEvent {
    let i = rows
        .iter()
        .rposition(|r| r.t_s <= t_s)
        .unwrap_or(0)
        .min(rows.len().saturating_sub(2));
    let (a, b) = (&rows[i], &rows[(i + 1).min(rows.len() - 1)]);
    let s = if b.t_s > a.t_s {
        ((t_s - a.t_s) / (b.t_s - a.t_s)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let lerp = |x: f64, y: f64| x + s * (y - x);
    DropEvent {
        part: drop.part.clone(),
        condition: drop.condition.to_string(),
        mass_kg: drop.mass_kg,
        t_s,
        altitude_m: if b.t_s > a.t_s {
            hermite_altitude(a, b, s)
        } else {
            a.altitude_m
        },
        q_pa: lerp(a.q_pa, b.q_pa),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(t: f64, h: f64, vr: f64, q: f64) -> ProfileRow {
        ProfileRow {
            t_s: t,
            phase: "s".into(),
            x_m: 6.4e6 + h,
            y_m: 0.0,
            z_m: 0.0,
            vx_mps: vr,
            vy_mps: 0.0,
            vz_mps: 0.0,
            mass_kg: 1.0,
            throttle: 1.0,
            thrust_n: 0.0,
            ub_x: 1.0,
            ub_y: 0.0,
            ub_z: 0.0,
            altitude_m: h,
            speed_mps: vr,
            vrel_mps: vr,
            fpa_deg: 90.0,
            alpha_deg: 0.0,
            pitch_deg: 90.0,
            yaw_deg: 0.0,
            q_pa: q,
            axial_accel_g: 0.0,
            mach: 0.0,
        }
    }

    fn drop(condition: DropCondition) -> ConditionDrop {
        ConditionDrop {
            part: "fairing".into(),
            mass_kg: 1.0,
            condition,
            placed_segment: None,
        }
    }

    #[test]
    fn the_altitude_crossing_is_exact_for_a_cubic_climb() {
        // h(t) = 1000 t + 3 t^2 + 0.5 t^3 is cubic, so its Hermite interpolant is exact.
        let h = |t: f64| 1000.0 * t + 3.0 * t * t + 0.5 * t * t * t;
        let dh = |t: f64| 1000.0 + 6.0 * t + 1.5 * t * t;
        let rows: Vec<ProfileRow> = (0..6)
            .map(|k| {
                let t = 2.0 * k as f64;
                row(t, h(t), dh(t), 0.0)
            })
            .collect();
        let target = h(5.3);
        let t =
            condition_met_s(&rows, &drop(DropCondition::Altitude { altitude_m: target })).unwrap();
        assert!((t - 5.3).abs() < 1e-9, "{t}");
    }

    #[test]
    fn the_dynamic_pressure_condition_waits_for_the_fall_after_max_q() {
        let q = [0.0, 500.0, 2000.0, 3000.0, 1500.0, 400.0, 50.0];
        let rows: Vec<ProfileRow> = q
            .iter()
            .enumerate()
            .map(|(k, &q)| row(k as f64, 0.0, 0.0, q))
            .collect();
        let d = drop(DropCondition::DynamicPressure {
            dynamic_pressure_pa: 1000.0,
        });
        // Rising through 1000 Pa between t = 1 and 2 does not count; falling does.
        let t = condition_met_s(&rows, &d).unwrap();
        assert!((t - (4.0 + 500.0 / 1100.0)).abs() < 1e-12, "{t}");
        let never = drop(DropCondition::DynamicPressure {
            dynamic_pressure_pa: 5000.0,
        });
        let e = condition_met_s(&rows, &never).unwrap_err();
        assert!(e.to_string().contains("peaks at 3000.0 Pa"), "{e}");
    }
}
