//! The constant-acceleration arc of Sec. 4.3.2 (Eqs. 4.38-4.47), with the sign of the
//! mass equation corrected and the eta_min floor added.
//!
//! A segment burns at the prescribed throttle eta_0 until its thrust acceleration
//! eta_0 T_vac / m reaches a_max, at the mass M_ca = eta_0 T_vac / a_max and time
//! t_ca = (M0 - M_ca) / (eta_0 mdot) (Eq. 4.38, which has eta_0 = 1). On the arc
//! eta T_vac / m = a_max (Eq. 4.39) and the mass *falls*:
//! m(t) = M_ca - mdot int_{t_ca}^t eta (Eqs. 4.40-4.41 print + instead of -). Hence
//! eta-dot T_vac = -a_max mdot eta (Eq. 4.43 with its sign fixed), and with
//! k = a_max mdot / T_vac
//!     eta(t) = eta_ca exp(-k (t - t_ca)),  m(t) = M_ca exp(-k (t - t_ca)),
//! eta_ca = a_max M_ca / T_vac (= eta_0 when the limit starts binding mid-burn; Eqs.
//! 4.44-4.46 print a positive exponent). The burn ends at the final mass
//! M_end = M0 - M_p after t_ca + ln(M_ca / M_end) / k (Eq. 4.47 prints
//! ln(M_end / M_ca), which is negative).
//!
//! Floor: once eta would drop below eta_min (at the mass M_fl = eta_min T_vac / a_max,
//! time t_fl = t_ca + ln(M_ca / M_fl) / k) the arc ends; the engine stays at eta_min,
//! thrust eta_min T_vac, and the acceleration rises above a_max, as no throttle can
//! prevent it. The mass then falls linearly at eta_min mdot.
//!
//! The arc is a vacuum model (Sec. 4.3): it uses T_vac and ignores DeltaT(h).

use crate::model::vehicle::{ThrottleLimits, ThrustSegment};

/// Throttle and mass history of one segment under the axial-acceleration limit.
/// Times are from the start of the segment (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantAccelArc {
    vacuum_thrust_n: f64,
    full_mass_flow_kg_s: f64,
    start_mass_kg: f64,
    nominal: f64,
    min: f64,
    /// Start of the arc and the mass then; None when the limit never binds.
    ca: Option<(f64, f64)>,
    /// a_max mdot / T_vac (1/s); 0 when the limit never binds.
    decay_per_s: f64,
    /// Start of the eta_min floor and the mass then; None when it is never reached.
    floor: Option<(f64, f64)>,
    burn_time_s: f64,
}

impl ConstantAccelArc {
    /// The burn of `propellant_kg` from mass `start_mass_kg` on segment `seg`, at
    /// `limits.nominal` until `limits.max_axial_accel_mps2` binds (never, if None).
    ///
    /// Requires finite values with start mass > 0, 0 <= propellant < start mass,
    /// T_vac > 0, mass flow > 0, a_max > 0, 0 <= eta_min <= eta_0 and eta_0 > 0.
    pub fn new(
        start_mass_kg: f64,
        seg: &ThrustSegment,
        propellant_kg: f64,
        limits: &ThrottleLimits,
    ) -> Result<Self, String> {
        let (tv, mdot, m0, mp) = (
            seg.vacuum_thrust_n,
            seg.mass_flow_kg_s,
            start_mass_kg,
            propellant_kg,
        );
        let (eta0, eta_min) = (limits.nominal, limits.min);
        let checks = [
            ("start mass", m0, m0 > 0.0, "> 0 kg"),
            (
                "propellant",
                mp,
                mp >= 0.0 && mp < m0,
                "in [0, start mass) kg",
            ),
            ("vacuum thrust", tv, tv > 0.0, "> 0 N"),
            ("mass flow", mdot, mdot > 0.0, "> 0 kg/s"),
            ("nominal throttle", eta0, eta0 > 0.0, "> 0"),
            (
                "minimum throttle",
                eta_min,
                (0.0..=eta0).contains(&eta_min),
                "in [0, nominal throttle]",
            ),
        ];
        for (name, v, ok, range) in checks {
            if !(v.is_finite() && ok) {
                return Err(format!(
                    "constant-acceleration arc: {name} = {v}: must be {range}"
                ));
            }
        }
        let m_end = m0 - mp;
        let mut arc = Self {
            vacuum_thrust_n: tv,
            full_mass_flow_kg_s: mdot,
            start_mass_kg: m0,
            nominal: eta0,
            min: eta_min,
            ca: None,
            decay_per_s: 0.0,
            floor: None,
            burn_time_s: mp / (eta0 * mdot),
        };
        let Some(a_max) = limits.max_axial_accel_mps2 else {
            return Ok(arc);
        };
        if !(a_max.is_finite() && a_max > 0.0) {
            return Err(format!(
                "constant-acceleration arc: a_max = {a_max} m/s^2: must be > 0"
            ));
        }
        // Mass at which eta_0 T_vac / m = a_max, or M0 when the limit binds at once.
        let m_ca = (eta0 * tv / a_max).min(m0);
        if m_ca <= m_end {
            return Ok(arc); // Eq. 4.37: burnout before the limit binds.
        }
        let t_ca = (m0 - m_ca) / (eta0 * mdot);
        let k = a_max * mdot / tv;
        let m_fl = (eta_min * tv / a_max).min(m_ca);
        arc.ca = Some((t_ca, m_ca));
        arc.decay_per_s = k;
        arc.burn_time_s = if m_end >= m_fl {
            t_ca + (m_ca / m_end).ln() / k // Eq. 4.47, sign corrected
        } else {
            let t_fl = t_ca + (m_ca / m_fl).ln() / k;
            arc.floor = Some((t_fl, m_fl));
            t_fl + (m_fl - m_end) / (eta_min * mdot)
        };
        Ok(arc)
    }

    /// Time (s) at which the limit starts binding (0 if at once); None if it never does.
    pub fn t_ca_s(&self) -> Option<f64> {
        self.ca.map(|c| c.0)
    }

    /// Time (s) at which the throttle reaches eta_min and the arc ends; None if never.
    pub fn t_floor_s(&self) -> Option<f64> {
        self.floor.map(|f| f.0)
    }

    /// Time (s) from segment start to burnout: Eq. 4.47 (corrected) when the limit binds,
    /// M_p / (eta_0 mdot) otherwise (Eq. 4.37).
    pub fn burn_time_s(&self) -> f64 {
        self.burn_time_s
    }

    /// Throttle at time `t_s`; 0 after burnout, eta_0 before the segment start.
    pub fn throttle_at(&self, t_s: f64) -> f64 {
        if t_s > self.burn_time_s {
            return 0.0;
        }
        match (self.ca, self.floor) {
            (_, Some((t_fl, _))) if t_s >= t_fl => self.min,
            // eta = a_max m / T_vac = k m / mdot (Eq. 4.39).
            (Some((t_ca, _)), _) if t_s >= t_ca => {
                self.decay_per_s * self.mass_at(t_s) / self.full_mass_flow_kg_s
            }
            _ => self.nominal,
        }
    }

    /// Mass (kg) at time `t_s`, held at the start mass before 0 and at the final mass
    /// after burnout.
    pub fn mass_at(&self, t_s: f64) -> f64 {
        let t = t_s.max(0.0).min(self.burn_time_s);
        match (self.ca, self.floor) {
            (_, Some((t_fl, m_fl))) if t >= t_fl => {
                m_fl - self.min * self.full_mass_flow_kg_s * (t - t_fl)
            }
            (Some((t_ca, m_ca)), _) if t >= t_ca => m_ca * (-self.decay_per_s * (t - t_ca)).exp(),
            _ => self.start_mass_kg - self.nominal * self.full_mass_flow_kg_s * t,
        }
    }

    /// Thrust acceleration eta T_vac / m (m/s^2) at `t_s`.
    pub fn thrust_accel_mps2(&self, t_s: f64) -> f64 {
        self.throttle_at(t_s) * self.vacuum_thrust_n / self.mass_at(t_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::propulsion::tests::stage2;

    /// Generic-vehicle stage 2 start mass (Sec. 6.2: 41 000 kg + 38 168.39 kg).
    const M0: f64 = 79_168.39;

    fn limits(a_max: Option<f64>, eta_min: f64) -> ThrottleLimits {
        ThrottleLimits {
            nominal: 1.0,
            min: eta_min,
            max_dynamic_pressure_pa: None,
            max_axial_accel_mps2: a_max,
        }
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// Propellant burned by integrating the throttle history: mdot * int_0^tb eta dt by
    /// Simpson's rule on each smooth piece (split at t_ca and t_floor), 2000 panels each.
    fn burned_by_quadrature(arc: &ConstantAccelArc, mdot: f64) -> f64 {
        let mut cuts = vec![0.0];
        cuts.extend(arc.t_ca_s());
        cuts.extend(arc.t_floor_s());
        cuts.push(arc.burn_time_s());
        let mut total = 0.0;
        for w in cuts.windows(2) {
            let (a, b, n) = (w[0], w[1], 2000);
            if b <= a {
                continue;
            }
            let h = (b - a) / n as f64;
            // Evaluate just inside the piece so each end takes its own piece's formula.
            let f = |t: f64| arc.throttle_at(t.clamp(a + 1e-9 * h, b - 1e-9 * h));
            let mut s = f(a) + f(b);
            for i in 1..n {
                s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
            }
            total += s * h / 3.0;
        }
        total * mdot
    }

    #[test]
    fn generic_stage_2_never_reaches_4_g() {
        // M_ca = T_vac / 4 g = 39 140 kg < 41 000 kg at burnout.
        let seg = stage2();
        let arc = ConstantAccelArc::new(
            M0,
            &seg,
            seg.propellant_kg,
            &limits(Some(4.0 * 9.80665), 0.4),
        )
        .unwrap();
        assert_eq!(arc.t_ca_s(), None);
        assert!(rel(arc.burn_time_s(), seg.full_throttle_burn_s()) < 1e-15);
        assert!(rel(arc.mass_at(arc.burn_time_s()), 41_000.0) < 1e-12);
        assert_eq!(arc.throttle_at(100.0), 1.0);
    }

    #[test]
    fn arc_holds_a_max_with_falling_throttle() {
        let seg = stage2();
        let a_max = 30.0;
        let arc =
            ConstantAccelArc::new(M0, &seg, seg.propellant_kg, &limits(Some(a_max), 0.4)).unwrap();
        let (tv, mdot) = (seg.vacuum_thrust_n, seg.mass_flow_kg_s);
        // Eq. 4.38.
        let t_ca = arc.t_ca_s().unwrap();
        assert!(rel(t_ca, (M0 - tv / a_max) / mdot) < 1e-14);
        assert_eq!(arc.t_floor_s(), None);
        let tb = arc.burn_time_s();
        assert!(tb > seg.full_throttle_burn_s());
        // Rocket-equation consistency: the closed-form mass and the integrated flow both
        // end at M0 - M_p (Simpson error ~ h^4 f'''' ~ 1e-13 relative; tolerance 1e-10).
        let m_end = M0 - seg.propellant_kg;
        assert!(rel(arc.mass_at(tb), m_end) < 1e-12);
        assert!(rel(burned_by_quadrature(&arc, mdot), seg.propellant_kg) < 1e-10);
        let mut last = 1.0;
        for k in 0..=50 {
            let t = t_ca + (tb - t_ca) * k as f64 / 50.0;
            assert!(rel(arc.thrust_accel_mps2(t), a_max) < 1e-13, "accel at {t}");
            let eta = arc.throttle_at(t);
            assert!(
                eta <= last + 1e-15,
                "throttle must fall: {eta} after {last}"
            );
            last = eta;
            // dm/dt = -eta mdot: central difference, step 1e-3 s, truncation
            // k^2 dt^2 / 6 ~ 1e-13, rounding eps M / dt ~ 1e-8 kg/s; tolerance 1e-7 rel.
            if k > 0 && k < 50 {
                let dm = (arc.mass_at(t + 1e-3) - arc.mass_at(t - 1e-3)) / 2e-3;
                assert!(
                    rel(-dm, eta * mdot) < 1e-7,
                    "dm/dt at {t}: {dm} vs {}",
                    -eta * mdot
                );
            }
        }
        // Continuous at t_ca; the throttle starts at 1 and ends at a_max M_end / T_vac.
        assert!(rel(arc.mass_at(t_ca), tv / a_max) < 1e-14);
        assert!((arc.throttle_at(t_ca) - 1.0).abs() < 1e-14);
        assert!(rel(arc.throttle_at(tb), a_max * m_end / tv) < 1e-12);
        assert_eq!(arc.throttle_at(tb + 1e-6), 0.0);
        assert_eq!(arc.mass_at(tb + 50.0), arc.mass_at(tb));
    }

    #[test]
    fn throttle_floor_ends_the_arc() {
        let seg = stage2();
        let (a_max, eta_min) = (30.0, 0.9);
        let arc = ConstantAccelArc::new(M0, &seg, seg.propellant_kg, &limits(Some(a_max), eta_min))
            .unwrap();
        let (tv, mdot) = (seg.vacuum_thrust_n, seg.mass_flow_kg_s);
        let t_fl = arc.t_floor_s().unwrap();
        let m_fl = eta_min * tv / a_max;
        assert!(rel(arc.mass_at(t_fl), m_fl) < 1e-13);
        assert!((arc.throttle_at(t_fl - 1e-9) - eta_min).abs() < 1e-9);
        assert_eq!(arc.throttle_at(t_fl + 1.0), eta_min);
        assert!(arc.thrust_accel_mps2(t_fl + 1.0) > a_max);
        let tb = arc.burn_time_s();
        assert!(rel(tb, t_fl + (m_fl - 41_000.0) / (eta_min * mdot)) < 1e-14);
        assert!(rel(arc.mass_at(tb), 41_000.0) < 1e-12);
        assert!(rel(burned_by_quadrature(&arc, mdot), seg.propellant_kg) < 1e-10);
    }

    #[test]
    fn limit_binding_at_the_start() {
        let seg = stage2();
        // M0 = 45 000 kg < T_vac / 30 = 51 178 kg: binds at t = 0 with eta < 1.
        let arc = ConstantAccelArc::new(45_000.0, &seg, 3_000.0, &limits(Some(30.0), 0.4)).unwrap();
        assert_eq!(arc.t_ca_s(), Some(0.0));
        assert!(rel(arc.throttle_at(0.0), 30.0 * 45_000.0 / seg.vacuum_thrust_n) < 1e-14);
        assert!(rel(arc.mass_at(arc.burn_time_s()), 42_000.0) < 1e-12);
        // eta_min above that start throttle: floored from the start, at eta_min.
        let arc =
            ConstantAccelArc::new(45_000.0, &seg, 3_000.0, &limits(Some(30.0), 0.95)).unwrap();
        assert_eq!(arc.t_floor_s(), Some(0.0));
        assert_eq!(arc.throttle_at(0.5), 0.95);
        assert!(rel(arc.burn_time_s(), 3_000.0 / (0.95 * seg.mass_flow_kg_s)) < 1e-14);
    }

    #[test]
    fn rejects_bad_input() {
        let seg = stage2();
        let l = limits(Some(30.0), 0.4);
        assert!(ConstantAccelArc::new(M0, &seg, M0, &l)
            .unwrap_err()
            .contains("propellant"));
        assert!(ConstantAccelArc::new(-1.0, &seg, 0.0, &l)
            .unwrap_err()
            .contains("start mass"));
        let bad = limits(Some(30.0), 1.5);
        assert!(ConstantAccelArc::new(M0, &seg, 100.0, &bad)
            .unwrap_err()
            .contains("minimum throttle"));
        let bad = limits(Some(0.0), 0.4);
        assert!(ConstantAccelArc::new(M0, &seg, 100.0, &bad)
            .unwrap_err()
            .contains("a_max"));
    }
}
