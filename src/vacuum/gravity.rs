//! Linear gravity (Eq. 4.2) of one vacuum arc, piecewise in time: the arc is split into
//! sub-arcs, each with its own Schuler frequency omega = r_bar^-3/2, so that -omega^2 r
//! stays close to the inverse-square field along the whole arc. State and costate are
//! continuous at the sub-arc nodes; on each sub-arc the costate is Eq. 5.66 and a burn's
//! state Eqs. 5.67-5.70, in the sub-arc's local time.
//!
//! How the sub-arcs and their frequencies are chosen from a solution is
//! [`super::plan::refine_gravity`].

use super::costate::{self, Costate};
use nalgebra::Matrix6;

/// The piecewise linear-gravity model of one arc.
#[derive(Debug, Clone, PartialEq)]
pub struct ArcGravity {
    /// Start of each sub-arc in the arc's local time (nondimensional): starts[0] = 0,
    /// strictly increasing.
    starts: Vec<f64>,
    /// Schuler frequency of each sub-arc.
    omegas: Vec<f64>,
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
        }
    }

    /// Sub-arcs starting at `starts` (the first at 0) with frequencies `omegas`.
    pub fn new(starts: Vec<f64>, omegas: Vec<f64>) -> Self {
        assert!(!starts.is_empty() && starts.len() == omegas.len());
        assert!(starts[0] == 0.0 && starts.windows(2).all(|w| w[1] > w[0]));
        Self { starts, omegas }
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
        let n = self.starts.iter().skip(1).filter(|&&s| s < t).count() + 1;
        (0..n)
            .map(|k| Span {
                start: self.starts[k],
                end: if k + 1 < n { self.starts[k + 1] } else { t },
                omega: self.omegas[k],
            })
            .collect()
    }

    /// Frequency in force at local time t (the sub-arc ending at t if t is a node).
    pub fn omega_at(&self, t: f64) -> f64 {
        let n = self.starts.iter().skip(1).filter(|&&s| s < t).count();
        self.omegas[n]
    }

    /// Costate transition over [0, t] (Eq. 5.66 chained over the sub-arcs).
    pub fn transition(&self, t: f64) -> Matrix6<f64> {
        self.spans(t).iter().fold(Matrix6::identity(), |m, s| {
            costate::transition(s.omega, s.end - s.start) * m
        })
    }

    /// Costate after t from p0.
    pub fn costate(&self, p0: &Costate, t: f64) -> Costate {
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
