//! Re-defining a fixed-point iteration z = f(z) as z^{j+1} = Theta f(z^j) + (I - Theta) z^j
//! (Eqs. 5.33-5.34, 5.52) to make it contract: the three approaches of Sec. 5.2.4.
//!
//! - Approach 1, direct proportion (Eq. 5.36): scalar theta from the last two iterates.
//! - Approach 2, spectral radius (Eqs. 5.41-5.50): scalar theta from the eigenvalues of
//!   G = df/dz.
//! - Approach 3, matrix norm (Eqs. 5.62-5.65): diagonal Theta from the rows of G.
//!
//! Beyond the dissertation, [`Relaxation::FullMatrix`]: the full Theta = (I - G)^{-1},
//! which makes M of Eq. 5.57 vanish (Newton's method on z - g(z) = 0).

use nalgebra::{SMatrix, SVector};

/// Convergence threshold of nalgebra's real Schur iteration for the eigenvalues of G
/// (relative to the matrix norm; 1e-14 is a few ulps above rounding for a 6x6 G of order 1).
const SCHUR_EPS: f64 = 1e-14;
/// Iteration cap of that Schur decomposition (a 6x6 matrix needs a few dozen sweeps; no
/// cap at all would hang on a pathological G).
const SCHUR_MAX_ITERATIONS: usize = 500;

/// A 6x6 Jacobian G of a nodal map (Eq. 5.15).
pub type Mat6 = SMatrix<f64, 6, 6>;

/// How theta of Eq. 5.33 is chosen at each update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Relaxation {
    /// theta = 1: the original fixed-point iteration (Eqs. 5.31-5.32).
    None,
    /// A fixed theta != 0 (kappa of Eq. 5.14 / 5.28 as a constant, epsilon of Eq. 5.27).
    Constant { theta: f64 },
    /// Approach 1 (Eq. 5.36) with contraction factor c in (0, 1): theta = 1 in the first two
    /// updates (Eq. 5.36 needs z^{j-1}; Sec. 5.2.5), then the largest theta in (0, 1] with
    /// |theta| |f(z^j) - z^j| <= c |z^j - z^{j-1}|. It stalls when f contracts more slowly
    /// than c, which Sec. 5.2.4 warns of.
    DirectProportion { c: f64 },
    /// Approach 2 (Eqs. 5.41-5.50): theta at the midpoint of the intersection of the
    /// intervals of Eqs. 5.49-5.50 over the eigenvalues of G. When the intersection is
    /// empty (some b_k = 0, or b_k of both signs) or the eigenvalues cannot be computed,
    /// theta = 1 for that update and the fallback is counted. Needs G: inner loops only.
    SpectralRadius,
    /// Approach 3 (Eqs. 5.62-5.65): theta_k at the middle of its interval of Eq. 5.64 /
    /// 5.65, theta_k = 1 / (d_k + sign(d_k) s_k) with d_k = 1 - g_kk and
    /// s_k = sum_{j != k} |g_kj|. When Eq. 5.63 fails for row k (|d_k| <= s_k, no theta_k
    /// satisfies Eq. 5.62) the same formula is kept (theta_k = 1 if d_k = 0) and the row is
    /// counted as a fallback. Needs G: inner loops only.
    MatrixNorm,
    /// Not in the dissertation: the full matrix Theta = (I - G)^{-1} of Eq. 5.52, so that
    /// M = I - Theta + Theta G of Eq. 5.57 is zero at the point where G was taken: Newton's
    /// method on z - g(z) = 0 (with G kept over several iterations, the chord method). It
    /// contracts where scalar and diagonal rules cannot (eigenvalues of G on both sides
    /// of 1). When I - G is singular the step is the plain one (theta = 1) and a fallback is
    /// counted. Needs G: inner loops only.
    FullMatrix,
}

impl Relaxation {
    /// Whether the rule needs the Jacobian G of the map.
    pub fn needs_jacobian(&self) -> bool {
        matches!(
            self,
            Relaxation::SpectralRadius | Relaxation::MatrixNorm | Relaxation::FullMatrix
        )
    }

    /// Check the parameter: Constant theta finite and != 0, DirectProportion c in (0, 1).
    /// On failure: (parameter name, value, expected range).
    pub fn check(&self) -> Result<(), (&'static str, f64, &'static str)> {
        match *self {
            Relaxation::Constant { theta } if !(theta.is_finite() && theta != 0.0) => {
                Err(("theta", theta, "finite and != 0"))
            }
            Relaxation::DirectProportion { c } if !(c > 0.0 && c < 1.0) => {
                Err(("c", c, "range (0, 1)"))
            }
            _ => Ok(()),
        }
    }

    /// A short name for messages and tables.
    pub fn name(&self) -> &'static str {
        match self {
            Relaxation::None => "none",
            Relaxation::Constant { .. } => "constant",
            Relaxation::DirectProportion { .. } => "direct-proportion",
            Relaxation::SpectralRadius => "spectral-radius",
            Relaxation::MatrixNorm => "matrix-norm",
            Relaxation::FullMatrix => "full-matrix",
        }
    }
}

/// Eq. 5.36 with the rule of [`Relaxation::DirectProportion`]: `update` counts the updates
/// made so far (0 for the first), `last_step` = |z^j - z^{j-1}|, `residual` = |f(z^j) - z^j|.
pub fn direct_proportion_theta(c: f64, update: usize, last_step: f64, residual: f64) -> f64 {
    if update < 2 || residual == 0.0 {
        return 1.0;
    }
    (c * last_step / residual).min(1.0)
}

/// Eqs. 5.44-5.50: the midpoint of the admissible theta interval for the eigenvalues of
/// `g`, or None when the intersection is empty or the eigenvalues cannot be computed.
pub fn spectral_radius_theta(g: &Mat6) -> Option<f64> {
    if !g.iter().all(|v| v.is_finite()) {
        return None;
    }
    let eig = g
        .try_schur(SCHUR_EPS, SCHUR_MAX_ITERATIONS)?
        .complex_eigenvalues();
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for l in eig.iter() {
        // a_k = lambda_k - 1 = b_k + j c_k (Eq. 5.46).
        let (b, c) = (l.re - 1.0, l.im);
        let bound = -2.0 * b / (b * b + c * c);
        if b < 0.0 {
            hi = hi.min(bound); // Eq. 5.50: 0 < theta < bound
            lo = lo.max(0.0);
        } else if b > 0.0 {
            lo = lo.max(bound); // Eq. 5.49: bound < theta < 0
            hi = hi.min(0.0);
        } else {
            return None; // Eq. 5.48: no theta
        }
    }
    (lo < hi && lo.is_finite() && hi.is_finite()).then_some(0.5 * (lo + hi))
}

/// Eqs. 5.62-5.65: the diagonal of Theta by the rule of [`Relaxation::MatrixNorm`] and the
/// number of rows where Eq. 5.63 fails.
pub fn matrix_norm_theta<const D: usize>(g: &SMatrix<f64, D, D>) -> (SVector<f64, D>, usize) {
    let mut theta = SVector::<f64, D>::repeat(1.0);
    let mut failed = 0;
    for k in 0..D {
        let d = 1.0 - g[(k, k)];
        let s: f64 = (0..D).filter(|&j| j != k).map(|j| g[(k, j)].abs()).sum();
        if d.abs() <= s || !d.is_finite() || !s.is_finite() {
            failed += 1;
        }
        if d > 0.0 {
            theta[k] = 1.0 / (d + s); // Eq. 5.64: 0 < theta_k < 2 / (d + s)
        } else if d < 0.0 {
            theta[k] = 1.0 / (d - s); // Eq. 5.65: 2 / (d - s) < theta_k < 0
        }
        if !theta[k].is_finite() {
            theta[k] = 1.0;
        }
    }
    (theta, failed)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spectral radius of I - Theta + Theta G (Eqs. 5.38, 5.57).
    fn rho(g: &Mat6, theta: &SVector<f64, 6>) -> f64 {
        let m = Mat6::identity() - Mat6::from_diagonal(theta) + Mat6::from_diagonal(theta) * g;
        m.complex_eigenvalues()
            .iter()
            .map(|l| l.norm())
            .fold(0.0, f64::max)
    }

    fn stiff() -> Mat6 {
        // A diagonally dominant G with |g_kk| > 1: the original iteration diverges.
        let mut g =
            Mat6::from_diagonal(&SVector::<f64, 6>::from([-3.0, -2.0, -1.5, 2.5, 0.2, -0.7]));
        g[(0, 1)] = 0.4;
        g[(3, 2)] = -0.3;
        g[(4, 5)] = 0.1;
        g
    }

    #[test]
    fn matrix_norm_makes_a_divergent_map_contract() {
        let g = stiff();
        assert!(rho(&g, &SVector::repeat(1.0)) > 1.0);
        let (theta, failed) = matrix_norm_theta(&g);
        assert_eq!(failed, 0);
        assert!(theta[3] < 0.0, "g_33 > 1 needs theta < 0 (Eq. 5.65)");
        // Eq. 5.62: every row of M has 1-norm < 1, hence |M|_inf < 1.
        let m = Mat6::identity() - Mat6::from_diagonal(&theta) + Mat6::from_diagonal(&theta) * g;
        for k in 0..6 {
            let row: f64 = m.row(k).iter().map(|v| v.abs()).sum();
            assert!(row < 1.0, "row {k}: {row}");
        }
    }

    #[test]
    fn matrix_norm_counts_rows_violating_5_63() {
        let mut g = Mat6::zeros();
        g[(2, 2)] = 1.0; // d = 0
        g[(4, 4)] = 0.5;
        g[(4, 0)] = 0.7; // |d| = 0.5 <= 0.7
        let (theta, failed) = matrix_norm_theta(&g);
        assert_eq!(failed, 2);
        assert_eq!(theta[2], 1.0);
        assert!((theta[4] - 1.0 / 1.2).abs() < 1e-15);
        assert_eq!(theta[0], 1.0);
    }

    #[test]
    fn spectral_radius_theta_lies_in_the_admissible_interval() {
        // Eigenvalues of a G with all b_k < 0: theta > 0 and rho(M) < 1.
        let mut g = stiff();
        g[(3, 3)] = -2.5;
        let th = spectral_radius_theta(&g).unwrap();
        assert!(th > 0.0);
        assert!(rho(&g, &SVector::repeat(th)) < 1.0);
        // A rotation block: eigenvalues 1 +- 0.5j, b = 0: no theta (Eq. 5.48).
        let mut r = Mat6::identity() * 0.1;
        r[(0, 0)] = 1.0;
        r[(1, 1)] = 1.0;
        r[(0, 1)] = 0.5;
        r[(1, 0)] = -0.5;
        assert_eq!(spectral_radius_theta(&r), None);
        // Mixed signs of b_k: empty intersection.
        let mixed = Mat6::from_diagonal(&SVector::<f64, 6>::from([3.0, 0.0, 0.0, 0.0, 0.0, 0.0]));
        assert_eq!(spectral_radius_theta(&mixed), None);
        // All b_k > 0: theta < 0 and contraction.
        let up = Mat6::identity() * 3.0 + Mat6::from_fn(|i, j| if j == i + 1 { 0.2 } else { 0.0 });
        let th = spectral_radius_theta(&up).unwrap();
        assert!(th < 0.0 && rho(&up, &SVector::repeat(th)) < 1.0, "{th}");
        // Near G = 0 the midpoint is theta ~ 1: the original iteration.
        let th0 = spectral_radius_theta(&(Mat6::identity() * 1e-9)).unwrap();
        assert!((th0 - 1.0).abs() < 1e-8);
    }

    #[test]
    fn direct_proportion_rule() {
        assert_eq!(direct_proportion_theta(0.9, 0, 1.0, 5.0), 1.0);
        assert_eq!(direct_proportion_theta(0.9, 1, 1.0, 5.0), 1.0);
        assert!((direct_proportion_theta(0.9, 2, 1.0, 5.0) - 0.18).abs() < 1e-15);
        assert_eq!(direct_proportion_theta(0.9, 2, 1.0, 0.1), 1.0);
    }

    #[test]
    fn parameters_are_checked() {
        assert!(Relaxation::DirectProportion { c: 1.0 }.check().is_err());
        assert!(Relaxation::DirectProportion { c: 0.5 }.check().is_ok());
        assert!(Relaxation::Constant { theta: 0.0 }.check().is_err());
        assert!(Relaxation::MatrixNorm.check().is_ok());
    }
}
