//! Quantities that follow from a validated mission: launch azimuth (Eqs. 3.9-3.10), the
//! guidance-frame Y axis (Eq. 3.17) and the insertion point of the target orbit (Eqs. 4.15-4.16), in SI units.

use super::{Mission, Target};
use crate::model::frames::{launch_azimuth_rad, t_eg, FrameError};
use crate::model::planet::Planet;
use nalgebra::Vector3;

/// Slack in the reachability test |cos i| <= cos(latitude): an inclination equal to the
/// latitude (28.5 deg from KSC) must pass despite rounding.
pub const REACH_TOLERANCE: f64 = 1e-12;

/// True when some launch azimuth from `latitude_deg` reaches `inclination_deg`:
/// |cos i| <= cos(latitude) (+ [`REACH_TOLERANCE`]), the domain of Eq. 3.9.
pub fn inclination_reachable(latitude_deg: f64, inclination_deg: f64) -> bool {
    inclination_deg.to_radians().cos().abs() <= latitude_deg.to_radians().cos() + REACH_TOLERANCE
}

/// Launch azimuth (deg, clockwise from north) for an inclination, or `None` when
/// unreachable. Ascending: Eq. 3.9, A_z = asin(cos i / cos Phi_c). Descending: the
/// mirror heading A_z = 180 deg - asin(cos i / cos Phi_c). (Eq. 3.10 prints pi/2 + asin,
/// which for i = Phi_c would head due south instead of east; we read it as pi - asin.)
pub fn launch_azimuth_deg(
    latitude_deg: f64,
    inclination_deg: f64,
    descending: bool,
) -> Option<f64> {
    if !inclination_reachable(latitude_deg, inclination_deg) {
        return None;
    }
    let ratio = inclination_deg.to_radians().cos() / latitude_deg.to_radians().cos();
    let az = ratio.clamp(-1.0, 1.0).asin().to_degrees();
    Some(if descending { 180.0 - az } else { az })
}

/// Y_G for a mission: row 2 of T_EG (Eq. 3.17) at the launch site with the launch azimuth
/// of Eqs. 3.9-3.10 for the target inclination.
pub fn guidance_y_axis(mission: &Mission) -> Result<Vector3<f64>, FrameError> {
    let lat = mission.site.latitude_deg.to_radians();
    let lon = mission.site.longitude_deg.to_radians();
    let azimuth = launch_azimuth_rad(
        mission.target.inclination_deg.to_radians(),
        lat,
        mission.target.descending,
    )?;
    Ok(t_eg(lon, lat, azimuth).row(1).transpose())
}

impl Target {
    /// Insertion (perigee) radius r* = a*(1 - e*) (Eq. 4.16), in m.
    pub fn insertion_radius_m(&self, planet: &Planet) -> f64 {
        planet.radius_m + 1000.0 * self.insertion_altitude_km
    }
    /// Semi-major axis a* = r* / (1 - e*), in m.
    pub fn semi_major_axis_m(&self, planet: &Planet) -> f64 {
        self.insertion_radius_m(planet) / (1.0 - self.eccentricity)
    }
    /// Apogee radius a*(1 + e*), in m.
    pub fn apogee_radius_m(&self, planet: &Planet) -> f64 {
        self.semi_major_axis_m(planet) * (1.0 + self.eccentricity)
    }
    /// Insertion speed at perigee, Eq. 4.15 in SI: V* = sqrt(mu (1 + e*) / (a* (1 - e*))), m/s.
    pub fn insertion_speed_mps(&self, planet: &Planet) -> f64 {
        (planet.mu_m3_s2 * (1.0 + self.eccentricity) / self.insertion_radius_m(planet)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::TargetKind;

    #[test]
    fn azimuth_from_ksc() {
        // i = latitude: due east (90 deg), ascending or descending.
        assert!((launch_azimuth_deg(28.5, 28.5, false).unwrap() - 90.0).abs() < 1e-5);
        assert!((launch_azimuth_deg(28.5, 28.5, true).unwrap() - 90.0).abs() < 1e-5);
        // i = 51.6 from 28.5: asin(cos 51.6 / cos 28.5) = 44.9749 deg.
        let az = launch_azimuth_deg(28.5, 51.6, false).unwrap();
        let expect = (51.6f64.to_radians().cos() / 28.5f64.to_radians().cos())
            .asin()
            .to_degrees();
        assert!(
            (az - expect).abs() < 1e-12 && (az - 44.97).abs() < 0.01,
            "{az}"
        );
        assert!((launch_azimuth_deg(28.5, 51.6, true).unwrap() - (180.0 - expect)).abs() < 1e-12);
        assert!(launch_azimuth_deg(28.5, 28.4, false).is_none());
        assert!(launch_azimuth_deg(28.5, 151.5, false).is_some());
        assert!(launch_azimuth_deg(28.5, 151.6, false).is_none());
    }

    #[test]
    fn insertion_point_eq_4_15() {
        let planet = Planet::default();
        let t = Target {
            kind: TargetKind::Four,
            insertion_altitude_km: 152.383325,
            eccentricity: 0.005,
            inclination_deg: 51.6,
            raan_deg: None,
            descending: false,
            arg_perigee_deg: None,
            elements: vec![],
        };
        // Table 6.2: 152.383325 km perigee with e = 0.005 is a at 185.2 km altitude (to 10 m).
        assert!((t.semi_major_axis_m(&planet) - (planet.radius_m + 185_200.0)).abs() < 20.0);
        let rp = t.insertion_radius_m(&planet);
        let a = t.semi_major_axis_m(&planet);
        // Vis-viva at perigee gives the same speed as Eq. 4.15.
        let vis_viva = (planet.mu_m3_s2 * (2.0 / rp - 1.0 / a)).sqrt();
        assert!((t.insertion_speed_mps(&planet) - vis_viva).abs() < 1e-9);
        assert!((t.apogee_radius_m(&planet) - a * 1.005).abs() < 1e-6);
    }
}
