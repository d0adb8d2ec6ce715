//! The prescribed throttle and mass over the atmospheric segments (Sec. 3.2: "the vehicle's
//! mass could be treated as a prescribed function of time"; Sec. 3.5.1: the throttle is a
//! prescribed input).
//!
//! Time is the nondimensional tau of Sec. 3.2, starting at lift-off (tau = 0). The throttle
//! eta(tau) is piecewise linear through samples and held constant outside them. The
//! atmospheric segments (the vehicle's leading `atmospheric = true` segments) burn in order:
//! segment k burns its whole propellant load at the throttle eta(tau) with mass flow
//! eta * mdot_k (Eq. 3.1), then drops its jettison mass and the next segment starts at once.
//! tau_1 is the moment the last atmospheric segment's propellant is gone. The mass integral
//! of a piecewise-linear throttle is piecewise quadratic, so masses and segment ends are
//! exact (no quadrature error).

use super::EndoInput;
use super::EndoModelError;
use crate::model::units::Scales;

/// Where one atmospheric segment burns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentSpan {
    /// Index into `mission.vehicle.segments`.
    pub segment: usize,
    pub tau_start: f64,
    /// Burnout: the segment's propellant is gone.
    pub tau_end: f64,
    pub mass_start_kg: f64,
    /// Mass at burnout, before the jettison.
    pub mass_end_kg: f64,
    pub jettison_kg: f64,
    /// Full-throttle mass flow in kg per unit of nondimensional time.
    pub full_mass_flow_kg_per_tau: f64,
}

/// Throttle eta(tau), mass m(tau) (kg) and active segment over [0, tau_1].
#[derive(Debug, Clone, PartialEq)]
pub struct ThrustHistory {
    tau: Vec<f64>,
    eta: Vec<f64>,
    /// cum[i] = integral of eta from tau[0] to tau[i].
    cum: Vec<f64>,
    spans: Vec<SegmentSpan>,
}

impl ThrustHistory {
    /// The prescribed throttle eta_0 (`vehicle.limits.nominal`) throughout; tau_1 is the
    /// sum of the atmospheric full-eta_0 burn times. Returns the history and tau_1.
    pub fn full_throttle(input: &EndoInput) -> Result<(Self, f64), EndoModelError> {
        let eta0 = input.vehicle.limits.nominal;
        Self::from_samples(input, &[0.0], &[eta0])
    }

    /// Piecewise-linear throttle through (`tau[i]`, `eta[i]`), held constant before the
    /// first and after the last sample (for instance the q-limited throttle flown by the
    /// previous iterate). `tau` must be finite and strictly increasing and each `eta` finite
    /// in (0, 1]. Returns the history and tau_1, the time the atmospheric propellant is gone.
    pub fn from_samples(
        input: &EndoInput,
        tau: &[f64],
        eta: &[f64],
    ) -> Result<(Self, f64), EndoModelError> {
        if tau.is_empty() || tau.len() != eta.len() {
            return Err(EndoModelError::SampleCount {
                tau_len: tau.len(),
                eta_len: eta.len(),
            });
        }
        for (index, (&t, &e)) in tau.iter().zip(eta).enumerate() {
            let increasing = index == 0 || t > tau[index - 1];
            if !(t.is_finite() && increasing) {
                return Err(EndoModelError::SampleTime { index, tau: t });
            }
            if !(e.is_finite() && e > 0.0 && e <= 1.0) {
                return Err(EndoModelError::SampleThrottle { index, eta: e });
            }
        }
        let mut cum = vec![0.0; tau.len()];
        for i in 1..tau.len() {
            cum[i] = cum[i - 1] + 0.5 * (eta[i - 1] + eta[i]) * (tau[i] - tau[i - 1]);
        }
        let mut h = Self {
            tau: tau.to_vec(),
            eta: eta.to_vec(),
            cum,
            spans: Vec::new(),
        };
        h.spans = h.burn_segments(input)?;
        let tau1 = h.tau1();
        Ok((h, tau1))
    }

    /// The throttle samples (tau, eta) of this history.
    pub fn samples(&self) -> (&[f64], &[f64]) {
        (&self.tau, &self.eta)
    }

    /// A history re-based on a flight at tau0 (an in-flight re-plan): before tau0 the
    /// throttle is the constant that burns exactly what the flight has burned (segments
    /// before `segment` whole, `used_kg` of `segment`), so the masses from tau0 on are the
    /// flight's; at tau0 the throttle is `eta_now`, after it the samples `later` (those
    /// beyond tau0). With an off-nominal mass flow the constant can exceed 1: it is
    /// clamped, and the planned mass then differs from the flown one by the excess.
    pub fn rebased(
        input: &EndoInput,
        tau0: f64,
        segment: usize,
        used_kg: f64,
        eta_now: f64,
        later: &[(f64, f64)],
    ) -> Result<(Self, f64), EndoModelError> {
        let scales = Scales::new(&input.planet);
        let segs = &input.vehicle.segments;
        let flow = |k: usize| scales.mass_flow_nd(segs[k].mass_flow_kg_s);
        let burned: f64 = (0..segment.min(segs.len()))
            .map(|k| segs[k].propellant_kg / flow(k))
            .sum::<f64>()
            + segs.get(segment).map_or(0.0, |_| used_kg / flow(segment));
        let (mut tau, mut eta) = (Vec::new(), Vec::new());
        if tau0 > 1e-9 {
            let eps = (1e-6_f64).min(0.5 * tau0);
            let mean = ((burned - 0.5 * eta_now * eps) / (tau0 - 0.5 * eps)).clamp(1e-6, 1.0);
            tau.extend([0.0, tau0 - eps]);
            eta.extend([mean, mean]);
        }
        tau.push(tau0);
        eta.push(eta_now.clamp(1e-6, 1.0));
        for &(t, e) in later.iter().filter(|(t, _)| *t > tau0 + 1e-9) {
            tau.push(t);
            eta.push(e.clamp(1e-6, 1.0));
        }
        Self::from_samples(input, &tau, &eta)
    }

    /// Burn the atmospheric segments in order from lift-off.
    fn burn_segments(&self, input: &EndoInput) -> Result<Vec<SegmentSpan>, EndoModelError> {
        let v = &input.vehicle;
        let scales = Scales::new(&input.planet);
        let (mut tau, mut mass_kg) = (0.0, v.liftoff_mass_kg);
        let mut spans = Vec::new();
        for (k, seg) in v
            .segments
            .iter()
            .enumerate()
            .take_while(|(_, s)| s.atmospheric)
        {
            let flow = scales.mass_flow_nd(seg.mass_flow_kg_s);
            if !(flow.is_finite() && flow > 0.0 && seg.propellant_kg >= 0.0) {
                return Err(EndoModelError::BadSegment {
                    segment: k,
                    mass_flow_kg_s: seg.mass_flow_kg_s,
                    propellant_kg: seg.propellant_kg,
                });
            }
            let tau_end = self.time_of_integral(self.integral(tau) + seg.propellant_kg / flow);
            let mass_end_kg = mass_kg - seg.propellant_kg;
            if mass_end_kg.is_nan() || mass_end_kg <= 0.0 {
                return Err(EndoModelError::NoMass {
                    segment: k,
                    mass_kg: mass_end_kg,
                });
            }
            spans.push(SegmentSpan {
                segment: k,
                tau_start: tau,
                tau_end,
                mass_start_kg: mass_kg,
                mass_end_kg,
                jettison_kg: seg.jettison_kg,
                full_mass_flow_kg_per_tau: flow,
            });
            tau = tau_end;
            mass_kg = mass_end_kg - seg.jettison_kg;
        }
        if spans.is_empty() {
            return Err(EndoModelError::NoAtmosphericSegment);
        }
        Ok(spans)
    }

    /// tau_1: burnout of the last atmospheric segment.
    pub fn tau1(&self) -> f64 {
        self.spans.last().map_or(0.0, |s| s.tau_end)
    }

    /// The atmospheric segments in flight order.
    pub fn spans(&self) -> &[SegmentSpan] {
        &self.spans
    }

    /// The span burning at `tau`: the first whose burnout is after `tau` (so at an interior
    /// staging time the next segment), the last one at and after tau_1.
    pub fn span(&self, tau: f64) -> &SegmentSpan {
        let k = self.spans.partition_point(|s| s.tau_end <= tau);
        &self.spans[k.min(self.spans.len() - 1)]
    }

    /// Index into `vehicle.segments` of the segment burning at `tau`.
    pub fn segment(&self, tau: f64) -> usize {
        self.span(tau).segment
    }

    /// eta(tau).
    pub fn throttle(&self, tau: f64) -> f64 {
        let (t, e) = (&self.tau, &self.eta);
        let n = t.len();
        if tau <= t[0] {
            return e[0];
        }
        if tau >= t[n - 1] {
            return e[n - 1];
        }
        let i = t.partition_point(|&x| x <= tau) - 1;
        let w = (tau - t[i]) / (t[i + 1] - t[i]);
        e[i] + w * (e[i + 1] - e[i])
    }

    /// m(tau) in kg: the mass of the segment burning at `tau` (before its jettison at tau_1).
    pub fn mass_kg(&self, tau: f64) -> f64 {
        let s = self.span(tau);
        s.mass_start_kg
            - s.full_mass_flow_kg_per_tau * (self.integral(tau) - self.integral(s.tau_start))
    }

    /// dm/dtau (kg per unit of nondimensional time, negative while burning): the m' of
    /// Eqs. 3.23-3.24.
    pub fn mass_rate_kg_per_tau(&self, tau: f64) -> f64 {
        -self.span(tau).full_mass_flow_kg_per_tau * self.throttle(tau)
    }

    /// Mass (kg) at tau_1 after the last atmospheric jettison: the start mass of the vacuum
    /// portion.
    pub fn mass_after_tau1_kg(&self) -> f64 {
        self.spans
            .last()
            .map_or(0.0, |s| s.mass_end_kg - s.jettison_kg)
    }

    /// The time at which this history has burned, in the same segment, the propellant that
    /// `other` (a history of the same vehicle) has burned at `tau` (clamped to
    /// [0, other's tau_1]): maps a trajectory planned under `other` onto this history by
    /// propellant used instead of by time, so the mass at the mapped time is the same.
    pub fn time_at_same_burn(&self, other: &ThrustHistory, tau: f64) -> f64 {
        let tau = tau.clamp(0.0, other.tau1());
        let k = other.spans.partition_point(|s| s.tau_end <= tau);
        let k = k.min(other.spans.len() - 1).min(self.spans.len() - 1);
        let (o, s) = (&other.spans[k], &self.spans[k]);
        let burned = other.integral(tau) - other.integral(o.tau_start);
        self.time_of_integral(self.integral(s.tau_start) + burned)
            .clamp(s.tau_start, s.tau_end)
    }

    /// F(tau) = integral of eta from tau[0] to tau (negative before tau[0]).
    fn integral(&self, tau: f64) -> f64 {
        let (t, e, c) = (&self.tau, &self.eta, &self.cum);
        let n = t.len();
        if tau <= t[0] {
            return e[0] * (tau - t[0]);
        }
        if tau >= t[n - 1] {
            return c[n - 1] + e[n - 1] * (tau - t[n - 1]);
        }
        let i = t.partition_point(|&x| x <= tau) - 1;
        let x = tau - t[i];
        let slope = (e[i + 1] - e[i]) / (t[i + 1] - t[i]);
        c[i] + x * (e[i] + 0.5 * slope * x)
    }

    /// The tau at which F(tau) = `f` (F is strictly increasing since eta > 0).
    fn time_of_integral(&self, f: f64) -> f64 {
        let (t, e, c) = (&self.tau, &self.eta, &self.cum);
        let n = t.len();
        if f <= 0.0 {
            return t[0] + f / e[0];
        }
        if f >= c[n - 1] {
            return t[n - 1] + (f - c[n - 1]) / e[n - 1];
        }
        let i = c.partition_point(|&x| x <= f) - 1;
        // e_i x + (slope/2) x^2 = f - c_i on [0, dt]: the root in the cancellation-free form
        // 2 d / (e_i + sqrt(e_i^2 + 2 slope d)); the discriminant is eta(x)^2 > 0 there.
        let d = f - c[i];
        let slope = (e[i + 1] - e[i]) / (t[i + 1] - t[i]);
        let disc = (e[i] * e[i] + 2.0 * slope * d).max(0.0);
        t[i] + 2.0 * d / (e[i] + disc.sqrt())
    }
}
