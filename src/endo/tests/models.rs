//! Test problems with known solutions for the atmospheric solvers.
//!
//! - [`Linear`]: six decoupled 2x2 linear systems x_j' = a x_j + b p_j,
//!   p_j' = c x_j + d p_j; the BVP has a closed-form solution through exp(Mt).
//! - [`Burn`]: the vacuum optimal burn under linear gravity (Sec. 4.1), f1 = (V, -w^2 r +
//!   A_T(tau) 1_pV), f2 = (w^2 p_V, -p_r), A_T = F/(m0 - q tau); the costate is analytic
//!   and the state comes from a fine RK4.

use crate::endo::bvp::{join, split, Boundary, Half, Jac, Rhs, Y};
use nalgebra::{Matrix3, Vector3};

/// Coefficients (a, b, c, d) of each of the six 2x2 systems.
#[derive(Debug, Clone)]
pub struct Linear {
    pub coef: [[f64; 4]; 6],
}

impl Linear {
    /// Mildly coupled, non-stiff: a in [-2, 0.5], b c != 0.
    pub fn mild() -> Self {
        Self {
            coef: [
                [-0.5, 0.3, 0.2, 0.4],
                [-1.0, 0.5, -0.3, 0.1],
                [0.5, -0.4, 0.3, -0.2],
                [-2.0, 0.2, 0.6, 0.5],
                [0.1, 1.0, 0.4, -0.1],
                [-0.3, -0.6, -0.5, 0.2],
            ],
        }
    }

    /// As [`Linear::mild`] but with one fast state mode a = -50: the state fixed points of
    /// Eq. 5.12 diverge without relaxation when (h/2) 50 > 1.
    pub fn stiff() -> Self {
        let mut m = Self::mild();
        m.coef[3][0] = -50.0;
        m
    }

    /// As [`Linear::mild`] but with one fast costate mode d = 100: the costate fixed points
    /// of Eq. 5.11 have |G| = (h/2) 100, above 1 for h > 0.02. (Its closed form suffers
    /// cancellation; it serves for iteration counts only.)
    pub fn stiff_costate() -> Self {
        let mut m = Self::mild();
        m.coef[3][3] = 100.0;
        m
    }

    /// exp(M t) of system j (2x2, closed form; s^2 > 0 is checked).
    fn expm(&self, j: usize, t: f64) -> [[f64; 2]; 2] {
        let [a, b, c, d] = self.coef[j];
        let m = 0.5 * (a + d);
        let s2 = 0.25 * (a - d) * (a - d) + b * c;
        assert!(s2 > 0.0, "system {j}: s^2 = {s2}");
        let s = s2.sqrt();
        let (ch, sh) = ((s * t).cosh(), (s * t).sinh() / s);
        let e = (m * t).exp();
        [
            [e * (ch + sh * (a - m)), e * sh * b],
            [e * sh * c, e * (ch + sh * (d - m))],
        ]
    }

    /// The exact y(tau) of the BVP x(0) = bc.x0, p(tau1) = bc.p1.
    pub fn exact(&self, bc: &Boundary, tau: f64) -> Y {
        let (mut x, mut p) = (Half::zeros(), Half::zeros());
        for j in 0..6 {
            let f1 = self.expm(j, bc.tau1);
            let p0 = (bc.p1[j] - f1[1][0] * bc.x0[j]) / f1[1][1];
            let f = self.expm(j, tau);
            x[j] = f[0][0] * bc.x0[j] + f[0][1] * p0;
            p[j] = f[1][0] * bc.x0[j] + f[1][1] * p0;
        }
        join(&x, &p)
    }
}

impl Rhs for Linear {
    type Memo = ();
    fn rhs(&self, _tau: f64, y: &Y) -> Y {
        let (x, p) = split(y);
        let mut f = Y::zeros();
        for (j, [a, b, c, d]) in self.coef.iter().enumerate() {
            f[j] = a * x[j] + b * p[j];
            f[6 + j] = c * x[j] + d * p[j];
        }
        f
    }
    fn jacobian(&self, _tau: f64, _y: &Y) -> Jac {
        let mut m = Jac::zeros();
        for (j, [a, b, c, d]) in self.coef.iter().enumerate() {
            m[(j, j)] = *a;
            m[(j, 6 + j)] = *b;
            m[(6 + j, j)] = *c;
            m[(6 + j, 6 + j)] = *d;
        }
        m
    }
}

/// The linear-gravity vacuum burn.
#[derive(Debug, Clone)]
pub struct Burn {
    /// Gravity frequency w (Eq. 4.2).
    pub w: f64,
    /// F / m0 and q / m0 (per unit time).
    pub thrust_per_mass: f64,
    pub flow_per_mass: f64,
    pub r0: Vector3<f64>,
    pub v0: Vector3<f64>,
    pub pr0: Vector3<f64>,
    pub pv0: Vector3<f64>,
}

impl Burn {
    pub fn standard() -> Self {
        Self {
            w: 0.98,
            thrust_per_mass: 2.0,
            flow_per_mass: 0.5,
            r0: Vector3::new(1.0, 0.0, 0.0),
            v0: Vector3::new(0.05, 1.0, 0.1),
            pr0: Vector3::new(0.4, -0.2, 0.05),
            pv0: Vector3::new(0.3, 1.0, 0.2),
        }
    }

    fn thrust_acc(&self, tau: f64) -> f64 {
        self.thrust_per_mass / (1.0 - self.flow_per_mass * tau)
    }

    /// The analytic costate (p_r, p_V) at tau.
    pub fn costate(&self, tau: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (s, c) = (self.w * tau).sin_cos();
        let pv = self.pv0 * c - self.pr0 * (s / self.w);
        let pr = self.pv0 * (self.w * s) + self.pr0 * c;
        (pr, pv)
    }

    /// Boundary data on [0, tau1] with `n` intervals: x0 and p1 = p(tau1).
    pub fn boundary(&self, tau1: f64, n: usize) -> Boundary {
        let (pr, pv) = self.costate(tau1);
        Boundary::new(
            0.0,
            tau1,
            n,
            stack(&self.r0, &self.v0),
            stack(&pr, &pv),
            &[],
        )
    }

    /// The exact y at the N + 1 nodes of `bc`: analytic p, x by RK4 with `steps` steps per
    /// interval (error O((h/steps)^4), below 1e-15 for the grids used).
    pub fn exact_nodes(&self, bc: &Boundary, steps: usize) -> Vec<Y> {
        let dt = bc.h() / steps as f64;
        let f = |tau: f64, x: &Half| {
            let (_, pv) = self.costate(tau);
            let r = x.fixed_rows::<3>(0);
            let v = x.fixed_rows::<3>(3);
            let a = -r * (self.w * self.w) + pv.normalize() * self.thrust_acc(tau);
            stack(&v.into_owned(), &a)
        };
        let mut x = bc.x0;
        let mut out = Vec::with_capacity(bc.n + 1);
        for i in 0..=bc.n {
            let tau = i as f64 * bc.h();
            let (pr, pv) = self.costate(tau);
            out.push(join(&x, &stack(&pr, &pv)));
            for s in 0..steps {
                let t = tau + s as f64 * dt;
                let k1 = f(t, &x);
                let k2 = f(t + dt / 2.0, &(x + k1 * (dt / 2.0)));
                let k3 = f(t + dt / 2.0, &(x + k2 * (dt / 2.0)));
                let k4 = f(t + dt, &(x + k3 * dt));
                x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
            }
        }
        out
    }
}

fn stack(a: &Vector3<f64>, b: &Vector3<f64>) -> Half {
    Half::from_iterator(a.iter().chain(b.iter()).copied())
}

impl Rhs for Burn {
    type Memo = ();
    fn rhs(&self, tau: f64, y: &Y) -> Y {
        let w2 = self.w * self.w;
        let mut f = Y::zeros();
        let pv: Vector3<f64> = y.fixed_rows::<3>(9).into_owned();
        let acc = pv.normalize() * self.thrust_acc(tau) - y.fixed_rows::<3>(0) * w2;
        f.fixed_rows_mut::<3>(0).copy_from(&y.fixed_rows::<3>(3));
        f.fixed_rows_mut::<3>(3).copy_from(&acc);
        f.fixed_rows_mut::<3>(6).copy_from(&(pv * w2));
        f.fixed_rows_mut::<3>(9).copy_from(&(-y.fixed_rows::<3>(6)));
        f
    }
    fn jacobian(&self, tau: f64, y: &Y) -> Jac {
        let w2 = self.w * self.w;
        let pv: Vector3<f64> = y.fixed_rows::<3>(9).into_owned();
        let (norm, u) = (pv.norm(), pv.normalize());
        let i3 = Matrix3::identity();
        let mut j = Jac::zeros();
        j.fixed_view_mut::<3, 3>(0, 3).copy_from(&i3);
        j.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-i3 * w2));
        let du = (i3 - u * u.transpose()) * (self.thrust_acc(tau) / norm);
        j.fixed_view_mut::<3, 3>(3, 9).copy_from(&du);
        j.fixed_view_mut::<3, 3>(6, 9).copy_from(&(i3 * w2));
        j.fixed_view_mut::<3, 3>(9, 6).copy_from(&(-i3));
        j
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences with step 1e-6 (truncation ~1e-12 |f'''|, round-off ~1e-10):
    /// agreement to 1e-8.
    fn check_jacobian(r: &impl Rhs, tau: f64, y: &Y) {
        let j = r.jacobian(tau, y);
        for k in 0..12 {
            let (mut a, mut b) = (*y, *y);
            a[k] += 1e-6;
            b[k] -= 1e-6;
            let col = (r.rhs(tau, &a) - r.rhs(tau, &b)) / 2e-6;
            for i in 0..12 {
                assert!(
                    (col[i] - j[(i, k)]).abs() < 1e-8,
                    "({i},{k}): {} vs {}",
                    col[i],
                    j[(i, k)]
                );
            }
        }
    }

    #[test]
    fn analytic_jacobians_match_central_differences() {
        let y = Y::from_fn(|i, _| 0.3 + 0.1 * i as f64 - 0.02 * (i * i) as f64);
        check_jacobian(&Burn::standard(), 0.13, &y);
        check_jacobian(&Linear::stiff(), 0.0, &y);
    }

    /// The closed forms satisfy their ODEs (central differences, step 1e-5, tolerance 1e-7)
    /// and boundary conditions.
    #[test]
    fn reference_solutions_solve_their_problems() {
        let lin = Linear::mild();
        let bc = Boundary::new(
            0.0,
            1.0,
            1,
            Half::from([1.0, -0.5, 0.2, 0.8, -1.0, 0.3]),
            Half::from([0.1, 0.4, -0.3, 0.2, 0.5, -0.6]),
            &[],
        );
        let t = 0.37;
        let dy = (lin.exact(&bc, t + 1e-5) - lin.exact(&bc, t - 1e-5)) / 2e-5;
        assert!((dy - lin.rhs(t, &lin.exact(&bc, t))).amax() < 1e-7);
        let (x0, _) = split(&lin.exact(&bc, 0.0));
        let (_, p1) = split(&lin.exact(&bc, 1.0));
        assert!((x0 - bc.x0).amax() < 1e-14 && (p1 - bc.p1).amax() < 1e-13);

        let burn = Burn::standard();
        let (pr_a, pv_a) = burn.costate(t + 1e-5);
        let (pr_b, pv_b) = burn.costate(t - 1e-5);
        let (pr, pv) = burn.costate(t);
        assert!(((pr_a - pr_b) / 2e-5 - pv * burn.w * burn.w).amax() < 1e-7);
        assert!(((pv_a - pv_b) / 2e-5 + pr).amax() < 1e-7);
        // RK4 at 50 and 100 steps per interval agree to 1e-13.
        let bc = burn.boundary(0.2, 20);
        let (a, b) = (burn.exact_nodes(&bc, 50), burn.exact_nodes(&bc, 100));
        let d = a
            .iter()
            .zip(&b)
            .map(|(u, v)| (u - v).amax())
            .fold(0.0, f64::max);
        assert!(d < 1e-13, "{d}");
    }
}
