//! The optimal body axis (Eqs. 3.28-3.33): the 1_b that maximises the Hamiltonian at a given
//! state and costate.
//!
//! The optimal 1_b lies in the plane of p_V and V_r (Sec. 3.4.3, Ref. \[7\]). With
//! 1_Vr = V_r/|V_r|, Phi = angle(p_V, V_r) in [0, pi] (Eq. 3.29) and w the unit part of p_V
//! normal to V_r, a body axis in that plane at angle beta from V_r towards p_V is
//! 1_b(beta) = cos(beta) 1_Vr + sin(beta) w, which is Eq. 3.32
//! (sin(beta)/sin(Phi) 1_pV + sin(Phi - beta)/sin(Phi) 1_Vr) without the division by sin(Phi).
//!
//! Two conventions for alpha and 1_n ([`crate::model::frames`], "aero"):
//!
//! - Heads-up (default): the scan below over beta (comparing H itself, sampled every
//!   <= `GRID_STEP_RAD`) only seeds the search; each interior local maximum of the samples
//!   is refined to the local maximum of H over the whole sphere of 1_b
//!   (module `heads_up`), since 1_n is tied to Y_G and the maximiser leaves the plane of
//!   p_V and V_r when that plane is tilted against the launch plane. In launch-plane flight
//!   both conventions coincide.
//! - Zero sideslip (Eqs. 3.11-3.16 as written): the rest of these docs.
//!
//! Sign of alpha (docs/model.md): alpha has the sign of 1_b.u, u = unit(Y_G x 1_Vr), and
//! 1_b.u = sin(beta) (w.u), so alpha = s beta with s = sign(w.u) (+1 when w.u = 0). The
//! normal is then 1_n = s (-sin(beta) 1_Vr + cos(beta) w), so with P = |p_V|
//! p_V.1_b = P cos(Phi - beta) and p_V.1_n = s P sin(Phi - beta) (Eq. 3.30 for s = +1), and
//! the Hamiltonian restricted to the plane is, up to terms free of 1_b,
//!
//!   h(beta) = P [(T - A(s beta)) cos(Phi - beta) + s N(s beta) sin(Phi - beta)],
//!   h'(beta) = P [(T - A + N_alpha) sin(Phi - beta) - s (A_alpha + N) cos(Phi - beta)],
//!
//! whose zero is Eq. 3.31 for s = +1 (A_alpha = dA/dalpha, N_alpha = dN/dalpha).
//!
//! Search: beta in the bracket [-`BRACKET_MARGIN_RAD`, min(Phi + `BRACKET_MARGIN_RAD`, pi)]
//! (the optimum sits inside [0, Phi] or a little beyond it: C_A falls with alpha and
//! C_N(0) != 0 in the fits of Appendix B; on 2000 random states of the tests it was at most
//! 0.06 rad outside). The search is not global on the circle on purpose: far outside the
//! fitted range the quadratics of Eqs. 3.7-3.8 are extrapolations (C_A2 < 0 makes -A a
//! forward force near alpha = pi, and such directions "win" by a wide margin). h' is
//! sampled every
//! <= `GRID_STEP_RAD`; every + to - sign change (a local maximum of h) is refined by a
//! safeguarded Newton iteration that never leaves its sub-bracket; the candidates (those
//! roots and both bracket ends) are compared on the full Hamiltonian and the largest wins.
//! Two maxima closer than the grid step can be missed; between them h differs by
//! O(grid step^2 h'') only.
//!
//! Caveat: the reduction to the plane assumes H depends on 1_b only through its place
//! relative to p_V and V_r. With zero sideslip's 1_n and C_N not odd in alpha, H jumps
//! where 1_b.u changes sign; when the plane of p_V and V_r is far from the launch plane
//! (|w.u| small: p_V off V_r mostly cross-range) a body axis tilted out of the plane just
//! across 1_b.u = 0 can give a larger H. The search stays in the plane (the dissertation's
//! method); in launch-plane flight w = +-u and the case cannot arise. The heads-up
//! convention has no such jump.
//!
//! Limits (documented choices; no division by zero, no NaN from these cases):
//! - V_r = 0 (|V_r| <= `PAD_SPEED_THRESHOLD`, at the pad): q = 0, so 1_b = 1_pV.
//! - p_V = 0: H does not depend on the thrust direction; 1_b = 1_Vr (radial at the pad).
//! - Phi -> pi (pi - Phi < `PHI_ANTIPARALLEL_RAD`): 1_b = 1_pV.
//! - Phi -> 0 (Phi < `PHI_PARALLEL_RAD`): the plane of p_V and V_r is undefined; the search
//!   runs in its limit for planar flight, the plane of V_r and u (w = u), over both signs
//!   of alpha. This gives 1_b = 1_pV exactly when the aerodynamics are symmetric
//!   (C_A'(0) = C_N(0) = 0) and the maximiser of H otherwise (C_N(0) != 0 in Appendix B, so
//!   1_pV itself is not stationary there).

use super::aero_terms::AlphaSlice;
use super::heads_up::HeadsUpH;
use crate::model::frames::{any_unit_normal, AeroFrame, PAD_SPEED_THRESHOLD};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// How far the bracket extends beyond [0, Phi] (rad).
pub const BRACKET_MARGIN_RAD: f64 = 0.25;
/// Largest spacing of the samples of h' in the bracket (rad). The samples only seed the
/// search (each local maximum among them is refined); H along beta is the thrust term's
/// cosine of width pi plus aerodynamic terms quadratic in alpha, so two maxima closer than
/// this do not arise on the missions here. 0.1 (from 0.05): the same plans on every
/// pinned row (Tables 6.9-6.15, the 48 robustness cases, the flights; m(tau_f) to 1e-6 kg),
/// the FPI plan 10 % and the FD plan 5 % fewer instructions.
pub const GRID_STEP_RAD: f64 = 0.1;
/// Phi below which p_V counts as parallel to V_r (rad).
pub const PHI_PARALLEL_RAD: f64 = 1e-9;
/// pi - Phi below which p_V counts as antiparallel to V_r (rad).
pub const PHI_ANTIPARALLEL_RAD: f64 = 1e-6;
/// |Y_G x e| below which the up-normal u of the relative velocity is undefined (V_r along
/// the guidance Y axis, a state never flown): the heads-up sign convention then falls back
/// to any unit normal.
pub const MIN_UP_NORMAL_NORM: f64 = 1e-12;
/// Iteration cap of the safeguarded Newton refinement (it converges in < 10 in practice).
const MAX_NEWTON_ITERATIONS: usize = 60;

/// Which case of the search produced the body axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControlCase {
    /// |V_r| = 0: 1_b = 1_pV.
    Pad,
    /// p_V = 0: 1_b = 1_Vr.
    NoPrimer,
    /// Phi -> pi: 1_b = 1_pV.
    Antiparallel,
    /// A stationary point of h (Eq. 3.31).
    Stationary,
    /// An end of the bracket (no interior maximum beat it).
    BracketEnd,
    /// Before the end of the vertical rise (`endo.vertical_rise_s`): 1_b is the pad's
    /// vertical, fixed in ECI; H is not maximised there.
    VerticalRise,
    /// Heads-up only: the refinement off the plane stopped at its iteration cap (or could
    /// not increase H); the best body axis it reached.
    Unconverged,
}

/// The optimal body axis and where it sits in the plane of p_V and V_r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Control {
    /// Unit body axis 1_b (ECI).
    pub body_axis: Vector3<f64>,
    /// Phi = angle(p_V, V_r) (rad), Eq. 3.29; 0 at the pad or without a primer.
    pub phi_rad: f64,
    /// beta = angle from V_r towards p_V in their plane (rad); alpha = +-beta with zero
    /// sideslip. Heads-up: the angle of the projection of 1_b on that plane.
    pub beta_rad: f64,
    pub case: ControlCase,
}

/// The search inputs: T, K v^2 (so A = K v^2 C_A, N = K v^2 C_N) and C_A, C_N against alpha.
pub(crate) struct Plane<'a> {
    pub thrust: f64,
    pub kv2: f64,
    pub slice: AlphaSlice<'a>,
    pub phi: f64,
    pub s: f64,
}

impl Plane<'_> {
    /// h(beta) / P (the search itself compares candidates on the full H).
    #[cfg(test)]
    pub fn h(&self, beta: f64) -> f64 {
        let (ca, cn) = self.slice.eval(self.s * beta);
        let (sd, cd) = (self.phi - beta).sin_cos();
        (self.thrust - self.kv2 * ca[0]) * cd + self.s * self.kv2 * cn[0] * sd
    }

    /// (h'(beta), h''(beta)) / P.
    pub fn dh(&self, beta: f64) -> (f64, f64) {
        let (ca, cn) = self.slice.eval(self.s * beta);
        let k = self.kv2;
        let (a, a1, a2) = (k * ca[0], k * ca[1], k * ca[2]);
        let (n, n1, n2) = (k * cn[0], k * cn[1], k * cn[2]);
        let (sd, cd) = (self.phi - beta).sin_cos();
        let s = self.s;
        let g = (self.thrust - a + n1) * sd - s * (a1 + n) * cd;
        let dg = s * (n2 - 2.0 * a1 - n) * sd - (self.thrust - a + 2.0 * n1 + a2) * cd;
        (g, dg)
    }
}

/// The optimal body axis in convention `frame` at relative velocity `vr` and primer `pv`
/// (ECI), guidance axis `y_g`, radius direction `rhat` (used only when both V_r and p_V
/// vanish). `plane` maps (phi, s) to the in-plane search data (heads-up uses its T, K v^2
/// and coefficients); `full_h` is the Hamiltonian at a body axis, on which the
/// zero-sideslip candidates are compared.
///
/// `seed` (heads-up only; ignored otherwise): a body axis near the optimum, e.g. the
/// optimum at a neighbouring point of the same trajectory. The refinement then starts
/// from it instead of the scan, and its answer is taken if it converged to a local
/// maximum inside the bracket at which H is at least its value at both bracket ends (the
/// scan's other candidates); otherwise the full search runs. Its answer differs from the
/// scan's only where the scan would have found a different, higher interior maximum
/// (H along beta is one thrust cosine of width pi plus aerodynamic terms quadratic in
/// alpha: one interior maximum on the missions here), and by the refinement's
/// convergence tolerance.
#[allow(clippy::too_many_arguments)]
pub(crate) fn optimal_axis<'a>(
    frame: AeroFrame,
    vr: &Vector3<f64>,
    pv: &Vector3<f64>,
    y_g: &Vector3<f64>,
    rhat: &Vector3<f64>,
    plane: impl Fn(f64, f64) -> Plane<'a>,
    full_h: impl Fn(&Vector3<f64>) -> f64,
    seed: Option<&Vector3<f64>>,
) -> Control {
    let speed = vr.norm();
    let p = pv.norm();
    let fixed = |body_axis: Vector3<f64>, phi_rad: f64, beta_rad: f64, case| Control {
        body_axis,
        phi_rad,
        beta_rad,
        case,
    };
    if p.is_nan() || p == 0.0 {
        let axis = if speed > PAD_SPEED_THRESHOLD {
            vr / speed
        } else {
            *rhat
        };
        return fixed(axis, 0.0, 0.0, ControlCase::NoPrimer);
    }
    let upv = pv / p;
    if speed.is_nan() || speed <= PAD_SPEED_THRESHOLD {
        return fixed(upv, 0.0, 0.0, ControlCase::Pad);
    }
    let e = vr / speed;
    let along = upv.dot(&e);
    let perp = upv - e * along;
    let perp_n = perp.norm();
    let phi = perp_n.atan2(along);
    if PI - phi < PHI_ANTIPARALLEL_RAD {
        return fixed(upv, phi, phi, ControlCase::Antiparallel);
    }
    let y_unit = y_g.normalize();
    let c = y_unit.cross(&e);
    let u = (c.norm() > MIN_UP_NORMAL_NORM).then(|| c.normalize());
    let w = if phi >= PHI_PARALLEL_RAD {
        perp / perp_n
    } else {
        u.unwrap_or_else(|| any_unit_normal(&e))
    };
    let s = match u {
        Some(u) if w.dot(&u) < 0.0 => -1.0,
        _ => 1.0,
    };
    let pl = plane(phi, s);
    let axis = |beta: f64| e * beta.cos() + w * beta.sin();
    let (lo, hi) = (-BRACKET_MARGIN_RAD, (phi + BRACKET_MARGIN_RAD).min(PI));
    let n = (((hi - lo) / GRID_STEP_RAD).ceil() as usize).max(2);
    if frame == AeroFrame::HeadsUp {
        let hu = HeadsUpH::new(pl.thrust, pl.kv2, pl.slice, &e, pv, &y_unit);
        if let Some(b) = seed.and_then(|b0| seeded_refinement(&hu, &axis, &e, &w, lo, hi, b0)) {
            return fixed(b, phi, b.dot(&w).atan2(b.dot(&e)), ControlCase::Stationary);
        }
        let (b, case) = heads_up_search(&hu, &axis, lo, hi, n);
        return fixed(b, phi, b.dot(&w).atan2(b.dot(&e)), case);
    }
    let grid = |i: usize| lo + (hi - lo) * i as f64 / n as f64;
    let mut best = (lo, full_h(&axis(lo)), ControlCase::BracketEnd);
    let mut consider = |beta: f64, case: ControlCase| {
        let h = full_h(&axis(beta));
        if h > best.1 || (best.1.is_nan() && !h.is_nan()) {
            best = (beta, h, case);
        }
    };
    consider(hi, ControlCase::BracketEnd);
    let mut prev = (lo, pl.dh(lo).0);
    for i in 1..=n {
        let b = grid(i);
        let g = pl.dh(b).0;
        if prev.1 > 0.0 && g <= 0.0 {
            let root = if g == 0.0 {
                b
            } else {
                safeguarded_newton(|x| pl.dh(x), prev.0, b)
            };
            consider(root, ControlCase::Stationary);
        }
        prev = (b, g);
    }
    fixed(axis(best.0), phi, best.0, best.2)
}

/// The refinement from `seed` ([`optimal_axis`]'s docs): its body axis if it converged,
/// lies inside the bracket [lo, hi] (its in-plane angle) and has H at least that of both
/// bracket ends; none otherwise.
fn seeded_refinement(
    hu: &HeadsUpH,
    axis: &impl Fn(f64) -> Vector3<f64>,
    e: &Vector3<f64>,
    w: &Vector3<f64>,
    lo: f64,
    hi: f64,
    seed: &Vector3<f64>,
) -> Option<Vector3<f64>> {
    if !seed.iter().all(|v| v.is_finite()) || seed.norm() == 0.0 {
        return None;
    }
    let (b, converged) = hu.refine(&seed.normalize());
    let beta = b.dot(w).atan2(b.dot(e));
    let h = hu.value(&b);
    (converged && (lo..=hi).contains(&beta) && h >= hu.value(&axis(lo)) && h >= hu.value(&axis(hi)))
        .then_some(b)
}

/// Heads-up search: H sampled at n + 1 points of [lo, hi] along `axis(beta)`; every
/// interior local maximum of the samples refined off the plane ([`HeadsUpH::refine`]);
/// those and both ends compared on H (its 1_b-dependent part [`HeadsUpH::value`], which
/// differs from the full H by terms free of 1_b).
fn heads_up_search(
    hu: &HeadsUpH,
    axis: &impl Fn(f64) -> Vector3<f64>,
    lo: f64,
    hi: f64,
    n: usize,
) -> (Vector3<f64>, ControlCase) {
    let beta = |i: usize| lo + (hi - lo) * i as f64 / n as f64;
    // A sample: its body axis (the refinement's seed) and H there.
    let sample = |i: usize| {
        let b = axis(beta(i));
        (b, hu.value(&b))
    };
    // A candidate's body axis: an end's, axis(lo) or axis(hi), is formed only if it wins
    // (beta(n) may differ from hi by rounding; H there is the sample's).
    enum Pick {
        End(f64),
        Axis(Vector3<f64>),
    }
    // The candidates in the order of the full scan: the lower end, the upper end, then the
    // interior local maxima of the samples by increasing beta (the order decides ties).
    let (first, last) = (sample(0), sample(n));
    let mut best = (Pick::End(lo), first.1, ControlCase::BracketEnd);
    let mut consider = |b: Pick, h: f64, case: ControlCase| {
        if h > best.1 || (best.1.is_nan() && !h.is_nan()) {
            best = (b, h, case);
        }
    };
    consider(Pick::End(hi), last.1, ControlCase::BracketEnd);
    // Samples i - 1, i, i + 1, sliding (no allocation).
    let (mut before, mut here) = (first.1, if n > 1 { sample(1) } else { last });
    for i in 1..n {
        let after = if i + 1 == n { last } else { sample(i + 1) };
        if here.1 >= before && here.1 > after.1 {
            let (b, converged) = hu.refine(&here.0);
            let case = if converged {
                ControlCase::Stationary
            } else {
                ControlCase::Unconverged
            };
            consider(Pick::Axis(b), hu.value(&b), case);
        }
        (before, here) = (here.1, after);
    }
    let b = match best.0 {
        Pick::End(beta) => axis(beta),
        Pick::Axis(b) => b,
    };
    (b, best.2)
}

/// A zero of f in [a, b] with f(a) > 0 > f(b), given `fd` = (f, f'): Newton steps while
/// they stay inside the current bracket and shrink fast enough, bisection otherwise
/// (Numerical Recipes' rtsafe). Stops when the step is below 1e-15 (1 + |x|).
fn safeguarded_newton(fd: impl Fn(f64) -> (f64, f64), a: f64, b: f64) -> f64 {
    // Keep f(neg) < 0 < f(pos).
    let (mut neg, mut pos) = (b, a);
    let mut x = 0.5 * (a + b);
    let mut dx_old = (b - a).abs();
    let mut dx = dx_old;
    let (mut f, mut df) = fd(x);
    for _ in 0..MAX_NEWTON_ITERATIONS {
        if f == 0.0 || f.is_nan() {
            break;
        }
        let outside = ((x - pos) * df - f) * ((x - neg) * df - f) > 0.0;
        let slow = (2.0 * f).abs() > (dx_old * df).abs();
        dx_old = dx;
        if outside || slow || df == 0.0 {
            dx = 0.5 * (neg - pos);
            x = pos + dx;
        } else {
            dx = f / df;
            x -= dx;
        }
        if dx.abs() <= 1e-15 * (1.0 + x.abs()) {
            break;
        }
        (f, df) = fd(x);
        if f < 0.0 {
            neg = x;
        } else {
            pos = x;
        }
    }
    x
}
