//! The truth model: the forces of Eq. 3.1 at one state, with the throttle laws of
//! Sec. 3.5 and the off-nominal scales of `mission.truth` (SI units, ECI).

use super::error::TruthError;
use super::state::TruthState;
use super::steering::Command;
use crate::mission::{guidance_y_axis, Mission, TruthOptions, WindProfile};
use crate::model::atmosphere::Atmosphere;
use crate::model::frames::{aero_geometry_with, side_force_coefficient, AeroFrame, AeroGeometry};
use crate::model::planet::Planet;
use crate::model::propulsion::{
    axial_limited_throttle, q_limited_throttle, q_rate_coefficients, Engine, QRateInputs,
};
use crate::model::vehicle::{ThrottleLimits, Vehicle};
use nalgebra::Vector3;

/// Settings of the truth simulator that are not part of the mission file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthSettings {
    /// Enforce the dynamic-pressure throttle law (Eqs. 3.39-3.42) while an atmospheric
    /// segment burns, when the vehicle has a q limit. Default true.
    pub q_limit: bool,
    /// Look-ahead delta of Eq. 3.39 (s); range (0, inf). Default 1 s. The law makes q
    /// approach q_max with time constant delta: q' = (q_max - q) / delta while it is active.
    pub q_limit_delta_s: f64,
    /// Enforce the axial thrust-acceleration limit (Eq. 3.37) in every burn, when the
    /// vehicle has one. Default true.
    pub axial_limit: bool,
    /// Output sample interval (s); samples fall on its multiples; range (0, inf). Default 1 s.
    pub sample_interval_s: f64,
    /// Largest integration step (s); range (0, inf]. Default inf.
    pub max_step_s: f64,
}

impl Default for TruthSettings {
    fn default() -> Self {
        Self {
            q_limit: true,
            q_limit_delta_s: 1.0,
            axial_limit: true,
            sample_interval_s: 1.0,
            max_step_s: f64::INFINITY,
        }
    }
}

impl TruthSettings {
    /// Check each field against its documented range.
    pub fn validate(&self) -> Result<(), TruthError> {
        let bad = |name, value, expected| {
            Err(TruthError::InvalidSetting {
                name,
                value,
                expected,
            })
        };
        if !(self.q_limit_delta_s > 0.0 && self.q_limit_delta_s.is_finite()) {
            return bad("q_limit_delta_s", self.q_limit_delta_s, "range (0, inf)");
        }
        if !(self.sample_interval_s > 0.0 && self.sample_interval_s.is_finite()) {
            return bad(
                "sample_interval_s",
                self.sample_interval_s,
                "range (0, inf)",
            );
        }
        if self.max_step_s.is_nan() || self.max_step_s <= 0.0 {
            return bad("max_step_s", self.max_step_s, "range (0, inf]");
        }
        Ok(())
    }
}

/// What the model gives at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flow {
    /// Total inertial acceleration (m/s^2), Eq. 3.1.
    pub accel_mps2: Vector3<f64>,
    pub mass_flow_kg_s: f64,
    /// Throttle flown.
    pub throttle: f64,
    pub thrust_n: f64,
    /// Unit body axis (the inertial-velocity direction in a coast).
    pub body_axis: Vector3<f64>,
    pub altitude_m: f64,
    /// V_r (m/s), Eq. 3.6.
    pub vrel_mps: Vector3<f64>,
    pub q_pa: f64,
    pub mach: f64,
    pub alpha_rad: f64,
}

/// What acts on the vehicle at a state before it acts itself (see
/// [`TruthModel::flow`]): SI, ECI.
struct Surroundings {
    /// |r| (m).
    rn: f64,
    altitude_m: f64,
    /// Inverse-square gravity (m/s^2), Eq. 3.1.
    gravity: Vector3<f64>,
    /// The planet's rotation (rad/s) and the wind (m/s) at r.
    omega: Vector3<f64>,
    wind: Vector3<f64>,
    /// V_r (m/s), Eq. 3.6.
    vrel: Vector3<f64>,
    /// Density with its dispersions (kg/m^3) and its altitude slope (kg/m^4).
    rho: f64,
    rho_slope: f64,
    q_pa: f64,
    mach: f64,
}

/// The physical model the truth simulator integrates.
#[derive(Debug, Clone)]
pub struct TruthModel {
    pub planet: Planet,
    pub atmosphere: Atmosphere,
    pub vehicle: Vehicle,
    pub truth: TruthOptions,
    /// Guidance-frame Y axis in ECI (row 2 of T_EG, Eq. 3.17): fixes the sign of alpha.
    pub y_g: Vector3<f64>,
    /// Convention for alpha and 1_n ([`crate::model::frames`], "aero"); the mission's
    /// `model.aero_frame` in [`TruthModel::from_mission`], heads-up from [`TruthModel::new`].
    pub aero_frame: AeroFrame,
    pub settings: TruthSettings,
    /// One engine per segment with the truth thrust and flow scales applied.
    engines: Vec<Engine>,
    /// Times (s, ascending) where the steering flown has a kink (the knots of a linearly
    /// interpolated [`super::SteeringTable`]); the integrator lands on each of them, so no
    /// step straddles one ([`TruthModel::with_breakpoints`]). Empty by default.
    breakpoints_s: Vec<f64>,
}

impl TruthModel {
    /// The model of a mission (vehicle, planet, atmosphere, `mission.truth`,
    /// `mission.aero_frame`).
    pub fn from_mission(mission: &Mission, settings: TruthSettings) -> Result<Self, TruthError> {
        let y_g = guidance_y_axis(mission)?;
        Ok(Self::new(
            mission.planet,
            mission.atmosphere,
            mission.vehicle.clone(),
            mission.truth.clone(),
            y_g,
            settings,
        )?
        .with_aero_frame(mission.aero_frame))
    }

    /// The same model with another convention for alpha and 1_n.
    pub fn with_aero_frame(self, aero_frame: AeroFrame) -> Self {
        Self { aero_frame, ..self }
    }

    /// The model with steering breakpoints: times (s) where the commanded body axis is
    /// continuous but its rate jumps. A Dormand-Prince step across such a kink is rejected
    /// until it is short (the error estimate sees the jump); stopping on each one instead
    /// keeps every step on a smooth arc. Non-finite times are dropped, the rest sorted.
    pub fn with_breakpoints(self, mut breakpoints_s: Vec<f64>) -> Self {
        breakpoints_s.retain(|t| t.is_finite());
        breakpoints_s.sort_by(f64::total_cmp);
        Self {
            breakpoints_s,
            ..self
        }
    }

    /// The first breakpoint after `t_s` (by more than a relative 1e-12), if any.
    pub(crate) fn next_breakpoint_s(&self, t_s: f64) -> Option<f64> {
        let slack = 1e-12 * (1.0 + t_s.abs());
        let i = self.breakpoints_s.partition_point(|&b| b <= t_s + slack);
        self.breakpoints_s.get(i).copied()
    }

    /// The model from its parts, in the default (heads-up) aerodynamic frame. Thrust (with its DeltaT table) is multiplied by
    /// `truth.thrust_scale` and the mass flow by `truth.mass_flow_scale`.
    pub fn new(
        planet: Planet,
        atmosphere: Atmosphere,
        vehicle: Vehicle,
        truth: TruthOptions,
        y_g: Vector3<f64>,
        settings: TruthSettings,
    ) -> Result<Self, TruthError> {
        settings.validate()?;
        let scales = [
            ("thrust_scale", truth.thrust_scale),
            ("mass_flow_scale", truth.mass_flow_scale),
            ("density_scale", truth.density_scale),
            ("aero_scale", truth.aero_scale),
            ("axial_scale", truth.axial_scale),
            ("normal_scale", truth.normal_scale),
        ];
        for (name, v) in scales {
            if !(v.is_finite() && v >= 0.0) {
                return Err(TruthError::InvalidSetting {
                    name,
                    value: v,
                    expected: "range [0, inf)",
                });
            }
        }
        let norm = y_g.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(TruthError::InvalidSetting {
                name: "y_g",
                value: norm,
                expected: "a finite non-zero vector",
            });
        }
        let engines = vehicle
            .segments
            .iter()
            .enumerate()
            .map(|(k, seg)| {
                let mut s = seg.clone();
                s.vacuum_thrust_n *= truth.thrust_scale;
                s.mass_flow_kg_s *= truth.mass_flow_scale;
                if let Some(bp) = s.back_pressure.as_mut() {
                    bp.delta_thrust_n
                        .iter_mut()
                        .for_each(|d| *d *= truth.thrust_scale);
                }
                Engine::new(&s).map_err(|message| TruthError::Engine {
                    segment: k,
                    message,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            planet,
            atmosphere,
            vehicle,
            truth,
            y_g: y_g / norm,
            aero_frame: AeroFrame::default(),
            settings,
            engines,
            breakpoints_s: Vec::new(),
        })
    }

    /// Wind V_w in ECI (m/s) at position `r_m`: the profile's east and north components
    /// along the local east and north at r (zero on the polar axis or without a profile).
    pub fn wind_mps(&self, r_m: &Vector3<f64>) -> Vector3<f64> {
        match &self.truth.wind {
            Some(w) => wind_eci(w, r_m, self.planet.radius_m),
            None => Vector3::zeros(),
        }
    }

    /// The forces at `state`: in a coast (`segment` None) gravity only; in a burn, with
    /// the steering `command` (required then): Eq. 3.1 with the aerodynamic force of
    /// Eqs. 3.3-3.4 ([`TruthModel::aero_accel`]) and the thrust at the throttle the limits
    /// leave ([`TruthModel::limited_throttle`]).
    pub fn flow(
        &self,
        segment: Option<usize>,
        command: Option<&Command>,
        state: &TruthState,
    ) -> Result<Flow, TruthError> {
        let air = self.surroundings(state);
        let (Some(k), Some(cmd)) = (segment, command) else {
            return Ok(self.coast_flow(state, &air));
        };
        let ub = self.command_axis(cmd, state)?;
        let m = state.mass_kg;
        let seg = &self.vehicle.segments[k];
        let engine = &self.engines[k];
        let geo = aero_geometry_with(self.aero_frame, &ub, &air.vrel, &self.y_g);
        let aero_accel = if seg.atmospheric {
            self.aero_accel(&air, &ub, &geo, m)
        } else {
            Vector3::zeros()
        };
        let eta = self.limited_throttle(
            seg.atmospheric,
            engine,
            cmd,
            state,
            &air,
            (&ub, &aero_accel),
        );
        let thrust_n = engine.thrust_n(eta, air.altitude_m);
        Ok(Flow {
            accel_mps2: air.gravity + aero_accel + ub * (thrust_n / m),
            mass_flow_kg_s: engine.mass_flow_kg_s(eta),
            throttle: eta,
            thrust_n,
            body_axis: ub,
            altitude_m: air.altitude_m,
            vrel_mps: air.vrel,
            q_pa: air.q_pa,
            mach: air.mach,
            alpha_rad: geo.alpha_rad,
        })
    }

    /// What acts on a vehicle at `state` before it acts itself: the inverse-square gravity
    /// of Eq. 3.1, the air-relative velocity V_r = V - omega x r - wind (Eq. 3.6), and the
    /// air: density with its dispersions (the density factor profile f(h) of the Monte
    /// Carlo campaigns: rho f, (rho f)' = rho' f + rho f'), dynamic pressure, Mach number.
    fn surroundings(&self, state: &TruthState) -> Surroundings {
        let r = state.position_m;
        let rn = r.norm();
        let altitude_m = rn - self.planet.radius_m;
        let gravity = -r * (self.planet.mu_m3_s2 / (rn * rn * rn));
        let omega = self.planet.omega_vec();
        let wind = self.wind_mps(&r);
        let vrel = state.velocity_mps - omega.cross(&r) - wind;
        let air = self.atmosphere.sample(altitude_m);
        let (factor, factor_slope) = match &self.truth.density_factor {
            Some(p) => p.at(altitude_m),
            None => (1.0, 0.0),
        };
        let rho = air.density_kg_m3 * factor * self.truth.density_scale;
        let rho_slope = (air.density_slope_kg_m4 * factor + air.density_kg_m3 * factor_slope)
            * self.truth.density_scale;
        let vr = vrel.norm();
        Surroundings {
            rn,
            altitude_m,
            gravity,
            omega,
            wind,
            vrel,
            rho,
            rho_slope,
            q_pa: 0.5 * rho * vr * vr,
            mach: vr / air.sound_speed_mps,
        }
    }

    /// A coast: gravity alone, the body axis along the inertial velocity (radial at rest).
    fn coast_flow(&self, state: &TruthState, air: &Surroundings) -> Flow {
        let (r, v) = (state.position_m, state.velocity_mps);
        let vn = v.norm();
        let body_axis = if vn > 0.0 { v / vn } else { r / air.rn };
        let alpha_rad =
            aero_geometry_with(self.aero_frame, &body_axis, &air.vrel, &self.y_g).alpha_rad;
        Flow {
            accel_mps2: air.gravity,
            mass_flow_kg_s: 0.0,
            throttle: 0.0,
            thrust_n: 0.0,
            body_axis,
            altitude_m: air.altitude_m,
            vrel_mps: air.vrel,
            q_pa: air.q_pa,
            mach: air.mach,
            alpha_rad,
        }
    }

    /// The unit body axis 1_b of a steering command, or why the command cannot be flown (an
    /// axis of zero or non-finite length, a throttle outside [eta_min, 1]; 1e-12 of slack
    /// for interpolated tables that land an ulp outside).
    fn command_axis(&self, cmd: &Command, state: &TruthState) -> Result<Vector3<f64>, TruthError> {
        let limits = self.vehicle.limits;
        let axis_norm = cmd.body_axis_eci.norm();
        let throttle_ok = cmd.throttle >= limits.min - 1e-12 && cmd.throttle <= 1.0 + 1e-12;
        if !(axis_norm.is_finite() && axis_norm > 0.0 && throttle_ok) {
            return Err(TruthError::BadCommand {
                t_s: state.t_s,
                axis_norm,
                throttle: cmd.throttle,
                throttle_min: limits.min,
            });
        }
        Ok(cmd.body_axis_eci / axis_norm)
    }

    /// The aerodynamic acceleration of Eqs. 3.3-3.4 in the atmospheric portion:
    /// A = -q S C_A 1_b, N = q S C_N 1_n, over the mass m; heads-up adds the side force
    /// q S C_Y 1_y of the sideslip (frames, "aero").
    fn aero_accel(
        &self,
        air: &Surroundings,
        ub: &Vector3<f64>,
        geo: &AeroGeometry,
        m: f64,
    ) -> Vector3<f64> {
        let aero = &self.vehicle.aero;
        let (ca, cn, cn_alpha_at_zero) = aero.forces(air.mach, geo.alpha_rad);
        let qs = air.q_pa * self.vehicle.reference_area_m2 * self.truth.aero_scale / m;
        let cy = if geo.sideslip_rad == 0.0 {
            0.0
        } else {
            side_force_coefficient(cn_alpha_at_zero, geo.sideslip_rad)
        };
        let (ka, kn) = (self.truth.axial_scale, self.truth.normal_scale);
        ub * (-qs * ca * ka) + geo.un * (qs * cn * kn) + geo.uy * (qs * cy * kn)
    }

    /// The throttle flown: the command's, clamped to [eta_min, 1], then lowered by the
    /// dynamic-pressure limit of Eqs. 3.40-3.42 in the atmospheric portion (when the
    /// settings enforce it and the vehicle has one) and by the axial-acceleration limit of
    /// Eqs. 3.37, 4.36 (when enforced). `ub` and `aero_accel` are the body axis and the
    /// aerodynamic acceleration the q-rate needs.
    fn limited_throttle(
        &self,
        atmospheric: bool,
        engine: &Engine,
        cmd: &Command,
        state: &TruthState,
        air: &Surroundings,
        (ub, aero_accel): (&Vector3<f64>, &Vector3<f64>),
    ) -> f64 {
        let limits = self.vehicle.limits;
        let (r, v, m) = (state.position_m, state.velocity_mps, state.mass_kg);
        let mut eta = cmd.throttle.clamp(limits.min, 1.0);
        if atmospheric && self.settings.q_limit && limits.max_dynamic_pressure_pa.is_some() {
            let dt = self.settings.q_limit_delta_s;
            let inputs = QRateInputs {
                position_m: r,
                velocity_mps: v,
                omega_rad_s: air.omega,
                wind_mps: air.wind,
                wind_rate_mps2: self.wind_rate_mps2(&r, &v),
                density_kg_m3: air.rho,
                density_slope_kg_m4: air.rho_slope,
                accel_without_throttle_mps2: air.gravity
                    + aero_accel
                    + ub * (engine.delta_thrust_n(air.altitude_m).0 / m),
                body_axis: *ub,
                vacuum_thrust_n: engine.vacuum_thrust_n,
                mass_kg: m,
            };
            let (c1, c2) = q_rate_coefficients(&inputs);
            eta = q_limited_throttle(
                air.q_pa,
                c1,
                c2,
                dt,
                &ThrottleLimits {
                    nominal: eta,
                    ..limits
                },
            );
        }
        if self.settings.axial_limit {
            eta = axial_limited_throttle(eta, engine, air.altitude_m, m, &limits);
        }
        eta
    }

    /// dV_w/dt along the flight (m/s^2) for the q-rate law: a central difference of the
    /// wind field over r +- V delta with delta = 0.05 s (the profile is piecewise linear in
    /// altitude, so the difference is exact away from table nodes and averages the two
    /// slopes across one).
    fn wind_rate_mps2(&self, r: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        if self.truth.wind.is_none() {
            return Vector3::zeros();
        }
        const DELTA_S: f64 = 0.05;
        (self.wind_mps(&(r + v * DELTA_S)) - self.wind_mps(&(r - v * DELTA_S))) / (2.0 * DELTA_S)
    }
}

/// The profile's (east, north) wind at |r| - R0, along the local east z x r and north.
fn wind_eci(w: &WindProfile, r: &Vector3<f64>, radius_m: f64) -> Vector3<f64> {
    let (east_mps, north_mps) = w.at(r.norm() - radius_m);
    let up = r.normalize();
    let east = Vector3::z().cross(&up);
    let n = east.norm();
    if n.is_nan() || n <= 1e-12 {
        return Vector3::zeros();
    }
    let east = east / n;
    let north = up.cross(&east);
    east * east_mps + north * north_mps
}
