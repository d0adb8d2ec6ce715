//! Nondimensionalisation of Sec. 3.2 and Sec. 4.1, in one place.
//!
//! Distances are normalised by `R0`, time by `sqrt(R0/g0)`, velocity by `sqrt(R0*g0)`,
//! accelerations by `g0 = mu/R0^2`. Mass stays in kilograms (it is a prescribed function
//! of time, Sec. 3.2). With these units the gravitational parameter is 1.
//! Every conversion between SI and solver units goes through [`Scales`].

use crate::model::planet::Planet;
use nalgebra::Vector3;

/// Standard gravity, used only for the "4 g" axial-acceleration limit (Sec. 6.1).
pub const G_STD_MPS2: f64 = 9.80665;

/// The reference scales of Sec. 3.2 for one planet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    /// Length unit R0 (m).
    pub length_m: f64,
    /// Time unit sqrt(R0/g0) (s).
    pub time_s: f64,
    /// Velocity unit sqrt(R0*g0) (m/s).
    pub speed_mps: f64,
    /// Acceleration unit g0 = mu/R0^2 (m/s^2).
    pub accel_mps2: f64,
}

impl Scales {
    /// Scales for a planet (Sec. 3.2): g0 = mu/R0^2.
    pub fn new(planet: &Planet) -> Self {
        let g0 = planet.mu_m3_s2 / (planet.radius_m * planet.radius_m);
        Self {
            length_m: planet.radius_m,
            time_s: (planet.radius_m / g0).sqrt(),
            speed_mps: (planet.radius_m * g0).sqrt(),
            accel_mps2: g0,
        }
    }
    pub fn len_nd(&self, m: f64) -> f64 {
        m / self.length_m
    }
    pub fn len_m(&self, nd: f64) -> f64 {
        nd * self.length_m
    }
    pub fn time_nd(&self, s: f64) -> f64 {
        s / self.time_s
    }
    pub fn time_s(&self, nd: f64) -> f64 {
        nd * self.time_s
    }
    pub fn speed_nd(&self, mps: f64) -> f64 {
        mps / self.speed_mps
    }
    pub fn speed_mps(&self, nd: f64) -> f64 {
        nd * self.speed_mps
    }
    pub fn accel_nd(&self, mps2: f64) -> f64 {
        mps2 / self.accel_mps2
    }
    pub fn accel_mps2(&self, nd: f64) -> f64 {
        nd * self.accel_mps2
    }
    /// Mass flow (kg/s) to kg per unit of nondimensional time.
    pub fn mass_flow_nd(&self, kg_s: f64) -> f64 {
        kg_s * self.time_s
    }
    pub fn pos_nd(&self, r_m: &Vector3<f64>) -> Vector3<f64> {
        r_m / self.length_m
    }
    pub fn pos_m(&self, r: &Vector3<f64>) -> Vector3<f64> {
        r * self.length_m
    }
    pub fn vel_nd(&self, v_mps: &Vector3<f64>) -> Vector3<f64> {
        v_mps / self.speed_mps
    }
    pub fn vel_mps(&self, v: &Vector3<f64>) -> Vector3<f64> {
        v * self.speed_mps
    }
    /// Earth rotation rate (rad/s) to rad per unit time.
    pub fn rate_nd(&self, rad_s: f64) -> f64 {
        rad_s * self.time_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_md_units() {
        let s = Scales::new(&Planet::default());
        // docs/model.md: g0 = 9.7982855, time unit 806.811 s, velocity unit 7905.366 m/s.
        assert!((s.accel_mps2 - 9.7982855).abs() < 1e-6);
        assert!((s.time_s - 806.811).abs() < 1e-3);
        assert!((s.speed_mps - 7905.366).abs() < 1e-3);
        assert!((s.time_s(s.time_nd(123.4)) - 123.4).abs() < 1e-12);
    }
}
