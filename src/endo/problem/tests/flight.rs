//! Sanity flight: Eq. 5.2 integrated forward from the pad.

use super::*;
use crate::endo::bvp::Rhs;

/// Classical RK4 step of y' = f(tau, y).
fn rk4(model: &EndoModel, tau: f64, y: &Y, h: f64) -> Y {
    let k1 = model.rhs(tau, y);
    let k2 = model.rhs(tau + 0.5 * h, &(y + k1 * (0.5 * h)));
    let k3 = model.rhs(tau + 0.5 * h, &(y + k2 * (0.5 * h)));
    let k4 = model.rhs(tau + h, &(y + k3 * h));
    y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// 150 s of stage 1 from the pad at full throttle (no q limit in the dynamics), steering
/// by the optimal 1_b of a costate started with p_V 3 deg off the vertical towards
/// downrange and p_r = -20 Z_G, so that p_V' = -p_r tilts the thrust downrange (the drag
/// terms of p_r' then turn it back up: forward shooting of the costate is not an optimal
/// ascent, only a test that the equations fly). RK4 with 0.25 s steps. The flight must be
/// physical: no NaN, altitude rising at every step, q rising from 0 to one peak (between
/// 30 and 120 s) and then falling to under half of it, the axis starting within 5 deg of
/// the vertical and pitching 10-60 deg towards downrange, the relative velocity pointing
/// downrange from 1 s on.
#[test]
fn forward_flight_from_the_pad_is_physical() {
    let model = model();
    let ax = axes(&model);
    let x0 = crate::endo::problem::EndoInput::from_mission(&mission()).x0;
    let tilt = 3f64.to_radians();
    let pv = ax.up * tilt.cos() + ax.down * tilt.sin();
    let pr = ax.down * -20.0;
    let mut y = join(
        &x0,
        &Half::from_column_slice(&[pr.x, pr.y, pr.z, pv.x, pv.y, pv.z]),
    );
    let s = *model.scales();
    let h = s.time_nd(0.25);
    let steps = 600;
    let mut rows = Vec::with_capacity(steps + 1);
    for i in 0..=steps {
        let tau = h * i as f64;
        let a = model.aero_state(tau, &y);
        assert!(
            y.iter().all(|v| v.is_finite()) && a.q_pa.is_finite() && a.alpha_rad.is_finite(),
            "non-finite at {} s",
            s.time_s(tau)
        );
        if i >= 4 {
            let vr = vrel(&model, &y);
            assert!(vr.dot(&ax.down) > 0.0, "V_r uprange at {} s", s.time_s(tau));
        }
        rows.push((s.time_s(tau), a));
        if i < steps {
            y = rk4(&model, tau, &y, h);
        }
    }
    for (t, a) in rows.iter().step_by(40) {
        eprintln!(
            "{t:6.1} s  h {:8.0} m  Vr {:7.1} m/s  Ma {:5.2}  q {:7.0} Pa  alpha {:6.2} deg  \
             pitch-from-vertical {:6.2} deg",
            a.altitude_m,
            a.relative_speed_mps,
            a.mach,
            a.q_pa,
            a.alpha_rad.to_degrees(),
            a.body_axis.angle(&ax.up).to_degrees()
        );
    }
    for w in rows.windows(2) {
        assert!(
            w[1].1.altitude_m > w[0].1.altitude_m,
            "altitude falls at {} s: {} -> {} m",
            w[1].0,
            w[0].1.altitude_m,
            w[1].1.altitude_m
        );
    }
    let (k_peak, peak) = rows
        .iter()
        .enumerate()
        .map(|(k, (_, a))| (k, a.q_pa))
        .fold((0, 0.0), |b, c| if c.1 > b.1 { c } else { b });
    let (t_peak, last) = (rows[k_peak].0, rows[steps].1);
    assert!((30.0..120.0).contains(&t_peak), "q peaks at {t_peak} s");
    assert!(
        last.q_pa < 0.5 * peak,
        "q {} Pa at 150 s, peak {peak} Pa",
        last.q_pa
    );
    assert!(rows[..=k_peak]
        .windows(2)
        .all(|w| w[1].1.q_pa >= w[0].1.q_pa));
    assert!(rows[k_peak..]
        .windows(2)
        .all(|w| w[1].1.q_pa <= w[0].1.q_pa));
    assert!(rows[0].1.body_axis.angle(&ax.up) < 5f64.to_radians());
    let pitch = rows
        .iter()
        .map(|(_, a)| a.body_axis.angle(&ax.up).to_degrees())
        .fold(0.0, f64::max);
    assert!(
        (10.0..60.0).contains(&pitch),
        "largest pitch from vertical {pitch} deg"
    );
    for (t, a) in rows.iter().filter(|(t, _)| *t >= 1.0) {
        assert!(a.body_axis.dot(&ax.down) > -0.05, "axis uprange at {t} s");
    }
}
