//! The planet (spherical, point-mass gravity, uniform rotation) and the launch site.
//! Defaults are those of docs/model.md.

use nalgebra::Vector3;
use serde::Serialize;

/// Planet constants (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Planet {
    /// Gravitational parameter (m^3/s^2).
    pub mu_m3_s2: f64,
    /// Equatorial radius R0 (m); altitude is |r| - R0.
    pub radius_m: f64,
    /// Rotation rate about Z_I (rad/s).
    pub rotation_rad_s: f64,
}

impl Default for Planet {
    fn default() -> Self {
        Self {
            mu_m3_s2: 3.986004418e14,
            radius_m: 6_378_137.0,
            rotation_rad_s: 7.2921159e-5,
        }
    }
}

impl Planet {
    /// Earth angular-velocity vector (rad/s) in ECI.
    pub fn omega_vec(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, self.rotation_rad_s)
    }
}

/// Launch site on the sphere of radius R0 (default KSC: 28.5 deg, -80.6 deg; docs/model.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LaunchSite {
    /// Geocentric latitude (deg).
    pub latitude_deg: f64,
    /// Longitude, east positive (deg); X_I passes through Greenwich at t = 0.
    pub longitude_deg: f64,
}

impl Default for LaunchSite {
    fn default() -> Self {
        Self {
            latitude_deg: 28.5,
            longitude_deg: -80.6,
        }
    }
}

impl LaunchSite {
    /// ECI position (m) of the site at lift-off (t = 0).
    pub fn position_m(&self, planet: &Planet) -> Vector3<f64> {
        let (lat, lon) = (
            self.latitude_deg.to_radians(),
            self.longitude_deg.to_radians(),
        );
        planet.radius_m * Vector3::new(lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin())
    }
    /// ECI velocity (m/s) at lift-off: at rest on the rotating Earth, V = omega x r.
    pub fn velocity_mps(&self, planet: &Planet) -> Vector3<f64> {
        planet.omega_vec().cross(&self.position_m(planet))
    }
}
