//! Settings of the FPI method ([`super`]): the dissertation's (Sec. 5.2.5,
//! [`FpiOptions::dissertation`]) and the project's faster defaults ([`FpiOptions::default`]).
//!
//! Beyond the dissertation, each documented field by field below:
//! - the full-matrix nodal Theta = (I - G)^{-1} ([`Relaxation::FullMatrix`]) with G kept
//!   from sweep to sweep ([`ThetaUpdate::Reuse`]);
//! - inexact inner loops ([`FpiOptions::inner_forcing`]) and an inexact outer loop for
//!   solves nested in another iteration ([`FpiOptions::outer_reduction`]);
//! - Anderson mixing of the outer loop ([`FpiOptions::outer_anderson`]);
//! - the full-matrix fallback of a stalled nodal iteration ([`FpiOptions::newton_fallback`]);
//! - nodal starts from the guess in the first sweeps ([`FpiOptions::guess_start`]).
//!
//! Measured on the lift-off plans of Missions 3-5 at 185.2 km (junction of Sec. 5.1, FD
//! cold start profile): the dissertation's settings take about 2 x 10^7 right-hand sides
//! (heads-up Jacobians by central differences count 24 each) for Mission 3 with the
//! q-limit off, the defaults about 3 x 10^4.

use super::error::FpiError;
use crate::endo::nodal::ThetaUpdate;
use crate::endo::relax::Relaxation;

/// Largest nodal tolerance of the inexact inner loops ([`FpiOptions::inner_forcing`]).
/// The relative test of [`crate::endo::nodal`] at 1e-6 still leaves each node well inside the
/// O(h^2) discretisation error, and the outer loop tightens it as it converges.
pub const INEXACT_CAP: f64 = 1e-6;

/// Which loop is outer: F1 on the state profile {x}, F2 on the costate profile {p}
/// (Sec. 5.2.2). One definition, the mission file's.
pub use crate::mission::FpiAlgorithm as Algorithm;

/// Settings of the FPI method (tolerances in the nondimensional units of Sec. 3.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FpiOptions {
    /// Default F1 (F2 does not converge on the lift-off plans of Missions 3-5).
    pub algorithm: Algorithm,
    /// kappa of Eqs. 5.14 / 5.28: None, Constant or DirectProportion. Default
    /// DirectProportion { c: 0.9 } (Approach 1 for the outer loop, Sec. 5.2.5; c is the
    /// project's choice, the dissertation gives none). With `outer_anderson` > 0 kappa is
    /// the mixing parameter: theta for Constant, 1 otherwise (Eq. 5.36 is not applied: it
    /// lets kappa decay geometrically once the outer map contracts more slowly than c, and
    /// the iteration freezes; measured on ch6-m4 at residual 1.46e-7 for 120 iterations).
    pub outer: Relaxation,
    /// Depth m of the Anderson mixing of the outer loop ([`crate::numerics::anderson`], regularised by
    /// [`crate::numerics::anderson::FPI`]); 0 is the
    /// plain Eq. 5.14 / 5.28. Range [0, 50]. Default 10 (Missions 3-5 at 185.2 km, q-limit
    /// on and off: 13 % fewer right-hand sides than depth 6, as many as 12-15).
    pub outer_anderson: usize,
    /// Theta of the nodal iterations (Eqs. 5.11-5.12). Default FullMatrix (with
    /// `theta_update` Reuse: 20 times fewer right-hand sides than MatrixNorm on the
    /// lift-off plans); the dissertation's is MatrixNorm (Approach 3, Sec. 5.2.5 and
    /// Sec. 6.3.1).
    pub inner: Relaxation,
    /// eps_x of Eq. 5.13 (sum over nodes of Euclidean norms; for F2 the same sum on p);
    /// range (0, inf). Default 1e-10.
    pub outer_tol: f64,
    /// Inexact outer loop (not in the dissertation): stop also once the residual of
    /// Eq. 5.13 is at most outer_reduction times its value in the first outer iteration
    /// (for solves that are themselves one step of an outer iteration, such as the
    /// junction of Sec. 5.1, which asks for a tight solve at its end). Range [0, 1); 0
    /// (the default) stops at `outer_tol` only.
    pub outer_reduction: f64,
    /// Most outer iterations; range [1, 100000]. Default 200.
    pub max_outer: usize,
    /// Largest nodal fixed-point residual |g(z) - z|_inf at convergence; range (0, inf).
    /// Default 1e-13.
    pub inner_tol: f64,
    /// Inexact inner loops (not in the dissertation): in outer iteration j the nodal
    /// tolerance is max(inner_tol, min(inner_forcing r_{j-1} / N, [`INEXACT_CAP`])), r the
    /// outer residual of Eq. 5.13 (r_0 = outer_tol). The nodes need not be solved far
    /// below what the outer loop changes them by; the noise this leaves in the outer
    /// residual is at most about inner_forcing r_{j-1}. Range [0, 1); 0 gives the
    /// dissertation's fixed tolerance. Default 0.01 (0.001 and 0.1 cost 6-10 % more).
    pub inner_forcing: f64,
    /// Most iterations K per node; range [1, 100000]. Default 300 (Tables 6.6-6.8 show up
    /// to 173).
    pub max_inner: usize,
    /// From the second sweep of each kind on, start each node from its value in the
    /// previous sweep instead of from the neighbouring node. The first sweeps start from
    /// the neighbour (Eqs. 5.11-5.12) unless `guess_start`. Default true.
    pub warm_start: bool,
    /// Start the first sweeps too from the guess's nodal values instead of from the
    /// neighbouring node (not in the dissertation; for a guess that is the solution of a
    /// neighbouring problem, such as the previous junction iteration's, which
    /// [`crate::junction::fpi_options`] turns it on for). Needs `warm_start`. Default
    /// false.
    pub guess_start: bool,
    /// When the Jacobian rules (SpectralRadius, MatrixNorm, FullMatrix) take G. Default
    /// Reuse; the dissertation's is EveryIteration.
    pub theta_update: ThetaUpdate,
    /// Re-solve a node on which the `inner` iteration stalls or fails with the full-matrix
    /// Theta = (I - G)^{-1} (Newton on the nodal equation; see [`crate::endo::nodal`]). Scalar and
    /// diagonal Theta cannot contract when G has eigenvalues on both sides of 1, which the
    /// atmospheric model produces where p_V nearly parallels V_r. Default true; false gives
    /// the dissertation's nodal iterations alone.
    pub newton_fallback: bool,
}

impl Default for FpiOptions {
    /// The project's settings: the dissertation's with every acceleration of the module
    /// docs on (except `outer_reduction` and `guess_start`, which only a caller that nests
    /// FPI in another iteration can use).
    fn default() -> Self {
        Self {
            outer_anderson: 10,
            inner: Relaxation::FullMatrix,
            inner_forcing: 0.01,
            theta_update: ThetaUpdate::Reuse,
            newton_fallback: true,
            ..Self::dissertation()
        }
    }
}

impl FpiOptions {
    /// Sec. 5.2.5 and Sec. 6.3.1: Algorithm F1, MatrixNorm Theta recomputed at every nodal
    /// iteration, DirectProportion (c = 0.9) on the outer loop, fixed tolerances, no
    /// Anderson mixing, no full-matrix fallback, first sweeps from the neighbouring node.
    pub fn dissertation() -> Self {
        Self {
            algorithm: Algorithm::F1,
            outer: Relaxation::DirectProportion { c: 0.9 },
            outer_anderson: 0,
            inner: Relaxation::MatrixNorm,
            outer_tol: 1e-10,
            outer_reduction: 0.0,
            max_outer: 200,
            inner_tol: 1e-13,
            inner_forcing: 0.0,
            max_inner: 300,
            warm_start: true,
            guess_start: false,
            theta_update: ThetaUpdate::EveryIteration,
            newton_fallback: false,
        }
    }

    /// Check every field against its documented range.
    pub fn validate(&self) -> Result<(), FpiError> {
        let bad = |name, value, expected| {
            Err(FpiError::InvalidOption {
                name,
                value,
                expected,
            })
        };
        if self.outer.needs_jacobian() {
            return Err(FpiError::InnerOnlyRelaxation {
                relaxation: self.outer.name(),
            });
        }
        for (which, r) in [("outer", self.outer), ("inner", self.inner)] {
            if let Err((_, value, expected)) = r.check() {
                return bad(which, value, expected);
            }
        }
        if !(self.outer_tol > 0.0 && self.outer_tol.is_finite()) {
            return bad("outer_tol", self.outer_tol, "range (0, inf)");
        }
        if !(self.inner_tol > 0.0 && self.inner_tol.is_finite()) {
            return bad("inner_tol", self.inner_tol, "range (0, inf)");
        }
        if !(0.0..1.0).contains(&self.outer_reduction) {
            return bad("outer_reduction", self.outer_reduction, "range [0, 1)");
        }
        if !(0.0..1.0).contains(&self.inner_forcing) {
            return bad("inner_forcing", self.inner_forcing, "range [0, 1)");
        }
        if !(1..=100_000).contains(&self.max_outer) {
            return bad("max_outer", self.max_outer as f64, "range [1, 100000]");
        }
        if !(1..=100_000).contains(&self.max_inner) {
            return bad("max_inner", self.max_inner as f64, "range [1, 100000]");
        }
        if self.outer_anderson > 50 {
            return bad(
                "outer_anderson",
                self.outer_anderson as f64,
                "range [0, 50]",
            );
        }
        Ok(())
    }
}
