//! Linear gravity (Eq. 4.2) of one vacuum arc, piecewise in time: the arc is split into
//! sub-arcs, each with its own Schuler frequency omega = r_bar^-3/2, so that -omega^2 r
//! stays close to the inverse-square field along the whole arc. State and costate are
//! continuous at the sub-arc nodes; on each sub-arc the costate is Eq. 5.66 and a burn's
//! state Eqs. 5.67-5.70, in the sub-arc's local time.
//!
//! How the sub-arcs and their frequencies are chosen from a solution is
//! [`super::plan::refine_gravity`].

use super::costate::{self, Costate};
use super::costate_flow::{self, CostateFlow};
use nalgebra::{Matrix3, Matrix3x6, Matrix6, Vector3};

/// The inverse-square field along a reference trajectory of a burn, to turn linear gravity
/// into the true one along it: the burn flies r'' = -omega^2 r + f(t) + A_T 1_pV with the
/// known forcing f(t) = g(r_ref(t)) + omega^2 r_ref(t), g(r) = -r/|r|^3 (mu = 1). Where the
/// burn follows r_ref (the solution it was taken from, [`super::plan::refine_gravity`]) its
/// gravity is the true one, to the interpolation error. f depends on time only, so the
/// costate equations (4.7) and Eq. 5.66 are unchanged and the partials with respect to
/// the start state and costate are those of Eqs. 8.7-8.13; f enters the thrust integrals
/// of Eqs. 5.67-5.68 beside the thrust term.
///
/// r_ref and g(r_ref) are cubic Hermite interpolants of equally spaced samples (r, V)
/// and (g, G V) with G = (3 u u^T - I)/r^3 the gravity gradient; past the ends the end
/// cubics are extrapolated.
#[derive(Debug, Clone, PartialEq)]
pub struct Forcing {
    /// Sample spacing (local time of the arc).
    h: f64,
    /// Local time of the arc at sample 0 (negative once the arc is seen from inside).
    t0: f64,
    r: Vec<Vector3<f64>>,
    v: Vec<Vector3<f64>>,
    g: Vec<Vector3<f64>>,
    dg: Vec<Vector3<f64>>,
}

fn hermite(
    s: f64,
    h: f64,
    (y0, d0): (&Vector3<f64>, &Vector3<f64>),
    (y1, d1): (&Vector3<f64>, &Vector3<f64>),
) -> (Vector3<f64>, Vector3<f64>) {
    let (s2, s3) = (s * s, s * s * s);
    let y = (2.0 * s3 - 3.0 * s2 + 1.0) * y0
        + (s3 - 2.0 * s2 + s) * h * d0
        + (-2.0 * s3 + 3.0 * s2) * y1
        + (s3 - s2) * h * d1;
    let dy = ((6.0 * s2 - 6.0 * s) * (y0 - y1)) / h
        + (3.0 * s2 - 4.0 * s + 1.0) * d0
        + (3.0 * s2 - 2.0 * s) * d1;
    (y, dy)
}

impl Forcing {
    /// From states (r, V) sampled every `h` from local time 0 (at least two samples).
    pub fn from_samples(h: f64, states: &[(Vector3<f64>, Vector3<f64>)]) -> Option<Self> {
        if states.len() < 2 || h <= 0.0 {
            return None;
        }
        let mut f = Self {
            h,
            t0: 0.0,
            r: Vec::with_capacity(states.len()),
            v: Vec::with_capacity(states.len()),
            g: Vec::with_capacity(states.len()),
            dg: Vec::with_capacity(states.len()),
        };
        for (r, v) in states {
            let n = r.norm();
            let u = r / n;
            let gg = (3.0 * u * u.transpose() - Matrix3::identity()) / n.powi(3);
            f.r.push(*r);
            f.v.push(*v);
            f.g.push(-r / n.powi(3));
            f.dg.push(gg * v);
        }
        Some(f)
    }

    /// Largest distance between the reference positions of two forcings (radius units;
    /// 1 if they are not sampled alike).
    pub fn distance(&self, other: &Self) -> f64 {
        if self.r.len() != other.r.len() || self.t0 != other.t0 {
            return 1.0;
        }
        self.r
            .iter()
            .zip(&other.r)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max)
    }

    /// f(t) and f'(t) at local time t for a sub-arc of frequency omega.
    pub fn at(&self, t: f64, omega: f64) -> (Vector3<f64>, Vector3<f64>) {
        let n = self.r.len() - 1;
        let x = (t - self.t0) / self.h;
        let i = (x.floor().max(0.0) as usize).min(n - 1);
        let s = x - i as f64;
        let (r, v) = hermite(
            s,
            self.h,
            (&self.r[i], &self.v[i]),
            (&self.r[i + 1], &self.v[i + 1]),
        );
        let (g, dg) = hermite(
            s,
            self.h,
            (&self.g[i], &self.dg[i]),
            (&self.g[i + 1], &self.dg[i + 1]),
        );
        let w2 = omega * omega;
        (g + w2 * r, dg + w2 * v)
    }
}

/// The piecewise linear-gravity model of one arc.
#[derive(Debug, Clone, PartialEq)]
pub struct ArcGravity {
    /// Start of each sub-arc in the arc's local time (nondimensional): starts[0] = 0,
    /// strictly increasing.
    starts: Vec<f64>,
    /// Schuler frequency of each sub-arc.
    omegas: Vec<f64>,
    /// The forcing that makes a burn's gravity the true one along a reference trajectory.
    forcing: Option<Forcing>,
    /// The costate of the inverse-square field along the same reference trajectory; when
    /// present it replaces Eq. 5.66 on every sub-arc (the frequencies then act on the
    /// state only).
    flow: Option<CostateFlow>,
}

/// The costate model of one sub-arc, from p0 at the sub-arc's start: Eq. 5.66 with the
/// sub-arc's frequency, or the inverse-square flow p(t_off + z) = Phi(t_off + z)
/// Phi(t_off)^-1 p0 ([`CostateFlow`]).
// One value lives on the stack per sub-arc propagation; boxing the 288-byte matrix would
// allocate in the burns' hot loop instead.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum SubArcCostate<'a> {
    Linear(f64),
    Flow {
        flow: &'a CostateFlow,
        t_off: f64,
        inv: Matrix6<f64>,
    },
}

impl SubArcCostate<'_> {
    /// p(z), dp/dz and dp/dp0 after z from p0.
    pub fn at(&self, p0: &Costate, z: f64) -> (Costate, Costate, Matrix6<f64>) {
        match self {
            SubArcCostate::Linear(w) => {
                let m = costate::transition(*w, z);
                let p = m * p0;
                (p, costate::rate(*w, &p), m)
            }
            SubArcCostate::Flow { flow, t_off, inv } => {
                let (phi, dphi) = flow.at(t_off + z);
                let m = phi * inv;
                (m * p0, dphi * (inv * p0), m)
            }
        }
    }

    /// The coordinates q of p0 in which [`Self::primer`] is linear with a cheap matrix:
    /// p0 itself under Eq. 5.66, Phi(t_off)^-1 p0 under the flow.
    pub fn coordinates(&self, p0: &Costate) -> Costate {
        match self {
            SubArcCostate::Linear(_) => *p0,
            SubArcCostate::Flow { inv, .. } => inv * p0,
        }
    }

    /// The primer p_V(z), its rate dp_V/dz and dp_V/dq (3x6) after z, from the
    /// coordinates q = [`Self::coordinates`] of p0 (d/dp0 = [`Self::to_p0`] of d/dq);
    /// (s, c) = (sin, cos)(omega z) of the sub-arc's frequency, which the caller has.
    pub fn primer(
        &self,
        q: &Costate,
        z: f64,
        (s, c): (f64, f64),
    ) -> (Vector3<f64>, Vector3<f64>, Matrix3x6<f64>) {
        match self {
            SubArcCostate::Linear(w) => {
                // Eq. 5.66 and its p0-partial; p_V' = -p_r (Eq. 4.7).
                let (pr0, pv0) = (costate::p_r(q), costate::p_v(q));
                let pv = c * pv0 - (s / w) * pr0;
                let pr = w * s * pv0 + c * pr0;
                let mut d = Matrix3x6::zeros();
                for i in 0..3 {
                    d[(i, i)] = -s / w;
                    d[(i, i + 3)] = c;
                }
                (pv, -pr, d)
            }
            SubArcCostate::Flow { flow, t_off, .. } => {
                let (phi_v, dphi_v) = flow.primer_rows(t_off + z);
                (phi_v * q, dphi_v * q, phi_v)
            }
        }
    }

    /// A derivative with respect to the coordinates q turned into one with respect to p0.
    pub fn to_p0(&self, d_dq: &Matrix3x6<f64>) -> Matrix3x6<f64> {
        match self {
            SubArcCostate::Linear(_) => *d_dq,
            SubArcCostate::Flow { inv, .. } => d_dq * inv,
        }
    }
}

/// One sub-arc over [start, end] of local time with frequency omega.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    pub start: f64,
    pub end: f64,
    pub omega: f64,
}

impl ArcGravity {
    /// One frequency for the whole arc.
    pub fn uniform(omega: f64) -> Self {
        Self {
            starts: vec![0.0],
            omegas: vec![omega],
            forcing: None,
            flow: None,
        }
    }

    /// Sub-arcs starting at `starts` (the first at 0) with frequencies `omegas`.
    pub fn new(starts: Vec<f64>, omegas: Vec<f64>) -> Self {
        assert!(!starts.is_empty() && starts.len() == omegas.len());
        assert!(starts[0] == 0.0 && starts.windows(2).all(|w| w[1] > w[0]));
        Self {
            starts,
            omegas,
            forcing: None,
            flow: None,
        }
    }

    /// The same model with the forcing `f` on top of the linear field.
    pub fn with_forcing(self, forcing: Option<Forcing>) -> Self {
        Self { forcing, ..self }
    }

    pub fn forcing(&self) -> Option<&Forcing> {
        self.forcing.as_ref()
    }

    /// The same model with the costate of the inverse-square field along a reference
    /// trajectory in place of Eq. 5.66.
    pub fn with_flow(self, flow: Option<CostateFlow>) -> Self {
        Self { flow, ..self }
    }

    pub fn flow(&self) -> Option<&CostateFlow> {
        self.flow.as_ref()
    }

    /// The costate model of sub-arc `span`.
    pub fn sub_arc(&self, span: &Span) -> SubArcCostate<'_> {
        match &self.flow {
            Some(flow) => SubArcCostate::Flow {
                flow,
                t_off: span.start,
                inv: costate_flow::inverse_at(flow, span.start),
            },
            None => SubArcCostate::Linear(span.omega),
        }
    }

    /// Costate after t from p0 at local time 0, its rate in t and dp/dp0.
    pub fn costate_with_partials(&self, p0: &Costate, t: f64) -> (Costate, Costate, Matrix6<f64>) {
        match &self.flow {
            Some(flow) => {
                let (m, dm) = costate_flow::between(flow, 0.0, t);
                (m * p0, dm * p0, m)
            }
            None => {
                let m = self.transition(t);
                let p = m * p0;
                (p, costate::rate(self.omega_at(t), &p), m)
            }
        }
    }

    /// The forcing f(t) and f'(t) at local time t (zero without one).
    pub fn forcing_at(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        match &self.forcing {
            Some(f) => f.at(t, self.omega_at(t)),
            None => (Vector3::zeros(), Vector3::zeros()),
        }
    }

    /// Number of sub-arcs.
    pub fn len(&self) -> usize {
        self.omegas.len()
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    pub fn starts(&self) -> &[f64] {
        &self.starts
    }

    pub fn omegas(&self) -> &[f64] {
        &self.omegas
    }

    /// Frequency of the first sub-arc (the one an arc's start belongs to).
    pub fn first(&self) -> f64 {
        self.omegas[0]
    }

    /// The sub-arcs that cover [0, t]: every sub-arc starting before t, the last one cut at
    /// t (the last sub-arc extends past its planned end when t is longer). For t <= 0 the
    /// first sub-arc, run backwards.
    pub fn spans(&self, t: f64) -> Vec<Span> {
        self.spans_from(0.0, t)
    }

    /// The sub-arcs that cover [t0, t0 + t] of local time, cut at both ends (for t <= 0
    /// the sub-arc holding t0, run backwards).
    pub fn spans_from(&self, t0: f64, t: f64) -> Vec<Span> {
        let end = t0 + t;
        let first = self.starts.iter().skip(1).filter(|&&s| s <= t0).count();
        let last = if t > 0.0 {
            self.starts.iter().skip(1).filter(|&&s| s < end).count()
        } else {
            first
        };
        (first..=last)
            .map(|k| Span {
                start: if k == first { t0 } else { self.starts[k] },
                end: if k == last { end } else { self.starts[k + 1] },
                omega: self.omegas[k],
            })
            .collect()
    }

    /// Costate at t0 + t from p at local time t0.
    pub fn costate_between(&self, p: &Costate, t0: f64, t: f64) -> Costate {
        if let Some(flow) = &self.flow {
            return costate_flow::between(flow, t0, t0 + t).0 * p;
        }
        self.spans_from(t0, t)
            .iter()
            .fold(*p, |p, s| costate::propagate(s.omega, &p, s.end - s.start))
    }

    /// Frequency in force at local time t (the sub-arc ending at t if t is a node).
    pub fn omega_at(&self, t: f64) -> f64 {
        let n = self.starts.iter().skip(1).filter(|&&s| s < t).count();
        self.omegas[n]
    }

    /// Costate transition over [0, t] (Eq. 5.66 chained over the sub-arcs, or the
    /// inverse-square flow).
    pub fn transition(&self, t: f64) -> Matrix6<f64> {
        if let Some(flow) = &self.flow {
            return costate_flow::between(flow, 0.0, t).0;
        }
        self.spans(t).iter().fold(Matrix6::identity(), |m, s| {
            costate::transition(s.omega, s.end - s.start) * m
        })
    }

    /// Costate after t from p0.
    pub fn costate(&self, p0: &Costate, t: f64) -> Costate {
        if self.flow.is_some() {
            return self.transition(t) * p0;
        }
        self.spans(t)
            .iter()
            .fold(*p0, |p, s| costate::propagate(s.omega, &p, s.end - s.start))
    }

    /// The same model seen from local time `t0` on (for an arc re-planned from inside it):
    /// the sub-arcs ended by t0 dropped, the others shifted by -t0.
    pub fn after(&self, t0: f64) -> Self {
        if t0 <= 0.0 {
            return self.clone();
        }
        let first = self.starts.iter().skip(1).filter(|&&s| s <= t0).count();
        let mut starts = vec![0.0];
        starts.extend(self.starts[first + 1..].iter().map(|s| s - t0));
        Self {
            starts,
            omegas: self.omegas[first..].to_vec(),
            forcing: self.forcing.clone().map(|f| Forcing { t0: f.t0 - t0, ..f }),
            flow: self.flow.as_ref().map(|f| f.after(t0)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn three() -> ArcGravity {
        ArcGravity::new(vec![0.0, 0.1, 0.25], vec![1.0, 0.97, 0.95])
    }

    #[test]
    fn costate_is_continuous_and_chains() {
        let g = three();
        let p0 = Costate::new(0.3, -0.2, 0.1, 0.8, 0.4, -0.5);
        // Across a node the costate is continuous.
        let a = g.costate(&p0, 0.1 - 1e-12);
        let b = g.costate(&p0, 0.1 + 1e-12);
        assert!((a - b).norm() < 1e-10);
        // Chaining: from the node on, the first-piece frequency is gone.
        let mid = g.costate(&p0, 0.1);
        let end = g.after(0.1).costate(&mid, 0.3);
        assert!((end - g.costate(&p0, 0.4)).norm() < 1e-14);
        assert!((g.transition(0.4) * p0 - g.costate(&p0, 0.4)).norm() < 1e-14);
        // One sub-arc is Eq. 5.66.
        let u = ArcGravity::uniform(0.9);
        assert!((u.costate(&p0, 0.7) - costate::propagate(0.9, &p0, 0.7)).norm() < 1e-15);
    }

    #[test]
    fn spans_cover_the_interval() {
        let g = three();
        let s = g.spans(0.2);
        assert_eq!(s.len(), 2);
        assert_eq!((s[0].start, s[0].end, s[1].end), (0.0, 0.1, 0.2));
        assert_eq!(g.spans(0.1).len(), 1);
        assert_eq!(g.spans(1.0).len(), 3);
        assert_eq!(g.omega_at(0.1), 1.0);
        assert_eq!(g.omega_at(0.3), 0.95);
        let a = g.after(0.15);
        assert_eq!(a.starts(), &[0.0, 0.1]);
        assert_eq!(a.omegas(), &[0.97, 0.95]);
    }
}
