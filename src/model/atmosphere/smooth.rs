//! The planner's C1 form of the 1976 U.S. Standard Atmosphere: piecewise-cubic Hermite
//! interpolation of ln(rho), ln(p) and T on knots every [`KNOT_SPACING_M`] from
//! [`LOW_M`] to [`HIGH_M`], with the exact values and slopes at the knots (exact outside).
//!
//! Why: the exact model's temperature is piecewise linear, so d(rho)/dh and da/dh jump
//! at every layer boundary (11, 20, 32, 47, 51, 71, 86 km geopotential). Those slopes
//! enter the costate equations (K_r and Ma_r of Eqs. 3.26-3.27), which then jump too; a
//! Newton iteration on the finite-difference equations (Sec. 5.2.1) whose node midpoint
//! sits on a boundary has no root there and stalls. The interpolant is C1 (its slopes are
//! continuous), within [`MAX_DENSITY_REL_ERR`] of the exact density and exact at every
//! knot. The truth simulator keeps the exact model; the mission key
//! `model.planner_atmosphere = "exact"` gives the planner the exact one as well.
//!
//! At a knot on a layer boundary the slope is the mean of the two one-sided slopes
//! (central differences of [`SLOPE_STEP_M`]).

use super::{sound_speed, us76, AtmosphereSample};
use std::sync::OnceLock;

/// Distance between knots (m).
pub const KNOT_SPACING_M: f64 = 100.0;
/// First knot (m); below it the exact model.
pub const LOW_M: f64 = -1_000.0;
/// Last knot (m); above it the exact model (smooth there: an exponential).
pub const HIGH_M: f64 = 100_000.0;
/// Step (m) of the central differences that give the knot slopes.
pub const SLOPE_STEP_M: f64 = 0.05;
/// Bound on |rho_smooth / rho - 1| checked by the tests (the largest error sits in the
/// knot interval of a layer boundary).
pub const MAX_DENSITY_REL_ERR: f64 = 2e-4;

/// (value, slope) of ln(rho), ln(p) and T at one knot.
type Knot = [(f64, f64); 3];

fn knots() -> &'static [Knot] {
    static KNOTS: OnceLock<Vec<Knot>> = OnceLock::new();
    KNOTS.get_or_init(|| {
        let count = ((HIGH_M - LOW_M) / KNOT_SPACING_M).round() as usize + 1;
        let parts = |h: f64| {
            let s = us76::sample(h);
            [s.density_kg_m3.ln(), s.pressure_pa.ln(), s.temperature_k]
        };
        (0..count)
            .map(|k| {
                let h = LOW_M + k as f64 * KNOT_SPACING_M;
                let (v, up, dn) = (parts(h), parts(h + SLOPE_STEP_M), parts(h - SLOPE_STEP_M));
                [0, 1, 2].map(|i| (v[i], (up[i] - dn[i]) / (2.0 * SLOPE_STEP_M)))
            })
            .collect()
    })
}

/// The air at geometric altitude `altitude_m` (m) with its slopes.
pub(super) fn sample(altitude_m: f64) -> AtmosphereSample {
    if !(LOW_M..HIGH_M).contains(&altitude_m) {
        return us76::sample(altitude_m);
    }
    let table = knots();
    let x = (altitude_m - LOW_M) / KNOT_SPACING_M;
    let k = (x.floor() as usize).min(table.len() - 2);
    let t = x - k as f64;
    let dx = KNOT_SPACING_M;
    // Cubic Hermite basis and its derivative in t.
    let (t2, t3) = (t * t, t * t * t);
    let h = [
        2.0 * t3 - 3.0 * t2 + 1.0,
        t3 - 2.0 * t2 + t,
        -2.0 * t3 + 3.0 * t2,
        t3 - t2,
    ];
    let d = [
        6.0 * t2 - 6.0 * t,
        3.0 * t2 - 4.0 * t + 1.0,
        -6.0 * t2 + 6.0 * t,
        3.0 * t2 - 2.0 * t,
    ];
    let [a, b] = [table[k], table[k + 1]];
    let interp = |i: usize| {
        let (p0, m0, p1, m1) = (a[i].0, a[i].1 * dx, b[i].0, b[i].1 * dx);
        (
            h[0] * p0 + h[1] * m0 + h[2] * p1 + h[3] * m1,
            (d[0] * p0 + d[1] * m0 + d[2] * p1 + d[3] * m1) / dx,
        )
    };
    let (ln_rho, ln_rho_h) = interp(0);
    let (ln_p, ln_p_h) = interp(1);
    let (temperature_k, temperature_slope_k_m) = interp(2);
    let (density_kg_m3, pressure_pa) = (ln_rho.exp(), ln_p.exp());
    let (sound_speed_mps, a_per_t) = sound_speed(temperature_k);
    AtmosphereSample {
        density_kg_m3,
        pressure_pa,
        temperature_k,
        sound_speed_mps,
        density_slope_kg_m4: density_kg_m3 * ln_rho_h,
        pressure_slope_pa_m: pressure_pa * ln_p_h,
        temperature_slope_k_m,
        sound_speed_slope_per_s: a_per_t * temperature_slope_k_m,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::atmosphere::test_util::check_slopes;

    /// Geometric altitudes (m) of the layer boundaries of the exact model.
    fn boundaries() -> Vec<f64> {
        let r = 6_356_766.0;
        [11e3, 20e3, 32e3, 47e3, 51e3, 71e3]
            .iter()
            .map(|hg: &f64| r * hg / (r - hg))
            .chain([86e3])
            .collect()
    }

    #[test]
    fn close_to_the_exact_model_and_exact_at_knots() {
        let mut worst: f64 = 0.0;
        let mut h = LOW_M;
        while h < HIGH_M {
            let (s, e) = (sample(h), us76::sample(h));
            worst = worst.max((s.density_kg_m3 / e.density_kg_m3 - 1.0).abs());
            let p_err = (s.pressure_pa / e.pressure_pa - 1.0).abs();
            let a_err = (s.sound_speed_mps / e.sound_speed_mps - 1.0).abs();
            assert!(
                p_err < MAX_DENSITY_REL_ERR && a_err < MAX_DENSITY_REL_ERR,
                "h {h}"
            );
            h += 7.3;
        }
        assert!(worst < MAX_DENSITY_REL_ERR, "worst density error {worst:e}");
        for k in [0, 10, 57, 500] {
            let h = LOW_M + k as f64 * KNOT_SPACING_M;
            let (s, e) = (sample(h), us76::sample(h));
            assert!(
                (s.density_kg_m3 / e.density_kg_m3 - 1.0).abs() < 1e-13,
                "knot {h}"
            );
        }
    }

    /// Slopes against central differences of the values (step 0.01 m, rel 1e-6), here at
    /// and next to every layer boundary, where the exact model's slopes jump.
    #[test]
    fn slopes_match_central_differences() {
        for b in boundaries() {
            for off in [-60.0, -0.5, 0.0, 0.5, 60.0] {
                check_slopes(sample, b + off, 0.01, 1e-6);
            }
        }
        for h in [0.0, 5e3, 33.3e3, 60e3, 99e3] {
            check_slopes(sample, h, 0.01, 1e-6);
        }
    }

    /// C1: across each layer boundary (+-1 cm) the slopes change by under 1 % of the exact
    /// model's jump there (what is left is the interpolant's curvature over 2 cm).
    #[test]
    fn slopes_are_continuous_at_layer_boundaries() {
        for b in boundaries().into_iter().filter(|&b| b < 80e3) {
            let (lo, hi) = (sample(b - 0.01), sample(b + 0.01));
            let (elo, ehi) = (us76::sample(b - 0.01), us76::sample(b + 0.01));
            let jump = |a: &AtmosphereSample, c: &AtmosphereSample| {
                (
                    (c.density_slope_kg_m4 - a.density_slope_kg_m4).abs(),
                    (c.sound_speed_slope_per_s - a.sound_speed_slope_per_s).abs(),
                )
            };
            let (rho_s, a_s) = jump(&lo, &hi);
            let (rho_e, a_e) = jump(&elo, &ehi);
            assert!(a_e > 1e-4, "the exact model jumps at {b} m ({a_e:e})");
            assert!(
                rho_s < 1e-2 * rho_e,
                "density slope jumps {rho_s:e} at {b} m (exact {rho_e:e})"
            );
            assert!(
                a_s < 1e-2 * a_e,
                "sound-speed slope jumps {a_s:e} at {b} m (exact {a_e:e})"
            );
        }
    }
}
