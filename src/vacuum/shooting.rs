//! Multiple-shooting formulation of the vacuum problem (Sec. 5.3.3, Eqs. 5.74-5.84) for a
//! general arc sequence, with its analytical Jacobian (Appendix A).
//!
//! Arcs: burns (fixed duration, or free for the last one) and coasts (free duration).
//! Unknowns z, in this order (the dissertation's Eq. 5.83 for burn-coast-burn holds the
//! same 32 numbers: p_1, p^+_meco, x^+_meco, tau_oms, p^+_oms, x^+_oms, tau_f):
//!   p at the start of arc 0 (6), then for each later arc k its start (x_k, p_k) (12),
//!   then the free durations in arc order (coast lengths, last burn length).
//! Residuals S:
//!   for each interior node, p^- - p^+ (6) and x^- - x^+ (6) (Eqs. 5.76-5.79);
//!   the 6 terminal conditions and H(tau_f) = 0 (Eq. 5.80);
//!   for each coast, H_NT = 0 at its end (Eqs. 4.10, 5.81), evaluated on the node values
//!   with the Schuler frequency of the burn that follows.
//! A burn-coast-burn sequence thus has 6 + 24 + 2 = 32 unknowns and residuals.

use super::burn::{self, ArcEnd, State};
use super::coast;
use super::costate::{self, Costate};
use super::elements_target;
use super::gravity::ArcGravity;
use super::quadrature::Milne;
use super::terminal::{self, TerminalTarget};
use super::thrust::BurnThrust;
use crate::mission::CoastMethod;
use crate::numerics::kepler::KeplerError;
use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

/// Duration of an arc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Duration {
    Fixed(f64),
    /// Chosen by the solver, at most this long.
    Free {
        max: f64,
    },
}

/// The columns of one arc's unknowns in the shooting Jacobian: its start costate, its start
/// state (none for the first arc, whose state is given) and its duration (if free).
struct ArcColumns {
    p: usize,
    x: Option<usize>,
    duration: Option<usize>,
}

/// One arc of the vacuum sequence. Each arc carries its own linear-gravity model
/// (Eq. 4.2, piecewise in time: [`ArcGravity`]; see [`super::plan::refine_gravity`] for how
/// it is chosen).
#[derive(Debug, Clone, PartialEq)]
pub enum Arc {
    Burn {
        thrust: BurnThrust,
        duration: Duration,
        gravity: ArcGravity,
    },
    Coast {
        gravity: ArcGravity,
    },
}

impl Arc {
    pub fn gravity(&self) -> &ArcGravity {
        match self {
            Arc::Burn { gravity, .. } | Arc::Coast { gravity } => gravity,
        }
    }
    pub fn set_gravity(&mut self, g: ArcGravity) {
        match self {
            Arc::Burn { gravity, .. } | Arc::Coast { gravity } => *gravity = g,
        }
    }
    /// One Schuler frequency for the whole arc.
    pub fn set_omega(&mut self, w: f64) {
        self.set_gravity(ArcGravity::uniform(w));
    }
}

/// The vacuum problem in solver units.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub x0: State,
    pub arcs: Vec<Arc>,
    pub target: TerminalTarget,
    pub rule: Milne,
    pub coast_method: CoastMethod,
}

/// Why a sequence cannot be solved by this formulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SequenceError {
    #[error("the arc sequence is empty")]
    Empty,
    #[error("the last arc must be a burn of free duration (it fixes tau_f, Eq. 4.9)")]
    LastNotFreeBurn,
    #[error("only the last burn may have a free duration (arc {0} is a free burn)")]
    FreeBurnNotLast(usize),
    #[error("two coasts in a row (arcs {0} and {1})")]
    AdjacentCoasts(usize, usize),
}

impl Problem {
    /// Check the sequence is one this formulation handles.
    pub fn validate(&self) -> Result<(), SequenceError> {
        let n = self.arcs.len();
        if n == 0 {
            return Err(SequenceError::Empty);
        }
        for (k, a) in self.arcs.iter().enumerate() {
            if let Arc::Burn {
                duration: Duration::Free { .. },
                ..
            } = a
            {
                if k + 1 != n {
                    return Err(SequenceError::FreeBurnNotLast(k));
                }
            }
            if k > 0
                && matches!(a, Arc::Coast { .. })
                && matches!(self.arcs[k - 1], Arc::Coast { .. })
            {
                return Err(SequenceError::AdjacentCoasts(k - 1, k));
            }
        }
        match self.arcs[n - 1] {
            Arc::Burn {
                duration: Duration::Free { .. },
                ..
            } => Ok(()),
            _ => Err(SequenceError::LastNotFreeBurn),
        }
    }

    /// Indices of the arcs whose duration is an unknown.
    pub fn free_arcs(&self) -> Vec<usize> {
        (0..self.arcs.len())
            .filter(|&k| {
                matches!(
                    self.arcs[k],
                    Arc::Coast { .. }
                        | Arc::Burn {
                            duration: Duration::Free { .. },
                            ..
                        }
                )
            })
            .collect()
    }

    pub fn n_unknowns(&self) -> usize {
        6 + 12 * (self.arcs.len() - 1) + self.free_arcs().len() + self.target.n_multipliers()
    }

    /// Offset of the terminal multipliers nu (kind `Elements` targets) in z.
    fn multiplier_offset(&self) -> usize {
        self.duration_offset() + self.free_arcs().len()
    }

    /// The multipliers nu read from z (empty unless the target is kind `Elements`).
    pub fn multipliers(&self, z: &DVector<f64>) -> Vec<f64> {
        let o = self.multiplier_offset();
        (0..self.target.n_multipliers()).map(|k| z[o + k]).collect()
    }

    /// Offset of the start (x_k, p_k) of arc k >= 1 in z: x first, then p.
    fn node_offset(k: usize) -> usize {
        6 + 12 * (k - 1)
    }

    fn duration_offset(&self) -> usize {
        6 + 12 * (self.arcs.len() - 1)
    }

    /// Start state and costate of arc k read from z.
    pub fn arc_start(&self, z: &DVector<f64>, k: usize) -> (State, Costate) {
        if k == 0 {
            (
                self.x0,
                Vector6::from_iterator(z.rows(0, 6).iter().copied()),
            )
        } else {
            let o = Self::node_offset(k);
            (
                Vector6::from_iterator(z.rows(o, 6).iter().copied()),
                Vector6::from_iterator(z.rows(o + 6, 6).iter().copied()),
            )
        }
    }

    /// Durations of every arc read from z.
    pub fn durations(&self, z: &DVector<f64>) -> Vec<f64> {
        let mut j = self.duration_offset();
        self.arcs
            .iter()
            .map(|a| match a {
                Arc::Burn {
                    duration: Duration::Fixed(t),
                    ..
                } => *t,
                _ => {
                    j += 1;
                    z[j - 1]
                }
            })
            .collect()
    }

    /// Propagate arc k from (x, p) over t.
    pub fn propagate_arc(
        &self,
        k: usize,
        x: &State,
        p: &Costate,
        t: f64,
    ) -> Result<ArcEnd, KeplerError> {
        match &self.arcs[k] {
            Arc::Burn {
                thrust, gravity, ..
            } => Ok(burn::propagate_piecewise(
                gravity, thrust, &self.rule, x, p, t,
            )),
            Arc::Coast { gravity } => coast::propagate(gravity, self.coast_method, x, p, t),
        }
    }

    /// The end of arc k from (x, p) over t without the partials (they are left zero): a
    /// burn by [`burn::advance_piecewise_from`], the same arithmetic as
    /// [`Self::propagate_arc`] and so the same x and p to the bit, for the residual alone
    /// (Eqs. 5.76-5.81 need only the end's state and costate).
    fn arc_end_only(
        &self,
        k: usize,
        x: &State,
        p: &Costate,
        t: f64,
    ) -> Result<ArcEnd, KeplerError> {
        match &self.arcs[k] {
            Arc::Burn {
                thrust, gravity, ..
            } => {
                let (xe, pe) =
                    burn::advance_piecewise_from(gravity, thrust, 0.0, &self.rule, x, p, t);
                Ok(ArcEnd {
                    x: xe,
                    p: pe,
                    dx_dx0: Matrix6::zeros(),
                    dx_dp0: Matrix6::zeros(),
                    dp_dp0: Matrix6::zeros(),
                    dx_dt: State::zeros(),
                    dp_dt: Costate::zeros(),
                })
            }
            Arc::Coast { .. } => self.propagate_arc(k, x, p, t),
        }
    }

    /// The states of arc k at the local times `times` (increasing, none before 0) from
    /// (x, p) at its start, each step with one Milne panel (Eq. 5.71) for a burn's thrust
    /// integrals: a burn under the costate flow with the flow's constant coordinates of p
    /// ([`burn::advance_state_in_flow`]), one under Eq. 5.66 with its costate carried
    /// step by step; a coast by Kepler's f and g (Eq. 5.72; the costate is not needed).
    /// Stops at the first step that fails (fewer states than times).
    pub fn states_at(&self, k: usize, x: &State, p: &Costate, times: &[f64]) -> Vec<State> {
        let rule = Milne::new(1);
        let mut out = Vec::with_capacity(times.len());
        let (mut x, mut p) = (*x, *p);
        let mut t = 0.0;
        let q = match &self.arcs[k] {
            Arc::Burn { gravity, .. } => gravity
                .flow()
                .map(|f| crate::vacuum::costate_flow::inverse_at(f, 0.0) * p),
            Arc::Coast { .. } => None,
        };
        for &ts in times {
            let h = ts - t;
            if h > 0.0 {
                let next = match &self.arcs[k] {
                    Arc::Burn {
                        thrust, gravity, ..
                    } => match &q {
                        Some(q) => burn::advance_state_in_flow(gravity, thrust, t, &rule, &x, q, h),
                        None => {
                            let (xn, pn) =
                                burn::advance_piecewise_from(gravity, thrust, t, &rule, &x, &p, h);
                            p = pn;
                            Some(xn)
                        }
                    },
                    Arc::Coast { .. } => {
                        let r0 = nalgebra::Vector3::new(x[0], x[1], x[2]);
                        let v0 = nalgebra::Vector3::new(x[3], x[4], x[5]);
                        crate::numerics::kepler::propagate_universal(&r0, &v0, h, 1.0)
                            .ok()
                            .map(|s| costate::join(&s.r, &s.v))
                    }
                };
                match next {
                    Some(xn) => x = xn,
                    None => break,
                }
                t = ts;
            }
            out.push(x);
        }
        out
    }

    /// Residuals S(z) and, if asked, the analytical Jacobian dS/dz (Appendix A): each arc
    /// propagated from its start, then the continuity rows of the interior nodes
    /// ([`Self::continuity`], Eqs. 5.76-5.79), the terminal rows ([`Self::terminal`],
    /// Eq. 5.80) and the coasts' switching rows ([`Self::coast_switching`], Eq. 5.81).
    pub fn evaluate(
        &self,
        z: &DVector<f64>,
        want_jacobian: bool,
    ) -> Result<(DVector<f64>, Option<DMatrix<f64>>), KeplerError> {
        let n = self.arcs.len();
        let nz = self.n_unknowns();
        let mut s = DVector::zeros(nz);
        let mut jac = want_jacobian.then(|| DMatrix::zeros(nz, nz));
        let durs = self.durations(z);
        let free = self.free_arcs();
        for (k, &dur) in durs.iter().enumerate() {
            let (x, p) = self.arc_start(z, k);
            let end = if want_jacobian {
                self.propagate_arc(k, &x, &p, dur)?
            } else {
                self.arc_end_only(k, &x, &p, dur)?
            };
            let cols = ArcColumns {
                p: if k == 0 { 0 } else { Self::node_offset(k) + 6 },
                x: (k > 0).then(|| Self::node_offset(k)),
                duration: free
                    .iter()
                    .position(|&f| f == k)
                    .map(|j| self.duration_offset() + j),
            };
            if k + 1 < n {
                self.continuity(z, k, &end, &cols, &mut s, jac.as_mut());
            } else {
                self.terminal(z, k, dur, &end, &cols, &mut s, jac.as_mut());
            }
        }
        self.coast_switching(z, &mut s, jac.as_mut());
        Ok((s, jac))
    }

    /// The continuity rows of the node after arc k (Eqs. 5.76-5.79): p^- - p^+ (6) and
    /// x^- - x^+ (6), the arc's end minus the next arc's start, with their Jacobian rows
    /// (the arc's transition matrices, -I on the next node, the end's rates in the
    /// duration's column).
    fn continuity(
        &self,
        z: &DVector<f64>,
        k: usize,
        end: &ArcEnd,
        cols: &ArcColumns,
        s: &mut DVector<f64>,
        jac: Option<&mut DMatrix<f64>>,
    ) {
        let (xn, pn) = self.arc_start(z, k + 1);
        let row = 12 * k;
        s.rows_mut(row, 6).copy_from(&(end.p - pn));
        s.rows_mut(row + 6, 6).copy_from(&(end.x - xn));
        let Some(j) = jac else {
            return;
        };
        let o = Self::node_offset(k + 1);
        j.view_mut((row, cols.p), (6, 6)).copy_from(&end.dp_dp0);
        j.view_mut((row + 6, cols.p), (6, 6)).copy_from(&end.dx_dp0);
        if let Some(xc) = cols.x {
            j.view_mut((row + 6, xc), (6, 6)).copy_from(&end.dx_dx0);
        }
        for i in 0..6 {
            j[(row + i, o + 6 + i)] = -1.0;
            j[(row + 6 + i, o + i)] = -1.0;
        }
        if let Some(c) = cols.duration {
            j.view_mut((row, c), (6, 1)).copy_from(&end.dp_dt);
            j.view_mut((row + 6, c), (6, 1)).copy_from(&end.dx_dt);
        }
    }

    /// The terminal rows at the end of the last arc k (a burn of length `dur`): the
    /// transversality conditions of the target and H(tau_f) = 0 (Eq. 5.80), H with the
    /// burn's forcing (the p_V . f term of the Hamiltonian), and their Jacobian rows by the
    /// chain rule through the arc's transition matrices, the burn length (thrust
    /// acceleration and running cost at tau_f) and the target's multipliers.
    #[allow(clippy::too_many_arguments)]
    fn terminal(
        &self,
        z: &DVector<f64>,
        k: usize,
        dur: f64,
        end: &ArcEnd,
        cols: &ArcColumns,
        s: &mut DVector<f64>,
        jac: Option<&mut DMatrix<f64>>,
    ) {
        let Arc::Burn { thrust, .. } = &self.arcs[k] else {
            unreachable!("validated")
        };
        let term_row = 12 * (self.arcs.len() - 1);
        let (accel, daccel) = thrust.accel(dur);
        let (cost, dcost) = (thrust.throttle(dur), thrust.throttle_rate(dur));
        let nu = self.multipliers(z);
        let mut te = terminal::evaluate_any(
            &self.target,
            self.arcs[k].gravity().omega_at(dur),
            &end.x,
            &end.p,
            &nu,
            accel,
            cost,
        );
        let nt = te.s.len();
        let (f, df) = self.arcs[k].gravity().forcing_at(dur);
        let pv = costate::p_v(&end.p);
        te.s[nt - 1] += pv.dot(&f);
        for i in 0..3 {
            te.ds_dp[(nt - 1, 3 + i)] += f[i];
        }
        s.rows_mut(term_row, nt).copy_from(&te.s);
        let Some(j) = jac else {
            return;
        };
        let dx_dp0 = DMatrix::from_column_slice(6, 6, end.dx_dp0.as_slice());
        let dp_dp0 = DMatrix::from_column_slice(6, 6, end.dp_dp0.as_slice());
        let dp = &te.ds_dx * dx_dp0 + &te.ds_dp * dp_dp0;
        j.view_mut((term_row, cols.p), (nt, 6)).copy_from(&dp);
        if let Some(xc) = cols.x {
            let dx_dx0 = DMatrix::from_column_slice(6, 6, end.dx_dx0.as_slice());
            j.view_mut((term_row, xc), (nt, 6))
                .copy_from(&(&te.ds_dx * dx_dx0));
        }
        if let Some(c) = cols.duration {
            let dx_dt = DVector::from_column_slice(end.dx_dt.as_slice());
            let dp_dt = DVector::from_column_slice(end.dp_dt.as_slice());
            let mut dt = &te.ds_dx * dx_dt
                + &te.ds_dp * dp_dt
                + &te.ds_daccel * daccel
                + &te.ds_dcost * dcost;
            dt[nt - 1] += pv.dot(&df);
            j.view_mut((term_row, c), (nt, 1)).copy_from(&dt);
        }
        let nm = self.target.n_multipliers();
        if nm > 0 {
            j.view_mut((term_row, self.multiplier_offset()), (nt, nm))
                .copy_from(&te.ds_dnu);
        }
    }

    /// The switching rows: H_NT = 0 at the end of each coast (Eqs. 4.10, 5.81), on the
    /// next node's values, with the Schuler frequency and forcing of the burn that starts
    /// there (S = 0, Eq. 4.10), and their Jacobian rows.
    fn coast_switching(
        &self,
        z: &DVector<f64>,
        s: &mut DVector<f64>,
        mut jac: Option<&mut DMatrix<f64>>,
    ) {
        let n = self.arcs.len();
        let term_row = 12 * (n - 1);
        let coasts = (0..n).filter(|&k| matches!(self.arcs[k], Arc::Coast { .. }));
        for (row, k) in (term_row + self.target.n_rows()..).zip(coasts) {
            let (x, p) = self.arc_start(z, k + 1);
            let (r, v) = (x.fixed_rows::<3>(0), x.fixed_rows::<3>(3));
            let (pr, pv) = (costate::p_r(&p), costate::p_v(&p));
            let g = self.arcs[k + 1].gravity();
            let w2 = g.first().powi(2);
            let (f0, _) = g.forcing_at(0.0);
            s[row] = pr.dot(&v) - w2 * pv.dot(&r) + pv.dot(&f0);
            if let Some(j) = jac.as_deref_mut() {
                let o = Self::node_offset(k + 1);
                for i in 0..3 {
                    j[(row, o + i)] = -w2 * pv[i];
                    j[(row, o + 3 + i)] = pr[i];
                    j[(row, o + 6 + i)] = v[i];
                    j[(row, o + 9 + i)] = -w2 * r[i] + f0[i];
                }
            }
        }
    }

    /// Initialise z by single shooting: propagate every arc from (x0, p0) with the given
    /// durations, so that every continuity residual starts at zero.
    pub fn shoot(&self, p0: &Costate, durations: &[f64]) -> Result<DVector<f64>, KeplerError> {
        let mut z = DVector::zeros(self.n_unknowns());
        z.rows_mut(0, 6).copy_from(p0);
        let (mut x, mut p) = (self.x0, *p0);
        for (k, &dur) in durations.iter().enumerate().take(self.arcs.len()) {
            if k > 0 {
                let o = Self::node_offset(k);
                z.rows_mut(o, 6).copy_from(&x);
                z.rows_mut(o + 6, 6).copy_from(&p);
            }
            let end = self.propagate_arc(k, &x, &p, dur)?;
            (x, p) = (end.x, end.p);
        }
        for (j, &k) in self.free_arcs().iter().enumerate() {
            z[self.duration_offset() + j] = durations[k];
        }
        let nu = elements_target::least_squares_multipliers(&self.target.set, &x, &p);
        let o = self.multiplier_offset();
        for (j, v) in nu.iter().enumerate() {
            z[o + j] = *v;
        }
        Ok(z)
    }

    /// Largest allowed value of each free duration, in the order of `free_arcs`.
    pub fn duration_bounds(&self) -> Vec<(usize, f64)> {
        self.free_arcs()
            .into_iter()
            .map(|k| {
                let max = match self.arcs[k] {
                    Arc::Burn {
                        duration: Duration::Free { max },
                        ..
                    } => max,
                    _ => f64::INFINITY,
                };
                (
                    self.duration_offset()
                        + self.free_arcs().iter().position(|&f| f == k).unwrap_or(0),
                    max,
                )
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::TargetKind;

    /// 17 states every 0.05 on a circle of radius `a` (a reference trajectory).
    fn circle(a: f64) -> Vec<(nalgebra::Vector3<f64>, nalgebra::Vector3<f64>)> {
        (0..=16)
            .map(|i| {
                let t = 0.05 * i as f64;
                let r = nalgebra::Vector3::new(t.cos(), 0.2, t.sin()) * a;
                let v = nalgebra::Vector3::new(-t.sin(), 0.0, t.cos()) * a;
                (r, v)
            })
            .collect()
    }

    /// [`bcb`] with the inverse-square costate flow on every arc (the `along_path`
    /// costate), so that the Jacobian test covers its partials.
    fn bcb_with_flow(kind: TargetKind) -> Problem {
        use super::super::costate_flow::CostateFlow;
        let mut pb = bcb(kind);
        for (a, radius) in pb.arcs.iter_mut().zip([1.01, 1.02, 1.03]) {
            let g = a.gravity().clone();
            a.set_gravity(g.with_flow(CostateFlow::from_samples(0.05, &circle(radius))));
        }
        pb
    }

    /// Burn-coast-burn from the Sec. 6.2 start state (nondimensional), 32 unknowns.
    fn bcb(kind: TargetKind) -> Problem {
        let thrust2 = BurnThrust {
            force_kg: 156_693.0,
            flow_kg: 147_913.0,
            mass0_kg: 79_168.39,
            accel_max: Some(4.0034),
            min_throttle: 0.4,
        };
        let thrust3 = BurnThrust {
            force_kg: 11_752.0,
            flow_kg: 11_094.0,
            mass0_kg: 41_000.0,
            accel_max: Some(4.0034),
            min_throttle: 0.4,
        };
        Problem {
            x0: Vector6::new(0.16472, -0.86628, 0.49098, 0.20403, 0.07673, 0.16574),
            arcs: vec![
                Arc::Burn {
                    thrust: thrust2,
                    duration: Duration::Fixed(0.258),
                    gravity: ArcGravity::uniform(0.99),
                },
                Arc::Coast {
                    gravity: ArcGravity::uniform(0.97),
                },
                Arc::Burn {
                    thrust: thrust3,
                    duration: Duration::Free { max: 0.5 },
                    // Two sub-arcs and a forcing (a reference circle of radius 1.03), so
                    // the Jacobian test covers the p_V . f terms of H(tau_f) and of the
                    // coast switching condition.
                    gravity: ArcGravity::new(vec![0.0, 0.12], vec![0.96, 0.955]).with_forcing(
                        super::super::gravity::Forcing::from_samples(0.05, &circle(1.03)),
                    ),
                },
            ],
            target: TerminalTarget::new(
                kind,
                1.03,
                0.005,
                51.6f64.to_radians(),
                (-104f64).to_radians(),
            ),
            rule: Milne::new(4),
            coast_method: CoastMethod::Universal,
        }
    }

    #[test]
    fn jacobian_matches_central_differences_entry_by_entry() {
        use crate::vacuum::elements_target::ElementConstraint as C;
        let general = TerminalTarget::elements(
            1.03,
            0.01,
            0.9,
            Some(-1.8),
            vec![
                C::SemiMajorAxis(1.04),
                C::Eccentricity(0.01),
                C::Inclination(0.9),
                C::Raan(-1.8),
                C::ArgPerigee(0.5),
            ],
        );
        let cases = [TargetKind::Four, TargetKind::Five, TargetKind::Elements]
            .into_iter()
            .flat_map(|k| [(k, false), (k, true)]);
        for (kind, flow) in cases {
            let mut pb = if flow { bcb_with_flow(kind) } else { bcb(kind) };
            if kind == TargetKind::Elements {
                pb.target = general.clone();
            }
            assert_eq!(pb.n_unknowns(), 32 + pb.target.n_multipliers());
            let p0 = Costate::new(0.05, 0.02, -0.03, 0.9, 0.25, 0.4);
            let mut z = pb.shoot(&p0, &[0.258, 0.3, 0.2]).unwrap();
            // Move off the single-shooting manifold so every block of the Jacobian is exercised.
            for i in 0..z.len() {
                z[i] += 1e-3 * ((i * 7919) % 13) as f64 / 13.0;
            }
            let (_, jac) = pb.evaluate(&z, true).unwrap();
            let jac = jac.unwrap();
            let h = 1e-6;
            for j in 0..z.len() {
                let (mut zp, mut zm) = (z.clone(), z.clone());
                zp[j] += h;
                zm[j] -= h;
                let d = (pb.evaluate(&zp, false).unwrap().0 - pb.evaluate(&zm, false).unwrap().0)
                    / (2.0 * h);
                for i in 0..z.len() {
                    let err = (d[i] - jac[(i, j)]).abs();
                    assert!(
                        err < 1e-7 * (1.0 + d[i].abs()),
                        "{kind:?} dS{i}/dz{j}: fd {} analytic {}",
                        d[i],
                        jac[(i, j)]
                    );
                }
            }
        }
    }

    #[test]
    fn sequences_are_validated() {
        let mut pb = bcb(TargetKind::Four);
        pb.validate().unwrap();
        pb.arcs.swap(0, 2);
        assert!(pb.validate().is_err());
        pb.arcs = vec![Arc::Coast {
            gravity: ArcGravity::uniform(1.0),
        }];
        assert_eq!(pb.validate(), Err(SequenceError::LastNotFreeBurn));
    }
}
