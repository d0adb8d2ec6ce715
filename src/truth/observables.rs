//! What a state looks like to a user: the columns of profile.csv (SI units, ECI) computed
//! from a state, the planet, the atmosphere and the guidance frame (Eq. 3.17).

use crate::mission::Mission;
use crate::model::atmosphere::Atmosphere;
use crate::model::frames::{self, AeroFrame};
use crate::model::planet::Planet;
use crate::model::units::G_STD_MPS2;
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// One row of profile.csv; field names are the column names.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProfileRow {
    pub t_s: f64,
    pub phase: String,
    pub x_m: f64,
    pub y_m: f64,
    pub z_m: f64,
    pub vx_mps: f64,
    pub vy_mps: f64,
    pub vz_mps: f64,
    pub mass_kg: f64,
    pub throttle: f64,
    pub thrust_n: f64,
    pub ub_x: f64,
    pub ub_y: f64,
    pub ub_z: f64,
    pub altitude_m: f64,
    pub speed_mps: f64,
    pub vrel_mps: f64,
    pub fpa_deg: f64,
    pub alpha_deg: f64,
    pub pitch_deg: f64,
    pub yaw_deg: f64,
    pub q_pa: f64,
    pub axial_accel_g: f64,
    pub mach: f64,
}

/// What turns a state into a row: the planet, the atmosphere and the guidance frame.
#[derive(Debug, Clone)]
pub struct RowContext {
    planet: Planet,
    /// The mission's atmosphere (the truth model's): q and Mach of the rows.
    atmosphere: Atmosphere,
    aero_frame: AeroFrame,
    /// ECI -> guidance frame at lift-off (Eq. 3.17).
    t_eg: Matrix3<f64>,
}

impl RowContext {
    pub fn new(mission: &Mission) -> Self {
        let lat = mission.site.latitude_deg.to_radians();
        let lon = mission.site.longitude_deg.to_radians();
        let az = frames::launch_azimuth_rad(
            mission.target.inclination_deg.to_radians(),
            lat,
            mission.target.descending,
        )
        .unwrap_or(std::f64::consts::FRAC_PI_2);
        Self {
            planet: mission.planet,
            atmosphere: mission.atmosphere,
            aero_frame: mission.aero_frame,
            t_eg: frames::t_eg(lon, lat, az),
        }
    }

    /// One row from an ECI state (SI).
    #[allow(clippy::too_many_arguments)]
    pub fn row(
        &self,
        t_s: f64,
        phase: &str,
        r: &Vector3<f64>,
        v: &Vector3<f64>,
        mass_kg: f64,
        throttle: f64,
        thrust_n: f64,
        ub: &Vector3<f64>,
    ) -> ProfileRow {
        let planet = &self.planet;
        let altitude_m = r.norm() - planet.radius_m;
        let vrel = v - planet.omega_vec().cross(r);
        let atm = self.atmosphere.sample(altitude_m);
        let y_g = self.t_eg.row(1).transpose();
        let geo = frames::aero_geometry_with(self.aero_frame, ub, &vrel, &y_g);
        let (pitch, yaw) = frames::pitch_yaw_from_body_axis(&(self.t_eg * ub));
        ProfileRow {
            t_s,
            phase: phase.to_string(),
            x_m: r.x,
            y_m: r.y,
            z_m: r.z,
            vx_mps: v.x,
            vy_mps: v.y,
            vz_mps: v.z,
            mass_kg,
            throttle,
            thrust_n,
            ub_x: ub.x,
            ub_y: ub.y,
            ub_z: ub.z,
            altitude_m,
            speed_mps: v.norm(),
            vrel_mps: vrel.norm(),
            fpa_deg: crate::model::elements::flight_path_angle_rad(r, v).to_degrees(),
            alpha_deg: geo.alpha_rad.to_degrees(),
            pitch_deg: pitch.to_degrees(),
            yaw_deg: yaw.to_degrees(),
            q_pa: 0.5 * atm.density_kg_m3 * vrel.norm_squared(),
            axial_accel_g: thrust_n / mass_kg / G_STD_MPS2,
            mach: vrel.norm() / atm.sound_speed_mps,
        }
    }
}
