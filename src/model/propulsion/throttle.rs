//! Throttle laws of the path constraints: dynamic pressure (Eqs. 3.39-3.42) and axial
//! thrust acceleration (Eqs. 3.37, 4.36).

use super::Engine;
use crate::model::vehicle::ThrottleLimits;
use nalgebra::Vector3;

/// The state that the rate of dynamic pressure depends on (SI, ECI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QRateInputs {
    pub position_m: Vector3<f64>,
    pub velocity_mps: Vector3<f64>,
    /// Earth angular velocity omega_E (rad/s).
    pub omega_rad_s: Vector3<f64>,
    /// Wind V_w relative to the rotating Earth, in ECI axes (m/s).
    pub wind_mps: Vector3<f64>,
    /// Inertial time derivative of `wind_mps` along the flight (m/s^2); zero for no or
    /// constant wind.
    pub wind_rate_mps2: Vector3<f64>,
    pub density_kg_m3: f64,
    /// d rho / d r (kg/m^4), [`crate::model::atmosphere::AtmosphereSample::density_slope_kg_m4`].
    pub density_slope_kg_m4: f64,
    /// Every acceleration but the throttle-proportional thrust (m/s^2): gravity,
    /// aerodynamics and the back-pressure thrust DeltaT(h) 1_b / m.
    pub accel_without_throttle_mps2: Vector3<f64>,
    /// Thrust direction 1_b (unit vector).
    pub body_axis: Vector3<f64>,
    /// Full-throttle vacuum thrust T_vac (N).
    pub vacuum_thrust_n: f64,
    pub mass_kg: f64,
}

/// Coefficients (c1, c2) in Pa/s of q-dot = c1 + c2 eta, Eqs. 3.39-3.40.
///
/// With q = 0.5 rho |V_r|^2 and V_r = V - omega_E x r - V_w (Eq. 3.6):
/// q-dot = 0.5 |V_r|^2 rho_r (r . V / r) + rho V_r . V_r-dot, where
/// V_r-dot = a - omega_E x V - V_w-dot and a = a_0 + eta T_vac 1_b / m. So
/// c1 = 0.5 |V_r|^2 rho_r (r . V / r) + rho V_r . (a_0 - omega_E x V - V_w-dot) and
/// c2 = rho V_r . (T_vac 1_b / m).
///
/// This is Eq. 3.40 generalised: the dissertation writes it in nondimensional form with
/// gravity and aerodynamics expanded (-r . V_r / r^3, -A V_r cos(alpha) and
/// -N V_r sin(alpha) are V_r . a_0 term by term), and it drops the rotating-frame and
/// wind-rate terms.
pub fn q_rate_coefficients(inp: &QRateInputs) -> (f64, f64) {
    let r = inp.position_m;
    let v = inp.velocity_mps;
    let vr = v - inp.omega_rad_s.cross(&r) - inp.wind_mps;
    let radial_speed = r.dot(&v) / r.norm();
    let rho = inp.density_kg_m3;
    let vr_rate0 = inp.accel_without_throttle_mps2 - inp.omega_rad_s.cross(&v) - inp.wind_rate_mps2;
    let c1 =
        0.5 * vr.norm_squared() * inp.density_slope_kg_m4 * radial_speed + rho * vr.dot(&vr_rate0);
    let c2 = rho * vr.dot(&(inp.body_axis * (inp.vacuum_thrust_n / inp.mass_kg)));
    (c1, c2)
}

/// Throttle that keeps the first-order prediction q + (c1 + c2 eta) delta at or below
/// the limit, Eqs. 3.41-3.42: eta_q = (q_max - q - c1 delta) / (c2 delta), then eta_0 if
/// eta_q > eta_0, eta_q on [eta_min, eta_0], eta_min below (also for a NaN eta_q).
///
/// Returns eta_0 (`limits.nominal`) when there is no q limit, when `delta_s` is not
/// positive, or when c2 <= 0: then more throttle does not raise q-dot, so the prescribed
/// throttle is the best the law can do whether q is below the limit or not.
pub fn q_limited_throttle(
    q_pa: f64,
    c1_pa_s: f64,
    c2_pa_s: f64,
    delta_s: f64,
    limits: &ThrottleLimits,
) -> f64 {
    let eta0 = limits.nominal;
    let Some(q_max) = limits.max_dynamic_pressure_pa else {
        return eta0;
    };
    if delta_s.is_nan() || delta_s <= 0.0 || c2_pa_s <= 0.0 {
        return eta0;
    }
    let eta_q = (q_max - q_pa - c1_pa_s * delta_s) / (c2_pa_s * delta_s);
    if eta_q > eta0 {
        eta0
    } else if eta_q >= limits.min {
        eta_q
    } else {
        limits.min
    }
}

/// Throttle under the axial thrust-acceleration limit, Eqs. 3.37 and 4.36 with the
/// back-pressure term: the largest throttle <= `eta` with
/// (eta T_vac + DeltaT(h)) / m <= a_max, but never below eta_min (nor below `eta` itself
/// when `eta` < eta_min). Without a limit, `eta`.
pub fn axial_limited_throttle(
    eta: f64,
    engine: &Engine,
    altitude_m: f64,
    mass_kg: f64,
    limits: &ThrottleLimits,
) -> f64 {
    let Some(a_max) = limits.max_axial_accel_mps2 else {
        return eta;
    };
    let eta_limit =
        (a_max * mass_kg - engine.delta_thrust_n(altitude_m).0) / engine.vacuum_thrust_n;
    eta.min(eta_limit).max(limits.min.min(eta))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::propulsion::tests::stage2;
    use crate::model::vehicle::BackPressure;

    fn limits() -> ThrottleLimits {
        ThrottleLimits {
            nominal: 1.0,
            min: 0.4,
            max_dynamic_pressure_pa: Some(18_194.0),
            max_axial_accel_mps2: Some(4.0 * 9.80665),
        }
    }

    #[test]
    fn q_law_cases_of_eq_3_42() {
        let l = limits();
        let (q, dt) = (17_000.0, 0.5);
        // eta_q = (18194 - 17000 - c1 dt) / (c2 dt); c2 = 1000 Pa/s.
        assert_eq!(q_limited_throttle(q, 0.0, 1_000.0, dt, &l), 1.0); // eta_q = 2.388 > eta_0
        let mid = q_limited_throttle(q, 1_800.0, 1_000.0, dt, &l); // eta_q = (1194 - 900) / 500
        assert!((mid - 0.588).abs() < 1e-12, "{mid}");
        assert_eq!(q_limited_throttle(q, 2_300.0, 1_000.0, dt, &l), 0.4); // eta_q = 0.088
                                                                          // At the middle value the prediction lands exactly on the limit.
        assert!((q + (1_800.0 + 1_000.0 * mid) * dt - 18_194.0).abs() < 1e-9);
        // Over the limit already: eta_q < 0 -> eta_min.
        assert_eq!(q_limited_throttle(19_000.0, 0.0, 1_000.0, dt, &l), 0.4);
        // c2 <= 0, no limit, bad delta: eta_0.
        assert_eq!(q_limited_throttle(q, 5_000.0, 0.0, dt, &l), 1.0);
        assert_eq!(q_limited_throttle(19_000.0, 5_000.0, -10.0, dt, &l), 1.0);
        assert_eq!(q_limited_throttle(q, 2_300.0, 1_000.0, 0.0, &l), 1.0);
        let off = ThrottleLimits {
            max_dynamic_pressure_pa: None,
            ..l
        };
        assert_eq!(q_limited_throttle(1e9, 2_300.0, 1_000.0, dt, &off), 1.0);
    }

    /// A state at 12 km, climbing through Max-Q, with wind and Earth rotation.
    fn state(eta: f64, t: f64) -> (Vector3<f64>, Vector3<f64>, QRateInputs) {
        let omega = Vector3::new(0.0, 0.0, 7.2921159e-5);
        let r0 = Vector3::new(6_390_137.0, 0.0, 0.0);
        let v0 = omega.cross(&r0) + Vector3::new(210.0, 120.0, 95.0);
        let a0 = Vector3::new(-9.76, 0.3, -0.2) - Vector3::new(4.0, 1.5, 1.0);
        let body = Vector3::new(0.8, 0.5, 0.33).normalize();
        let (thrust, mass) = (2_303_000.0, 100_000.0);
        let a = a0 + body * (eta * thrust / mass);
        // Constant-acceleration motion, so the state at t has exactly acceleration a.
        let r = r0 + v0 * t + a * (0.5 * t * t);
        let v = v0 + a * t;
        let wind_rate = Vector3::new(0.0, 0.8, -0.3);
        let wind = Vector3::new(0.0, 15.0, 4.0) + wind_rate * t;
        // Exponential density about 12 km (scale height 6.7 km).
        let h = r.norm() - 6_378_137.0;
        let rho = 0.31 * (-(h - 12_000.0) / 6_700.0f64).exp();
        let inp = QRateInputs {
            position_m: r,
            velocity_mps: v,
            omega_rad_s: omega,
            wind_mps: wind,
            wind_rate_mps2: wind_rate,
            density_kg_m3: rho,
            density_slope_kg_m4: -rho / 6_700.0,
            accel_without_throttle_mps2: a0,
            body_axis: body,
            vacuum_thrust_n: thrust,
            mass_kg: mass,
        };
        (r, v - omega.cross(&r) - wind, inp)
    }

    #[test]
    fn q_rate_matches_central_differences_of_q() {
        // q(t) along a constant-acceleration path; step 1e-3 s: truncation q''' dt^2 / 6
        // ~ 1e-5 Pa/s against q-dot ~ 1e3 Pa/s, rounding eps q / dt ~ 1e-9. Tolerance 1e-6
        // relative. Two throttles separate c1 from c2.
        let q = |eta: f64, t: f64| {
            let (_, vr, inp) = state(eta, t);
            0.5 * inp.density_kg_m3 * vr.norm_squared()
        };
        let dt = 1e-3;
        for eta in [0.4, 0.7, 1.0] {
            let (c1, c2) = q_rate_coefficients(&state(eta, 0.0).2);
            let fd = (q(eta, dt) - q(eta, -dt)) / (2.0 * dt);
            let an = c1 + c2 * eta;
            assert!((an - fd).abs() < 1e-6 * fd.abs(), "eta {eta}: {an} vs {fd}");
            assert!(c2 > 0.0);
        }
    }

    #[test]
    fn axial_limit_caps_thrust_acceleration() {
        let mut seg = stage2();
        let engine = Engine::new(&seg).unwrap();
        let l = limits();
        let a_max = 4.0 * 9.80665;
        // Heavy: the limit does not bind.
        assert_eq!(axial_limited_throttle(1.0, &engine, 1e5, 60_000.0, &l), 1.0);
        // Light: thrust/m = a_max exactly (Eq. 4.36).
        let eta = axial_limited_throttle(1.0, &engine, 1e5, 30_000.0, &l);
        assert!((eta * engine.vacuum_thrust_n / 30_000.0 - a_max).abs() < 1e-9);
        // Never above the commanded throttle, never below eta_min.
        assert_eq!(axial_limited_throttle(0.6, &engine, 1e5, 30_000.0, &l), 0.6);
        assert_eq!(axial_limited_throttle(1.0, &engine, 1e5, 5_000.0, &l), 0.4);
        assert_eq!(axial_limited_throttle(0.3, &engine, 1e5, 5_000.0, &l), 0.3);
        let off = ThrottleLimits {
            max_axial_accel_mps2: None,
            ..l
        };
        assert_eq!(
            axial_limited_throttle(1.0, &engine, 1e5, 5_000.0, &off),
            1.0
        );
        // With back pressure the total thrust is what is limited.
        seg.back_pressure = Some(BackPressure {
            altitude_m: vec![0.0, 1.0],
            delta_thrust_n: vec![-1.0e5, -1.0e5],
        });
        let engine = Engine::new(&seg).unwrap();
        let eta = axial_limited_throttle(1.0, &engine, 0.5, 30_000.0, &l);
        assert!((engine.thrust_n(eta, 0.5) / 30_000.0 - a_max).abs() < 1e-9);
    }
}
