//! The default junction guess (r_1, v_1, gamma_1, i) of a mission without `[guess]`,
//! derived from its vehicle: a quick pitch-program flight of the atmospheric segments.
//!
//! A point mass flies in the launch plane over a spherical Earth (inverse-square gravity),
//! in inertial polar coordinates, from the pad with the in-plane speed of the rotating
//! Earth (omega R cos(latitude) sin(azimuth), Eq. 3.9's azimuth); the air turns with the
//! Earth, so the relative velocity has the tangential part v_t - omega cos(lat) sin(az) r.
//! The atmospheric segments burn in order at the nominal throttle with their vacuum thrust
//! and drop their jettison masses; drag is q S_ref C_A(Ma, 0) (the axial coefficient at
//! zero angle of attack; C_D for drag-only vehicles) in the mission's planner atmosphere.
//! The pitch program is the classic gravity turn: the thrust vertical for
//! [`VERTICAL_S`], then tilted downrange by a kick angle for [`KICK_HOLD_S`], then along
//! the relative velocity. The kick is chosen by bisection so that the flight-path angle
//! at tau_1 is [`BURNOUT_FPA_DEG`]: a shallow climb at the end of the atmospheric phase,
//! the vacuum stages then gaining speed near the horizontal. The state at tau_1 gives
//! (r_1, v_1, gamma_1); the inclination is the target's.
//!
//! When no kick reaches that flight-path angle (a vehicle too weak to climb, or one whose
//! every gravity turn ends steeper), [`FALLBACK`] is used.

use super::input::VacuumInput;
use crate::mission::JunctionGuess;

/// Vertical flight before the kick (s).
pub const VERTICAL_S: f64 = 5.0;
/// How long the kick attitude is held before the gravity turn (s).
pub const KICK_HOLD_S: f64 = 5.0;
/// The flight-path angle at tau_1 the kick is chosen for (deg).
pub const BURNOUT_FPA_DEG: f64 = 10.0;
/// Integration step of the quick flight (s, classical Runge-Kutta; the kick's switches at
/// [`VERTICAL_S`] and [`VERTICAL_S`] + [`KICK_HOLD_S`] fall on steps). The guess only
/// starts the junction iteration: 0.5 s moves it from the 0.1 s one by 0.18 m in r_1 and
/// 4.8e-3 m/s in v_1 (Mission 3; Delta III 0.25 m, 3.6e-3 m/s), and the plans it starts
/// converge to the same fixed point (m(tau_f) within 2e-5 kg) at a fifth of the flights'
/// cost (0.1 s: 57M of a 486M-instruction FD plan of Mission 3).
const STEP_S: f64 = 0.5;
/// The guess when the pitch program finds no kick: 55 km, 2300 m/s, 20 deg (the middle
/// of the dissertation's guesses, Tables 7.2-7.4).
pub const FALLBACK: (f64, f64, f64) = (55.0, 2300.0, 20.0);

/// The end of one quick flight: altitude (m), inertial speed (m/s), inertial
/// flight-path angle (rad); None if it fell back to the ground.
fn fly(input: &VacuumInput, kick_rad: f64) -> Option<(f64, f64, f64)> {
    let veh = &input.vehicle;
    let planet = &input.planet;
    let atm = input.guess_atmosphere;
    let lat = input.site.latitude_deg.to_radians();
    let az = crate::mission::launch_azimuth_deg(
        input.site.latitude_deg,
        input.target.inclination_deg,
        input.target.descending,
    )
    .unwrap_or(90.0)
    .to_radians();
    let spin = planet.rotation_rad_s * lat.cos() * az.sin();
    let r0 = planet.radius_m;
    let mu = planet.mu_m3_s2;
    // y = (r, vr, vt, m); the downrange angle is not needed.
    let mut y = [r0, 0.0, spin * r0, veh.liftoff_mass_kg];
    let mut t = 0.0;
    let rhs = |t: f64, y: &[f64; 4], thrust: f64, flow: f64| -> [f64; 4] {
        let [r, vr, vt, m] = *y;
        let vrel_t = vt - spin * r;
        let vrel = vr.hypot(vrel_t);
        let (dr, dt) = if t < VERTICAL_S || vrel < 1e-3 {
            (1.0, 0.0)
        } else if t < VERTICAL_S + KICK_HOLD_S {
            (kick_rad.cos(), kick_rad.sin())
        } else {
            (vr / vrel, vrel_t / vrel)
        };
        let air = atm.sample(r - r0);
        let mach = vrel / air.sound_speed_mps;
        let ca = veh.aero.axial_at_zero_alpha(mach);
        let drag = 0.5 * air.density_kg_m3 * vrel * vrel * veh.reference_area_m2 * ca;
        let (ur, ut) = if vrel > 1e-9 {
            (vr / vrel, vrel_t / vrel)
        } else {
            (0.0, 0.0)
        };
        [
            vr,
            (thrust * dr - drag * ur) / m - mu / (r * r) + vt * vt / r,
            (thrust * dt - drag * ut) / m - vr * vt / r,
            -flow,
        ]
    };
    for seg in veh.segments.iter().filter(|s| s.atmospheric) {
        let eta = veh.limits.nominal;
        let (thrust, flow) = (eta * seg.vacuum_thrust_n, eta * seg.mass_flow_kg_s);
        let end = t + seg.propellant_kg / flow;
        while t < end - 1e-12 {
            let h = STEP_S.min(end - t);
            let add = |a: &[f64; 4], k: &[f64; 4], s: f64| {
                [
                    a[0] + s * k[0],
                    a[1] + s * k[1],
                    a[2] + s * k[2],
                    a[3] + s * k[3],
                ]
            };
            let k1 = rhs(t, &y, thrust, flow);
            let k2 = rhs(t + 0.5 * h, &add(&y, &k1, 0.5 * h), thrust, flow);
            let k3 = rhs(t + 0.5 * h, &add(&y, &k2, 0.5 * h), thrust, flow);
            let k4 = rhs(t + h, &add(&y, &k3, h), thrust, flow);
            for i in 0..4 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            t += h;
            if y[0] < r0 - 1.0 || !y.iter().all(|v| v.is_finite()) {
                return None;
            }
        }
        y[3] -= seg.jettison_kg;
    }
    let [r, vr, vt, _] = y;
    Some((r - r0, vr.hypot(vt), vr.atan2(vt)))
}

/// The flight-path angle miss |gamma(tau_1) - target| (rad) at which the kick search
/// stops. The bisection it replaced halved the kick bracket 50 times (53 flights, 70 % of
/// a cold plan of Mission 3); the safeguarded regula falsi below reaches 1e-9 rad in 8-12
/// flights and gives the same guess to ~1e-9 (the plans it starts converge to the same
/// fixed point: m(tau_f) of Missions 3 and Delta III unchanged to 1e-6 kg).
pub const KICK_FPA_TOL_RAD: f64 = 1e-9;
/// Most flights of the kick search after the two at the bracket's ends.
const MAX_KICK_FLIGHTS: usize = 60;

/// The default (r_1, v_1, gamma_1, i): the pitch-program flight whose kick gives the
/// flight-path angle [`BURNOUT_FPA_DEG`] at tau_1, or [`FALLBACK`].
pub fn derived_guess(input: &VacuumInput) -> JunctionGuess {
    let target = BURNOUT_FPA_DEG.to_radians();
    // A small kick ends steep, a large one flat (or on the ground): find the root of
    // gamma(tau_1) - target between 0.01 and 45 deg by the Illinois variant of regula falsi
    // (bisection while the flat end of the bracket is a flight that did not stay up).
    let miss = |k: f64| {
        fly(input, k)
            .filter(|&(h, _, _)| h > 0.0)
            .map(|end| (end.2 - target, end))
    };
    let (mut lo, mut hi) = (0.01_f64.to_radians(), 45.0_f64.to_radians());
    let mut found = None;
    if let (Some((f0, end0)), f1) = (miss(lo), miss(hi)) {
        if f0 > 0.0 && !f1.is_some_and(|(f, _)| f > 0.0) {
            // Steep end: the true miss f_lo and the one the secant uses (halved when the
            // same end is kept twice, the Illinois step); flat end: its miss if it flew.
            let (mut f_lo, mut w_lo, mut end_lo) = (f0, f0, end0);
            let mut w_hi = f1.map(|(f, _)| f);
            let mut kept = 0_i8;
            for _ in 0..MAX_KICK_FLIGHTS {
                if f_lo <= KICK_FPA_TOL_RAD || hi - lo <= 1e-15 {
                    break;
                }
                let mid = match w_hi {
                    Some(wh) => {
                        let guard = 1e-3 * (hi - lo);
                        (lo + (hi - lo) * w_lo / (w_lo - wh)).clamp(lo + guard, hi - guard)
                    }
                    None => 0.5 * (lo + hi),
                };
                match miss(mid) {
                    Some((f, end)) if f.abs() <= KICK_FPA_TOL_RAD => {
                        (f_lo, end_lo) = (f.abs(), end);
                        break;
                    }
                    Some((f, end)) if f > 0.0 => {
                        (lo, f_lo, w_lo, end_lo) = (mid, f, f, end);
                        if kept == 1 {
                            w_hi = w_hi.map(|w| 0.5 * w);
                        }
                        kept = 1;
                    }
                    other => {
                        hi = mid;
                        w_hi = other.map(|(f, _)| f);
                        if kept == -1 {
                            w_lo *= 0.5;
                        }
                        kept = -1;
                    }
                }
            }
            found = Some(end_lo).filter(|_| f_lo < 1e-3);
        }
    }
    let (r1_km, v1_mps, gamma1_deg) = match found {
        Some((h, v, g)) => (h / 1e3, v, g.to_degrees()),
        None => FALLBACK,
    };
    JunctionGuess {
        r1_km,
        v1_mps,
        gamma1_deg,
        inclination_deg: input.target.inclination_deg,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::load_mission;
    use std::path::Path;

    /// The kick search lands on the burnout flight-path angle to its tolerance for the
    /// generic vehicle (Mission 3) and Delta III, and its state is the flight of that kick.
    #[test]
    fn kick_search_meets_the_burnout_flight_path_angle() {
        for name in ["ch6-m3", "delta3"] {
            let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("missions/{name}.toml"));
            let m = load_mission(&path, &[]).expect("shipped mission");
            let g = derived_guess(&crate::vacuum::input::VacuumInput::from_mission(&m));
            let miss = (g.gamma1_deg - BURNOUT_FPA_DEG).to_radians().abs();
            assert!(
                miss <= KICK_FPA_TOL_RAD,
                "{name}: gamma1 {} deg",
                g.gamma1_deg
            );
            assert!(g.r1_km > 20.0 && g.v1_mps > 1000.0, "{name}: {g:?}");
            assert_eq!(g.inclination_deg, m.target.inclination_deg);
        }
    }
}
