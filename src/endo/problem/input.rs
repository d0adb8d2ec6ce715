//! What the atmospheric model knows of a mission: its own copy of the data
//! [`super::EndoModel`] and [`super::ThrustHistory`] are built from, taken once from the
//! mission (SI, but the pad state `x0`, which is in the units of Sec. 3.2).

use crate::endo::bvp::Half;
use crate::mission::{guidance_y_axis, Mission};
use crate::model::atmosphere::Atmosphere;
use crate::model::frames::{AeroFrame, FrameError};
use crate::model::planet::Planet;
use crate::model::units::Scales;
use crate::model::vehicle::Vehicle;
use nalgebra::Vector3;

/// The atmospheric model's input: planet, vehicle, planner atmosphere, guidance frame and
/// the `[endo]` grid settings the model depends on.
#[derive(Debug, Clone)]
pub struct EndoInput {
    pub planet: Planet,
    pub vehicle: Vehicle,
    /// The planner's atmosphere (`mission.planner_atmosphere`).
    pub atmosphere: Atmosphere,
    /// Y_G (Eq. 3.17) at the pad for the launch azimuth of Eqs. 3.9-3.10, or why there is
    /// none (an unreachable inclination: [`super::EndoModel::new`] reports it).
    pub y_g: Result<Vector3<f64>, FrameError>,
    /// Convention for alpha and 1_n (`mission.aero_frame`).
    pub aero_frame: AeroFrame,
    /// Grid intervals N of Eq. 5.5 (`endo.nodes`).
    pub nodes: usize,
    /// Vertical rise after lift-off (s), `endo.vertical_rise_s`.
    pub vertical_rise_s: f64,
    /// The pad state x(0) (Eq. 5.3), nondimensional: the launch site on the sphere of
    /// radius R0 at rest on the rotating Earth, V = omega_E x r (docs/model.md). The
    /// atmospheric problem always starts at lift-off, whatever `mission.start` says.
    pub x0: Half,
}

impl EndoInput {
    /// The atmospheric model's view of `mission`.
    pub fn from_mission(mission: &Mission) -> Self {
        let s = Scales::new(&mission.planet);
        let r = s.pos_nd(&mission.site.position_m(&mission.planet));
        let v = s.vel_nd(&mission.site.velocity_mps(&mission.planet));
        Self {
            planet: mission.planet,
            vehicle: mission.vehicle.clone(),
            atmosphere: mission.planner_atmosphere,
            y_g: guidance_y_axis(mission),
            aero_frame: mission.aero_frame,
            nodes: mission.endo.nodes,
            vertical_rise_s: mission.endo.vertical_rise_s,
            x0: Half::from_column_slice(&[r.x, r.y, r.z, v.x, v.y, v.z]),
        }
    }
}
