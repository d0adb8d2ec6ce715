//! The costate of the inverse-square problem along a reference trajectory (docs/model.md,
//! Sec. 10, "The costate along the path").
//!
//! With true gravity g(r) = -r/|r|^3 (mu = 1) the costate equations (Eq. 4.7 with the
//! gravity gradient in place of -omega^2 I) read
//!
//!   p_r' = -G(r) p_V,   p_V' = -p_r,   G(r) = (3 u u^T - I) / |r|^3,  u = r/|r|,
//!
//! linear in p with coefficients that depend on the trajectory. Along a known reference
//! trajectory r_ref(t) they are a linear time-varying system p' = A(t) p,
//! A = [[0, -G(r_ref)], [-I, 0]] (p = (p_r, p_V)), whose transition matrix Phi(t)
//! (Phi(0) = I, Phi' = A Phi) is computed once per reference by the classical Runge-Kutta
//! method and interpolated in time (cubic Hermite in (Phi, A Phi)). A is Hamiltonian
//! (A = J S with J = [[0, I], [-I, 0]], S = diag(I, -G) symmetric), so Phi is symplectic:
//! Phi^T J Phi = J; for a coast on a Kepler orbit Phi is the inverse transpose of the
//! state transition matrix (p . dx is constant along the flow). Both are tested below.

use nalgebra::{Matrix3, Matrix3x6, Matrix6, Vector3};

/// RK4 steps per interval of the reference samples; Phi is stored at every step's end.
const SAMPLES_PER_INTERVAL: usize = 2;

/// The costate transition matrix Phi(t) of the inverse-square field along a reference
/// trajectory, sampled every `h` of local time from `t0`.
#[derive(Debug, Clone, PartialEq)]
pub struct CostateFlow {
    h: f64,
    /// Local time of sample 0 (negative once the arc is seen from inside it).
    t0: f64,
    phi: Vec<Matrix6<f64>>,
    dphi: Vec<Matrix6<f64>>,
    /// The p_V rows of phi and dphi, stored apart so that the primer (the burns' hot
    /// loop) reads 18 contiguous numbers of each.
    phi_v: Vec<Matrix3x6<f64>>,
    dphi_v: Vec<Matrix3x6<f64>>,
    /// The reference states (r, V) the flow was taken along, one every
    /// `SAMPLES_PER_INTERVAL` steps of `h` from `t0` (to tell whether a trajectory still
    /// flies it, [`super::reference`]).
    reference: Vec<(Vector3<f64>, Vector3<f64>)>,
}

/// The gravity gradient G(r) = (3 u u^T - I)/|r|^3 (mu = 1), the Jacobian of -r/|r|^3.
pub fn gradient(r: &Vector3<f64>) -> Matrix3<f64> {
    let n = r.norm();
    let u = r / n;
    (3.0 * u * u.transpose() - Matrix3::identity()) / (n * n * n)
}

/// A(t) Phi for A = [[0, -G], [-I, 0]].
fn rate(g: &Matrix3<f64>, phi: &Matrix6<f64>) -> Matrix6<f64> {
    let mut d = Matrix6::zeros();
    let pv = phi.fixed_view::<3, 6>(3, 0);
    let pr = phi.fixed_view::<3, 6>(0, 0);
    d.fixed_view_mut::<3, 6>(0, 0).copy_from(&(-g * pv));
    d.fixed_view_mut::<3, 6>(3, 0).copy_from(&(-pr));
    d
}

/// Cubic Hermite position between two samples (r, V) at fraction s of the spacing h.
fn position(
    s: f64,
    h: f64,
    (r0, v0): &(Vector3<f64>, Vector3<f64>),
    (r1, v1): &(Vector3<f64>, Vector3<f64>),
) -> Vector3<f64> {
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * r0
        + (s3 - 2.0 * s2 + s) * h * v0
        + (-2.0 * s3 + 3.0 * s2) * r1
        + (s3 - s2) * h * v1
}

impl CostateFlow {
    /// From reference states (r, V) sampled every `h` from local time 0 (at least two):
    /// r_ref(t) is their cubic Hermite interpolant, Phi is integrated by RK4 with
    /// `SAMPLES_PER_INTERVAL` steps per interval and stored at every step's end.
    pub fn from_samples(h: f64, states: &[(Vector3<f64>, Vector3<f64>)]) -> Option<Self> {
        if states.len() < 2 || h <= 0.0 || !h.is_finite() {
            return None;
        }
        let n = states.len() - 1;
        let hs = h / SAMPLES_PER_INTERVAL as f64;
        let dt = hs;
        let grad = |i: usize, s: f64| gradient(&position(s, h, &states[i], &states[i + 1]));
        let mut phi = Matrix6::identity();
        let mut out = Self {
            h: hs,
            t0: 0.0,
            phi: Vec::with_capacity(n * SAMPLES_PER_INTERVAL + 1),
            dphi: Vec::with_capacity(n * SAMPLES_PER_INTERVAL + 1),
            phi_v: Vec::new(),
            dphi_v: Vec::new(),
            reference: states.to_vec(),
        };
        out.phi.push(phi);
        out.dphi.push(rate(&grad(0, 0.0), &phi));
        let m = SAMPLES_PER_INTERVAL;
        for i in 0..n {
            for j in 0..m {
                let s0 = j as f64 / m as f64;
                let (ga, gb, gc) = (
                    grad(i, s0),
                    grad(i, s0 + 0.5 / m as f64),
                    grad(i, s0 + 1.0 / m as f64),
                );
                let k1 = rate(&ga, &phi);
                let k2 = rate(&gb, &(phi + k1 * (0.5 * dt)));
                let k3 = rate(&gb, &(phi + k2 * (0.5 * dt)));
                let k4 = rate(&gc, &(phi + k3 * dt));
                phi += (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (dt / 6.0);
                out.phi.push(phi);
                out.dphi.push(rate(&gc, &phi));
            }
        }
        out.phi_v = out
            .phi
            .iter()
            .map(|m| m.fixed_view::<3, 6>(3, 0).into_owned())
            .collect();
        out.dphi_v = out
            .dphi
            .iter()
            .map(|m| m.fixed_view::<3, 6>(3, 0).into_owned())
            .collect();
        out.phi
            .iter()
            .all(|m| m.iter().all(|v| v.is_finite()))
            .then_some(out)
    }

    /// The sample interval holding t and the cubic Hermite weights there: (i, value
    /// weights of Phi_i, Phi'_i, Phi_i+1, Phi'_i+1, derivative weights of Phi_i - Phi_i+1,
    /// Phi'_i, Phi'_i+1). Past the ends the end cubics are extrapolated.
    fn weights(&self, t: f64) -> (usize, [f64; 4], [f64; 3]) {
        let n = self.phi.len() - 1;
        let x = (t - self.t0) / self.h;
        let i = (x.floor().max(0.0) as usize).min(n - 1);
        let s = x - i as f64;
        let h = self.h;
        let (s2, s3) = (s * s, s * s * s);
        (
            i,
            [
                2.0 * s3 - 3.0 * s2 + 1.0,
                (s3 - 2.0 * s2 + s) * h,
                -2.0 * s3 + 3.0 * s2,
                (s3 - s2) * h,
            ],
            [
                (6.0 * s2 - 6.0 * s) / h,
                3.0 * s2 - 4.0 * s + 1.0,
                3.0 * s2 - 2.0 * s,
            ],
        )
    }

    /// Phi(t) and Phi'(t) at local time t (cubic Hermite between samples; past the ends
    /// the end cubics are extrapolated).
    pub fn at(&self, t: f64) -> (Matrix6<f64>, Matrix6<f64>) {
        let (i, [a0, b0, a1, b1], [da0, db0, db1]) = self.weights(t);
        let (p0, d0, p1, d1) = (
            &self.phi[i],
            &self.dphi[i],
            &self.phi[i + 1],
            &self.dphi[i + 1],
        );
        let mut v = Matrix6::zeros();
        let mut dv = Matrix6::zeros();
        for k in 0..36 {
            v[k] = a0 * p0[k] + b0 * d0[k] + a1 * p1[k] + b1 * d1[k];
            dv[k] = da0 * (p0[k] - p1[k]) + db0 * d0[k] + db1 * d1[k];
        }
        (v, dv)
    }

    /// The p_V rows of Phi(t) and Phi'(t) (3x6 each): [`Self::at`] for the primer alone.
    pub fn primer_rows(&self, t: f64) -> (Matrix3x6<f64>, Matrix3x6<f64>) {
        let (i, [a0, b0, a1, b1], [da0, db0, db1]) = self.weights(t);
        let (p0, d0) = (&self.phi_v[i], &self.dphi_v[i]);
        let (p1, d1) = (&self.phi_v[i + 1], &self.dphi_v[i + 1]);
        let v = p0 * a0 + d0 * b0 + p1 * a1 + d1 * b1;
        let dv = (p0 - p1) * da0 + d0 * db0 + d1 * db1;
        (v, dv)
    }

    /// The reference states and their local times (t, r, V).
    pub fn reference(&self) -> impl Iterator<Item = (f64, &Vector3<f64>, &Vector3<f64>)> {
        let step = self.h * SAMPLES_PER_INTERVAL as f64;
        self.reference
            .iter()
            .enumerate()
            .map(move |(i, (r, v))| (self.t0 + i as f64 * step, r, v))
    }

    /// Whether the flow is seen from inside its arc (an arc re-planned after its start,
    /// [`Self::after`]): its reference starts before local time 0.
    pub fn seen_from_inside(&self) -> bool {
        self.t0 < 0.0
    }

    /// Largest distance, in position and in velocity, between `states` and the reference
    /// states at the same sample indices; None unless the flow is seen from its own start
    /// (t0 = 0) and has as many reference states.
    pub fn reference_distance(&self, states: &[(Vector3<f64>, Vector3<f64>)]) -> Option<f64> {
        if self.t0 != 0.0 || states.len() != self.reference.len() {
            return None;
        }
        Some(
            self.reference
                .iter()
                .zip(states)
                .map(|((r0, v0), (r, v))| (r - r0).norm().max((v - v0).norm()))
                .fold(0.0, f64::max),
        )
    }

    /// The same flow seen from local time `t0` on (local times shifted by -t0).
    pub fn after(&self, t0: f64) -> Self {
        Self {
            t0: self.t0 - t0,
            ..self.clone()
        }
    }

    /// Largest entry-wise difference of Phi at the reference sample times of two flows
    /// sampled alike (1 if they are not).
    pub fn distance(&self, other: &Self) -> f64 {
        if self.phi.len() != other.phi.len() || self.t0 != other.t0 {
            return 1.0;
        }
        self.phi
            .iter()
            .zip(&other.phi)
            .step_by(SAMPLES_PER_INTERVAL)
            .map(|(a, b)| (a - b).amax())
            .fold(0.0, f64::max)
    }
}

/// Phi(a)^-1 (NaN if Phi(a) is singular, which a symplectic matrix never is: the NaN
/// then fails the Newton solve instead of a panic).
pub fn inverse_at(flow: &CostateFlow, a: f64) -> Matrix6<f64> {
    flow.at(a)
        .0
        .try_inverse()
        .unwrap_or_else(|| Matrix6::from_element(f64::NAN))
}

/// Phi(b) Phi(a)^-1 and Phi'(b) Phi(a)^-1: the costate transition from local time a to b
/// and its rate in b.
pub fn between(flow: &CostateFlow, a: f64, b: f64) -> (Matrix6<f64>, Matrix6<f64>) {
    let inv = inverse_at(flow, a);
    let (pb, db) = flow.at(b);
    (pb * inv, db * inv)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::kepler;

    type Samples = Vec<(Vector3<f64>, Vector3<f64>)>;

    /// Reference samples of a Kepler orbit (mu = 1), 17 states over `span`.
    fn kepler_samples(span: f64) -> (f64, Samples) {
        let r0 = Vector3::new(1.02, 0.1, 0.05);
        let v0 = Vector3::new(-0.05, 0.95, 0.2);
        let h = span / 16.0;
        let s = (0..=16)
            .map(|i| {
                let k = kepler::propagate_universal(&r0, &v0, h * i as f64, 1.0).unwrap();
                (k.r, k.v)
            })
            .collect();
        (h, s)
    }

    fn j() -> Matrix6<f64> {
        let mut j = Matrix6::zeros();
        for i in 0..3 {
            j[(i, i + 3)] = 1.0;
            j[(i + 3, i)] = -1.0;
        }
        j
    }

    #[test]
    fn gradient_matches_central_differences() {
        let r = Vector3::new(0.9, -0.4, 0.3);
        let g = |r: &Vector3<f64>| -r / r.norm().powi(3);
        let h = 1e-6;
        let gg = gradient(&r);
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = h;
            let d = (g(&(r + e)) - g(&(r - e))) / (2.0 * h);
            assert!((d - gg.column(k)).norm() < 1e-9, "column {k}");
        }
    }

    #[test]
    fn rate_is_the_time_derivative_and_the_costate_equations_hold() {
        let (h, s) = kepler_samples(0.8);
        let f = CostateFlow::from_samples(h, &s).unwrap();
        for &t in &[0.0, 0.13, 0.4, 0.777] {
            let (p, d) = f.at(t);
            // The interpolant's derivative (central differences, h = 1e-6).
            let e = 1e-6;
            let fd = (f.at(t + e).0 - f.at(t - e).0) / (2.0 * e);
            assert!((fd - d).amax() < 1e-7, "t {t}: {}", (fd - d).amax());
            // Phi' = A(t) Phi with the gradient of the reference orbit, to the error of the
            // interpolant's derivative (O(h^3) for cubic Hermite; measured 2e-7 at most).
            let k = kepler::propagate_universal(&s[0].0, &s[0].1, t, 1.0).unwrap();
            let a = rate(&gradient(&k.r), &p);
            assert!((a - d).amax() < 2e-6, "t {t}: {}", (a - d).amax());
        }
        assert_eq!(f.at(0.0).0, Matrix6::identity());
        let (v, dv) = f.primer_rows(0.37);
        let (p, d) = f.at(0.37);
        assert_eq!(v, p.fixed_view::<3, 6>(3, 0).into_owned());
        assert_eq!(dv, d.fixed_view::<3, 6>(3, 0).into_owned());
    }

    #[test]
    fn coast_flow_is_the_adjoint_of_the_kepler_transition_and_symplectic() {
        let (h, s) = kepler_samples(0.6);
        let f = CostateFlow::from_samples(h, &s).unwrap();
        for &t in &[0.2, 0.45, 0.6] {
            let (_, stm) = kepler::propagate_with_partials(&s[0].0, &s[0].1, t, 1.0).unwrap();
            // p(t) . dx(t) = p(0) . dx(0): Phi^T STM = I (in the (p_r, p_V), (r, V) order).
            let (p, _) = f.at(t);
            assert!((p.transpose() * stm - Matrix6::identity()).amax() < 1e-8);
            assert!((p.transpose() * j() * p - j()).amax() < 1e-8);
        }
    }

    #[test]
    fn between_chains_and_after_shifts() {
        let (h, s) = kepler_samples(0.5);
        let f = CostateFlow::from_samples(h, &s).unwrap();
        let (ab, _) = between(&f, 0.1, 0.3);
        let (bc, _) = between(&f, 0.3, 0.45);
        let (ac, _) = between(&f, 0.1, 0.45);
        assert!((bc * ab - ac).amax() < 1e-12);
        let g = f.after(0.1);
        let (x, _) = between(&g, 0.0, 0.35);
        assert!((x - ac).amax() < 1e-12);
    }
}
