//! U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), 0 to 86 km geometric altitude,
//! with the project's exponential extension above 86 km (docs/model.md).
//!
//! Below 86 km the standard defines seven layers in geopotential altitude
//! H = r_E h / (r_E + h) (its Eq. 18), each with a linear molecular-scale temperature
//! T_M = T_b + L_b (H - H_b) (Eq. 23) and hydrostatic pressure (Eqs. 33a, 33b). T_M is
//! used as the temperature (a project choice: it differs from the kinetic temperature only
//! above 80 km, by at most 0.04 %), with R_air = 287.0531 J/(kg K). Density is
//! p / (R_air T) (Eq. 42 with M = M0), sound speed sqrt(gamma R_air T).
//!
//! The base pressures are not copied from the standard's Table 4: they are propagated
//! from p0 = 101325 Pa through the layer formulas with these constants, so the pressure
//! is exactly continuous. They agree with the standard's tabulated base pressures to
//! 1e-5 (tested below).
//!
//! Above 86 km: rho = rho(86 km) exp(-(h - 86000)/5630), T and a held at their 86 km
//! values, p = rho R_air T.

use super::{sound_speed, AtmosphereSample, R_AIR_J_KG_K};
use std::sync::OnceLock;

/// Effective Earth radius of the geopotential conversion (m), the standard's r_0.
const R_E_M: f64 = 6_356_766.0;
/// Sea-level gravity of the geopotential definition, g0' (m/s^2).
const G0_M_S2: f64 = 9.80665;
/// Sea-level pressure (Pa).
const P0_PA: f64 = 101_325.0;
/// Top of the layered model, geometric (m).
const TOP_M: f64 = 86_000.0;
/// Density scale height above 86 km (m), the project's extension (docs/model.md).
const UPPER_SCALE_HEIGHT_M: f64 = 5_630.0;
/// Below this geometric altitude (m) the lowest layer is held constant.
const BOTTOM_M: f64 = -5_000.0;

/// Layer bases: geopotential altitude H_b (m), molecular-scale temperature T_b (K) and
/// lapse rate L_b (K per geopotential m); the standard's Table 4.
const LAYERS: [(f64, f64, f64); 7] = [
    (0.0, 288.15, -0.0065),
    (11_000.0, 216.65, 0.0),
    (20_000.0, 216.65, 0.001),
    (32_000.0, 228.65, 0.0028),
    (47_000.0, 270.65, 0.0),
    (51_000.0, 270.65, -0.0028),
    (71_000.0, 214.65, -0.002),
];

struct Table {
    /// Base pressure of each layer (Pa), propagated for continuity.
    base_pressure_pa: [f64; 7],
    /// Density, temperature and sound speed at 86 km.
    top_density_kg_m3: f64,
    top_temperature_k: f64,
    top_sound_speed_mps: f64,
}

fn table() -> &'static Table {
    static TABLE: OnceLock<Table> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut base_pressure_pa = [P0_PA; 7];
        for k in 1..LAYERS.len() {
            base_pressure_pa[k] = layer_pressure(k - 1, base_pressure_pa[k - 1], LAYERS[k].0).1;
        }
        let top = layered(geopotential(TOP_M).0, &base_pressure_pa);
        Table {
            base_pressure_pa,
            top_density_kg_m3: top.density_kg_m3,
            top_temperature_k: top.temperature_k,
            top_sound_speed_mps: top.sound_speed_mps,
        }
    })
}

/// Geopotential altitude H (m) and dH/dh for geometric altitude h (m), Eq. 18 of the
/// standard.
fn geopotential(h_m: f64) -> (f64, f64) {
    let s = R_E_M / (R_E_M + h_m);
    (h_m * s, s * s)
}

/// Temperature T (K) and pressure p (Pa) at geopotential altitude `h_geo` in layer `k`
/// whose base pressure is `pb`.
fn layer_pressure(k: usize, pb: f64, h_geo: f64) -> (f64, f64) {
    let (hb, tb, lapse) = LAYERS[k];
    let t = tb + lapse * (h_geo - hb);
    let p = if lapse == 0.0 {
        pb * (-G0_M_S2 * (h_geo - hb) / (R_AIR_J_KG_K * tb)).exp()
    } else {
        pb * (tb / t).powf(G0_M_S2 / (R_AIR_J_KG_K * lapse))
    };
    (t, p)
}

/// The layered model at geopotential altitude `h_geo`; slopes per geopotential metre.
fn layered(h_geo: f64, base_pressure_pa: &[f64; 7]) -> AtmosphereSample {
    let k = LAYERS.iter().rposition(|l| h_geo >= l.0).unwrap_or(0);
    let lapse = LAYERS[k].2;
    let (t, p) = layer_pressure(k, base_pressure_pa[k], h_geo);
    let rho = p / (R_AIR_J_KG_K * t);
    let (a, da_dt) = sound_speed(t);
    // Hydrostatic: dp/dH = -rho g0'; d rho/dH = rho (dp/p - dT/T).
    let dp = -rho * G0_M_S2;
    AtmosphereSample {
        density_kg_m3: rho,
        pressure_pa: p,
        temperature_k: t,
        sound_speed_mps: a,
        density_slope_kg_m4: rho * (dp / p - lapse / t),
        pressure_slope_pa_m: dp,
        temperature_slope_k_m: lapse,
        sound_speed_slope_per_s: da_dt * lapse,
    }
}

/// US76 with the exponential extension above 86 km at geometric altitude `altitude_m`.
pub(super) fn sample(altitude_m: f64) -> AtmosphereSample {
    let tab = table();
    if altitude_m > TOP_M {
        let rho = tab.top_density_kg_m3 * (-(altitude_m - TOP_M) / UPPER_SCALE_HEIGHT_M).exp();
        let drho = -rho / UPPER_SCALE_HEIGHT_M;
        let rt = R_AIR_J_KG_K * tab.top_temperature_k;
        return AtmosphereSample {
            density_kg_m3: rho,
            pressure_pa: rho * rt,
            temperature_k: tab.top_temperature_k,
            sound_speed_mps: tab.top_sound_speed_mps,
            density_slope_kg_m4: drho,
            pressure_slope_pa_m: drho * rt,
            temperature_slope_k_m: 0.0,
            sound_speed_slope_per_s: 0.0,
        };
    }
    let held = altitude_m < BOTTOM_M;
    let (h_geo, dgeo) = geopotential(if held { BOTTOM_M } else { altitude_m });
    let s = layered(h_geo, &tab.base_pressure_pa);
    let d = if held { 0.0 } else { dgeo };
    AtmosphereSample {
        density_slope_kg_m4: s.density_slope_kg_m4 * d,
        pressure_slope_pa_m: s.pressure_slope_pa_m * d,
        temperature_slope_k_m: s.temperature_slope_k_m * d,
        sound_speed_slope_per_s: s.sound_speed_slope_per_s * d,
        ..s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::atmosphere::test_util::check_slopes;

    /// U.S. Standard Atmosphere 1976, Table I (geometric altitude, metric units):
    /// (Z m, T K, rho kg/m^3). Above 80 km the table's kinetic temperature is lower than
    /// T_M by up to 0.04 % (186.87 K vs 186.946 K at 86 km), inside the 1e-3 tolerance.
    const TABLE_I: [(f64, f64, f64); 14] = [
        (0.0, 288.150, 1.2250),
        (1_000.0, 281.651, 1.1117),
        (5_000.0, 255.676, 7.3643e-1),
        (10_000.0, 223.252, 4.1351e-1),
        (15_000.0, 216.650, 1.9476e-1),
        (20_000.0, 216.650, 8.8910e-2),
        (25_000.0, 221.552, 4.0084e-2),
        (30_000.0, 226.509, 1.8410e-2),
        (40_000.0, 250.350, 3.9957e-3),
        (50_000.0, 270.650, 1.0269e-3),
        (60_000.0, 247.021, 3.0968e-4),
        (70_000.0, 219.585, 8.2829e-5),
        (80_000.0, 198.639, 1.8458e-5),
        (86_000.0, 186.870, 6.958e-6),
    ];

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn matches_the_1976_table() {
        for (z, t, rho) in TABLE_I {
            let s = sample(z);
            // Table I prints 5 significant figures (rounding <= 5e-5 relative), so density
            // must agree to 1e-4; temperature to 1e-3 for T_M vs kinetic T above 80 km.
            assert!(
                rel(s.temperature_k, t) < 1e-3,
                "T at {z} m: {} vs {t}",
                s.temperature_k
            );
            assert!(
                rel(s.density_kg_m3, rho) < 1e-4,
                "rho at {z} m: {} vs {rho}",
                s.density_kg_m3
            );
        }
        // Sea-level sound speed, Table I: 340.29 m/s.
        assert!(rel(sample(0.0).sound_speed_mps, 340.29) < 1e-4);
    }

    #[test]
    fn base_pressures_match_table_4() {
        // The standard's Table 4 base pressures (Pa) at H_b = 11, 20, 32, 47, 51, 71 km.
        let table4 = [22_632.06, 5_474.889, 868.0187, 110.9063, 66.93887, 3.956420];
        for (k, p) in table4.into_iter().enumerate() {
            let ours = table().base_pressure_pa[k + 1];
            assert!(
                rel(ours, p) < 1e-5,
                "layer {} base pressure {ours} vs {p}",
                k + 1
            );
        }
    }

    #[test]
    fn slopes_match_central_differences() {
        // Step 0.5 m (an h^2 truncation error of ~1e-9 relative for scale heights of
        // 6 km); tolerance 1e-6. Points avoid layer boundaries by more than the step.
        let mut h = -3_000.0;
        while h < 120_000.0 {
            check_slopes(sample, h, 0.5, 1e-6);
            h += 1_237.0;
        }
        for h in [-100.0, -1e-3, 0.3, 85_990.0, 86_010.0, 95_000.0, 200_000.0] {
            check_slopes(sample, h, 0.25, 1e-6);
        }
    }

    #[test]
    fn continuous_at_layer_boundaries_and_86_km() {
        let mut tops: Vec<f64> = LAYERS[1..]
            .iter()
            .map(|l| R_E_M * l.0 / (R_E_M - l.0)) // geometric altitude of each H_b
            .collect();
        tops.push(TOP_M);
        for h in tops {
            let (lo, hi) = (sample(h - 1e-6), sample(h + 1e-6));
            for (name, a, b) in [
                ("rho", lo.density_kg_m3, hi.density_kg_m3),
                ("p", lo.pressure_pa, hi.pressure_pa),
                ("T", lo.temperature_k, hi.temperature_k),
                ("a", lo.sound_speed_mps, hi.sound_speed_mps),
            ] {
                assert!(rel(a, b) < 1e-9, "{name} jumps at {h} m: {a} vs {b}");
            }
        }
    }

    #[test]
    fn exponential_above_86_km() {
        let top = sample(TOP_M);
        let s = sample(TOP_M + 2.0 * UPPER_SCALE_HEIGHT_M);
        assert!(rel(s.density_kg_m3, top.density_kg_m3 * (-2.0f64).exp()) < 1e-12);
        assert_eq!(s.sound_speed_mps, top.sound_speed_mps);
        assert_eq!(s.temperature_k, top.temperature_k);
        assert!(
            rel(
                s.pressure_pa,
                s.density_kg_m3 * R_AIR_J_KG_K * s.temperature_k
            ) < 1e-12
        );
    }

    #[test]
    fn below_the_pad_extends_layer_0_then_holds() {
        let s = sample(-1e-9);
        assert!(rel(s.density_kg_m3, 1.2250) < 1e-4);
        let deep = sample(-1_000.0);
        assert!(deep.temperature_k > 288.15 && deep.density_kg_m3 > 1.2250);
        let held = sample(-1e7);
        assert_eq!(held.density_kg_m3, sample(BOTTOM_M).density_kg_m3);
        assert_eq!(held.density_slope_kg_m4, 0.0);
        assert!(held.density_kg_m3.is_finite());
    }
}
