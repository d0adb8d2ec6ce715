//! Exponential atmosphere: rho = rho0 exp(-h/H), isothermal at `temperature_k`,
//! p = rho R_air T, a = sqrt(gamma R_air T).

use super::{sound_speed, AtmosphereSample, R_AIR_J_KG_K};

pub(super) fn sample(
    rho0_kg_m3: f64,
    scale_height_m: f64,
    temperature_k: f64,
    altitude_m: f64,
) -> AtmosphereSample {
    let rho = rho0_kg_m3 * (-altitude_m / scale_height_m).exp();
    let drho = -rho / scale_height_m;
    let rt = R_AIR_J_KG_K * temperature_k;
    AtmosphereSample {
        density_kg_m3: rho,
        pressure_pa: rho * rt,
        temperature_k,
        sound_speed_mps: sound_speed(temperature_k).0,
        density_slope_kg_m4: drho,
        pressure_slope_pa_m: drho * rt,
        temperature_slope_k_m: 0.0,
        sound_speed_slope_per_s: 0.0,
    }
}

#[cfg(test)]
mod tests {

    use crate::model::atmosphere::{test_util::check_slopes, Atmosphere};

    const ATM: Atmosphere = Atmosphere::Exponential {
        rho0_kg_m3: 1.225,
        scale_height_m: 7_200.0,
        temperature_k: 250.0,
    };

    #[test]
    fn values() {
        let s = ATM.sample(7_200.0);
        assert!((s.density_kg_m3 - 1.225 / std::f64::consts::E).abs() < 1e-14);
        assert_eq!(s.temperature_k, 250.0);
        assert!((s.sound_speed_mps - (1.4f64 * 287.0531 * 250.0).sqrt()).abs() < 1e-12);
        assert!((s.pressure_pa - s.density_kg_m3 * 287.0531 * 250.0).abs() < 1e-9);
    }

    #[test]
    fn slopes_match_central_differences() {
        // Step 0.5 m, tolerance 1e-7 (truncation ~ (0.5/7200)^2/6 ~ 1e-9).
        for h in [-500.0, 0.0, 10_000.0, 60_000.0, 150_000.0] {
            check_slopes(|x| ATM.sample(x), h, 0.5, 1e-7);
        }
    }

    #[test]
    fn validate_rejects_bad_parameters() {
        assert!(ATM.validate().is_ok());
        let bad = Atmosphere::Exponential {
            rho0_kg_m3: 1.2,
            scale_height_m: 0.0,
            temperature_k: 250.0,
        };
        assert!(bad.validate().unwrap_err().contains("scale_height_m"));
    }
}
