//! Analytical costate in vacuum under linear gravity, Eq. 5.66 (with the scaling of
//! Appendix A, Eq. 8.3: lambda = [p_V; -p_r/omega]).
//!
//! The costate equations (4.7) are p_r' = omega^2 p_V, p_V' = -p_r, so
//! p_V(t) = cos(wt) p_V0 - sin(wt) p_r0 / w and p_r(t) = w sin(wt) p_V0 + cos(wt) p_r0,
//! with t measured from the start of the arc.

use nalgebra::{Matrix6, Vector3, Vector6};

/// Costate p = (p_r, p_V) as one 6-vector, position part first (Sec. 5.3.3 ordering).
pub type Costate = Vector6<f64>;

pub fn p_r(p: &Costate) -> Vector3<f64> {
    Vector3::new(p[0], p[1], p[2])
}

pub fn p_v(p: &Costate) -> Vector3<f64> {
    Vector3::new(p[3], p[4], p[5])
}

pub fn join(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a[0], a[1], a[2], b[0], b[1], b[2])
}

/// The 6x6 costate transition matrix over `t` (Eq. 5.66 written for (p_r, p_V)).
pub fn transition(omega: f64, t: f64) -> Matrix6<f64> {
    let (s, c) = (omega * t).sin_cos();
    let mut m = Matrix6::zeros();
    for i in 0..3 {
        m[(i, i)] = c; // p_r <- p_r0
        m[(i, i + 3)] = omega * s; // p_r <- p_V0
        m[(i + 3, i)] = -s / omega; // p_V <- p_r0
        m[(i + 3, i + 3)] = c; // p_V <- p_V0
    }
    m
}

/// Costate after `t`, Eq. 5.66.
pub fn propagate(omega: f64, p0: &Costate, t: f64) -> Costate {
    transition(omega, t) * p0
}

/// Time derivative of the costate, Eq. 4.7: (p_r', p_V') = (omega^2 p_V, -p_r).
pub fn rate(omega: f64, p: &Costate) -> Costate {
    join(&(omega * omega * p_v(p)), &(-p_r(p)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn satisfies_costate_equations() {
        // Central differences of Eq. 5.66 in time reproduce Eq. 4.7 (h = 1e-5, tol 1e-9).
        let w = 0.93;
        let p0 = Costate::new(0.3, -0.2, 0.1, 0.8, 0.4, -0.5);
        for &t in &[0.0, 0.1, 0.7, 2.0] {
            let h = 1e-5;
            let d = (propagate(w, &p0, t + h) - propagate(w, &p0, t - h)) / (2.0 * h);
            let r = rate(w, &propagate(w, &p0, t));
            assert!((d - r).norm() < 1e-9, "t={t}: {}", (d - r).norm());
        }
    }

    #[test]
    fn transition_composes() {
        let w = 1.1;
        let a = transition(w, 0.3) * transition(w, 0.4);
        assert!((a - transition(w, 0.7)).norm() < 1e-14);
    }
}
