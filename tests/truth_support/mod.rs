//! Shared fixtures of the truth-simulator tests: the generic vehicle of Table 6.1
//! (docs/model.md) with a drag-only aerodynamic model, and model builders.
#![allow(dead_code)]

use ascent::mission::TruthOptions;
use ascent::model::aero::AeroModel;
use ascent::model::atmosphere::Atmosphere;
use ascent::model::frames::t_eg;
use ascent::model::planet::{LaunchSite, Planet};
use ascent::model::units::G_STD_MPS2;
use ascent::model::vehicle::{BurnLength, ThrottleLimits, ThrustSegment, Vehicle};
use ascent::truth::{Command, Phase, Steering, TruthModel, TruthSettings, TruthState};
use nalgebra::Vector3;

pub fn segment(
    name: &str,
    thrust_n: f64,
    mdot_kg_s: f64,
    propellant_kg: f64,
    atmospheric: bool,
) -> ThrustSegment {
    ThrustSegment {
        name: name.into(),
        vacuum_thrust_n: thrust_n,
        mass_flow_kg_s: mdot_kg_s,
        propellant_kg,
        jettison_kg: 0.0,
        burn: BurnLength::Depletion,
        atmospheric,
        back_pressure: None,
        continues_previous: false,
    }
}

/// Table 6.1: three segments, lift-off mass 122 176.39 kg, S_ref 149.388 m^2,
/// q_max 18 194 Pa, 4 g_std axial limit, eta_0 = 1, eta_min = 0.4. Drag-only C_D = `cd`.
pub fn generic_vehicle(cd: f64) -> Vehicle {
    let mut s3 = segment("stage 3", 115_150.0, 13.75, 6_000.0, false);
    s3.burn = BurnLength::Free;
    Vehicle {
        name: "generic".into(),
        liftoff_mass_kg: 122_176.39,
        reference_area_m2: 149.388,
        segments: vec![
            segment("stage 1", 2_303_000.0, 275.0, 43_008.0, true),
            segment("stage 2", 1_535_333.33, 183.33, 38_168.39, false),
            s3,
        ],
        aero: AeroModel::DragOnly { cd },
        limits: ThrottleLimits {
            nominal: 1.0,
            min: 0.4,
            max_dynamic_pressure_pa: Some(18_194.0),
            max_axial_accel_mps2: Some(4.0 * G_STD_MPS2),
        },
        condition_drops: Vec::new(),
    }
}

pub fn nominal_truth() -> TruthOptions {
    TruthOptions::nominal_with(
        ascent::mission::validate::DEFAULT_CHECK_TOLERANCE,
        1e-10,
        1e-12,
    )
}

/// Y_G (Eq. 3.17) of a due-east launch (azimuth 90 deg) from the default site: minus the
/// local north there.
pub fn east_launch_y_g() -> Vector3<f64> {
    let site = LaunchSite::default();
    let (lat, lon) = (
        site.latitude_deg.to_radians(),
        site.longitude_deg.to_radians(),
    );
    t_eg(lon, lat, std::f64::consts::FRAC_PI_2)
        .row(1)
        .transpose()
}

/// A model of `vehicle` on the default Earth with US76 and the Y_G of a due-east launch
/// from the default site.
pub fn model(vehicle: Vehicle, truth: TruthOptions, settings: TruthSettings) -> TruthModel {
    TruthModel::new(
        Planet::default(),
        Atmosphere::Us76,
        vehicle,
        truth,
        east_launch_y_g(),
        settings,
    )
    .unwrap()
}

/// A vertical rise (phase 0, to `rise_s`), a pitch-over from the vertical towards
/// `downrange` (phase 1, to `kick_end_s`, a linear ramp to `kick_deg`), then a gravity
/// turn to burnout (phase 2): the body axis along V_r or, with `trim`, at the angle of
/// attack where C_N(Ma, alpha) = 0 (Eq. 3.8; Newton from 0) so that the normal force
/// vanishes, in the plane of V_r and the up-normal u = unit(Y_G x 1_Vr). Switches on the
/// phase, announced by the simulator; `y_g` must be the model's Y_G.
pub struct GravityTurn {
    pub rise_s: f64,
    pub kick_end_s: f64,
    pub kick_deg: f64,
    pub downrange: Vector3<f64>,
    pub y_g: Vector3<f64>,
    /// Aerodynamic model and atmosphere (for the sound speed) of the trim angle.
    pub trim: Option<(AeroModel, Atmosphere)>,
    pub phase: usize,
}

impl GravityTurn {
    /// Rise to 10 s, pitch-over to 25 s, no trim; downrange Z_G = X_G x Y_G at the default
    /// site (Eq. 3.17).
    pub fn new(kick_deg: f64, y_g: Vector3<f64>) -> Self {
        let planet = Planet::default();
        let up = LaunchSite::default().position_m(&planet).normalize();
        let downrange = up.cross(&y_g);
        Self {
            rise_s: 10.0,
            kick_end_s: 25.0,
            kick_deg,
            downrange,
            y_g,
            trim: None,
            phase: 0,
        }
    }

    /// Angle of attack (rad) with C_N = 0 at Mach `mach`, by Newton from 0.
    fn trim_alpha(aero: &AeroModel, mach: f64) -> f64 {
        let mut alpha = 0.0;
        for _ in 0..20 {
            let c = aero.coefficients(mach, alpha);
            alpha -= c.cn / c.cn_alpha;
        }
        alpha
    }

    /// The three phases of stage 1 (burn to depletion at the end).
    pub fn schedule(&self) -> [Phase; 3] {
        [
            Phase::Burn {
                segment: 0,
                cutoff_t_s: Some(self.rise_s),
            },
            Phase::Burn {
                segment: 0,
                cutoff_t_s: Some(self.kick_end_s),
            },
            Phase::Burn {
                segment: 0,
                cutoff_t_s: None,
            },
        ]
    }
}

impl Steering for GravityTurn {
    fn command(&mut self, t: f64, s: &TruthState) -> Command {
        let up = s.position_m.normalize();
        let axis = match self.phase {
            0 => up,
            1 => {
                let across = (self.downrange - up * up.dot(&self.downrange)).normalize();
                let th = (self.kick_deg * (t - self.rise_s) / (self.kick_end_s - self.rise_s))
                    .to_radians();
                up * th.cos() + across * th.sin()
            }
            _ => {
                let vrel = s.velocity_mps - Planet::default().omega_vec().cross(&s.position_m);
                let uvr = vrel.normalize();
                let alpha = match &self.trim {
                    None => 0.0,
                    Some((aero, atm)) => {
                        let h = s.position_m.norm() - Planet::default().radius_m;
                        Self::trim_alpha(aero, vrel.norm() / atm.sample(h).sound_speed_mps)
                    }
                };
                uvr * alpha.cos() + self.y_g.cross(&uvr).normalize() * alpha.sin()
            }
        };
        Command {
            body_axis_eci: axis,
            throttle: 1.0,
        }
    }
    fn phase_started(&mut self, index: usize, _phase: &Phase, _state: &TruthState) {
        self.phase = index;
    }
}
