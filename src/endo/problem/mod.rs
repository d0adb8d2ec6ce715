//! The atmospheric optimal-control model (Ch. 3): the state equations (Eq. 3.2), the
//! Hamiltonian (Eq. 3.24), the costate equations (Eqs. 3.25-3.27) and the optimal body axis
//! (Eqs. 3.28-3.33), as the right-hand side y' = f(tau, y) of Eq. 5.2 for the FD and FPI
//! solvers ([`crate::endo::bvp::Rhs`]).
//!
//! Units (Sec. 3.2, [`crate::model::units::Scales`]): r in R0, V in sqrt(R0 g0), tau in
//! sqrt(R0/g0), accelerations in g0, so mu = 1. Mass is in kg, prescribed by a
//! [`ThrustHistory`]. y = (r, V, p_r, p_V), ECI.
//!
//! Conventions:
//! - The Hamiltonian is maximised over 1_b (Sec. 3.4.3): p_V is the primer vector, the
//!   thrust points along p_V in vacuum. H is homogeneous of degree 1 in p (but for -m'),
//!   so the optimal 1_b does not depend on the scale of p.
//! - V_r = V - omega_E x r (Eq. 3.6) with omega_E nondimensional. No wind in the planner:
//!   a mission's wind profile belongs to the truth model only (docs/model.md, "Winds").
//! - alpha and 1_n follow the mission's `aero_frame` through
//!   [`crate::model::frames::aero_geometry_with`]: heads-up (default) 1_n = unit(Y_G x 1_b),
//!   alpha = atan2(-1_Vr.1_n, 1_Vr.1_b), sideslip beta = asin(1_Vr.1_y) with the side
//!   force Y = K v^2 C_Y along 1_y = 1_b x 1_n, C_Y = -C_N,alpha(Ma, 0) beta; or the
//!   zero-sideslip construction of Eqs. 3.11-3.16 (u = unit(Y_G x 1_Vr), alpha has the sign
//!   of 1_b.u, |alpha| = acos(1_b.1_Vr), 1_n normal to 1_b in the plane of (1_b, V_r) on
//!   the side of u; no side force). A acts along -1_b, N along +1_n.
//! - The aerodynamic force acts over all of [0, tau_1] (every segment here is atmospheric).
//!
//! Costate equations (Eq. 3.25 at fixed 1_b). At the optimal 1_b the partial of H in the
//! control vanishes (Eq. 3.28), so by the envelope theorem -dH/dx at fixed 1_b is the
//! costate rate; this gives Eqs. 3.26-3.27, organised here as follows (the printed
//! Eq. 3.27 has typos: V/V for 1_Vr, C_A for C_N in the p_V equation, no d(alpha)/dV
//! factor on its last term, and no N d(1_n)/dV term, which Eq. 3.26 has). Write Pb = p_V.1_b, Pn = p_V.1_n, K = R0 rho S/(2m), v = |V_r|,
//! e = 1_Vr, c = Ma/v, and the aerodynamic part of H
//!
//!   Phi_a = K v^2 (-Pb C_A + Pn C_N).
//!
//! Its gradient in V_r at fixed r and 1_b uses dv = e, dMa = c e,
//! d alpha = -(sin(alpha) 1_b + cos(alpha) 1_n)/v (from cos(alpha) = 1_b.e), and
//! d 1_n = -1_y 1_y^T / (v sin(alpha)) (1_n = -(I - 1_b 1_b^T) e / sin(alpha)), 1_y = 1_b x 1_n:
//!
//!   G = K [ (2 v B + v^2 c B_Ma) e - v B_alpha (sin(alpha) 1_b + cos(alpha) 1_n)
//!           - v C_N (p_V.1_y) / sin(alpha) 1_y ],
//!
//! with B = -Pb C_A + Pn C_N and B_Ma, B_alpha the same with the Mach and alpha partials.
//! (The last term vanishes at the optimal 1_b, which is coplanar with p_V and V_r.) In the
//! heads-up convention 1_n and 1_y do not depend on V_r, alpha = atan2(c, a) with
//! a = V_r.1_b, c = -V_r.1_n, so d alpha = -(a 1_n + c 1_b)/(a^2 + c^2), and
//! beta = asin(V_r.1_y / v), so d beta = (1_y - sin(beta) e)/(v cos(beta)). With
//! Py = p_V.1_y, B = -Pb C_A + Pn C_N - Py C_N,alpha(Ma, 0) beta (and B_Ma likewise),
//! G = K [(2 v B + v^2 c B_Ma) e + v^2 (B_alpha d alpha - Py C_N,alpha(Ma, 0) d beta)].
//! The optimal heads-up 1_b is a stationary point of H on the whole sphere
//! (module `heads_up`), so the envelope argument holds there too. Since
//! V_r = V - omega x r, a function of V_r has r-gradient omega x (its V_r-gradient). So
//!
//!   dH/dV = p_r + G,
//!   dH/dr = -p_V/r^3 + 3 (p_V.r) r/r^5 + [Pb dT/dr + K_r v^2 B + K v^2 B_Ma Ma_r] r/|r|
//!           + omega x G,
//!
//! K_r = R0 (dRho/dr) S/(2m) per unit R0, Ma_r = -Ma (da/dr)/a (at fixed V_r), dT/dr the
//! back-pressure slope (Eq. 3.5). p_r' = -dH/dr, p_V' = -dH/dV.
//!
//! The Jacobian df/dy the solvers use is [`EndoModel::analytic_jacobian`] (forward-mode
//! automatic differentiation through the optimality condition, module `jacobian`, both
//! conventions).

mod aero_terms;
pub mod control;
mod heads_up;
mod input;
mod jacobian;
mod thrust;

#[cfg(test)]
mod tests;

pub use control::{Control, ControlCase};
pub use input::EndoInput;
pub use thrust::{SegmentSpan, ThrustHistory};

use self::aero_terms::{AlphaSlice, Forces, Local, MachFits};
use self::control::{optimal_axis, Plane};
use crate::endo::bvp::{Half, Jac, Rhs, Y};
use crate::model::aero::AeroModel;
use crate::model::atmosphere::Atmosphere;
use crate::model::frames::{AeroFrame, FrameError};
use crate::model::propulsion::Engine;
use crate::model::units::Scales;
use nalgebra::Vector3;
use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use thiserror::Error;

/// Why the atmospheric model could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EndoModelError {
    #[error("the vehicle has no atmospheric segment (need at least one for [0, tau_1])")]
    NoAtmosphericSegment,
    #[error("throttle samples: {tau_len} times and {eta_len} throttles (need equal counts, >= 1)")]
    SampleCount { tau_len: usize, eta_len: usize },
    #[error("throttle sample {index}: tau = {tau}: need finite times, strictly increasing")]
    SampleTime { index: usize, tau: f64 },
    #[error("throttle sample {index}: eta = {eta}: need a finite throttle in (0, 1]")]
    SampleThrottle { index: usize, eta: f64 },
    #[error(
        "segment {segment}: mass flow {mass_flow_kg_s} kg/s, propellant {propellant_kg} kg \
         (need flow > 0 and propellant >= 0)"
    )]
    BadSegment {
        segment: usize,
        mass_flow_kg_s: f64,
        propellant_kg: f64,
    },
    #[error("segment {segment}: mass {mass_kg} kg at burnout (need > 0)")]
    NoMass { segment: usize, mass_kg: f64 },
    #[error("segment {segment}: {message}")]
    Engine { segment: usize, message: String },
    #[error(
        "the throttle history burns segment {segment}, which is not an atmospheric segment of \
         this vehicle ({count} segments): build the history from the same mission"
    )]
    HistoryMismatch { segment: usize, count: usize },
    #[error("reference area {area_m2} m^2: need finite and > 0")]
    ReferenceArea { area_m2: f64 },
    #[error("guidance frame: {0}")]
    Frame(#[from] FrameError),
}

/// The aerodynamic state at one (tau, y) and body axis. SI where the name says so;
/// `*_g0` are the nondimensional accelerations of Eqs. 3.3-3.5 (in units of g0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroState {
    pub altitude_m: f64,
    /// |V_r| (m/s).
    pub relative_speed_mps: f64,
    /// q = rho V_r^2 / 2 (Pa).
    pub q_pa: f64,
    pub mach: f64,
    pub alpha_rad: f64,
    /// A (g0), along -1_b.
    pub axial_g0: f64,
    /// N (g0), along 1_n.
    pub normal_g0: f64,
    /// T (g0), along 1_b.
    pub thrust_g0: f64,
    pub throttle: f64,
    pub mass_kg: f64,
    /// Index into `vehicle.segments` of the burning segment.
    pub segment: usize,
    /// Unit body axis 1_b and body normal 1_n (ECI).
    pub body_axis: Vector3<f64>,
    pub normal_axis: Vector3<f64>,
}

/// The atmospheric optimal-control model of one mission and throttle history.
#[derive(Debug, Clone)]
pub struct EndoModel {
    scales: Scales,
    /// Nondimensional Earth rotation vector.
    omega: Vector3<f64>,
    atmosphere: Atmosphere,
    aero: AeroModel,
    reference_area_m2: f64,
    /// Guidance-frame Y axis in ECI (Eq. 3.17), unit: fixes the sign of alpha.
    y_g: Vector3<f64>,
    /// Convention for alpha and 1_n (`mission.aero_frame`).
    aero_frame: AeroFrame,
    /// Engines of the atmospheric segments, by segment index.
    engines: Vec<Engine>,
    history: ThrustHistory,
    /// Factor on the aerodynamic forces (1 for the mission's model): the homotopy
    /// parameter of the aerodynamic continuation ([`EndoModel::with_aero_scale`]).
    aero_scale: f64,
    /// (tau at the end of the vertical rise, the pad's unit vertical in ECI): before it
    /// the body axis is that vertical (`endo.vertical_rise_s`, a project choice, docs/model.md).
    vertical_rise: (f64, Vector3<f64>),
    /// Identity of this model's data for [`LOCAL_CACHE`] (a clone keeps it: same data).
    id: u64,
}

/// Source of [`EndoModel`] identities.
static NEXT_MODEL_ID: AtomicU64 = AtomicU64::new(0);

fn next_model_id() -> u64 {
    NEXT_MODEL_ID.fetch_add(1, Ordering::Relaxed)
}

thread_local! {
    /// The last [`EndoModel::local`] evaluated on this thread, keyed by the model's id and
    /// the bits of (tau, r, V): the FPI costate sweep (Sec. 5.2.3) iterates the costate at
    /// a node with its state fixed, so every inner iteration there asks for the same local
    /// data (atmosphere, Mach fits, thrust). A hit returns what a fresh evaluation would
    /// give, bit for bit.
    static LOCAL_CACHE: Cell<Option<(u64, [u64; 7], Local)>> = const { Cell::new(None) };
    /// The last stationary heads-up body axis the right-hand side found at each tau (bits)
    /// of the model with this id, on this thread: the solvers evaluate f at the same times
    /// iteration after iteration (FD: the nodes and midpoints; FPI: the nodes of every
    /// sweep) with states that move little, so the optimal-axis search there starts its
    /// refinement from the last axis ([`optimal_axis`]'s `seed`) instead of the scan.
    static AXIS_SEEDS: RefCell<(u64, HashMap<u64, Vector3<f64>>)> =
        RefCell::new((u64::MAX, HashMap::new()));
}

/// (r, V, p_r, p_V) of y.
fn parts(y: &Y) -> [Vector3<f64>; 4] {
    let v = |k: usize| Vector3::new(y[k], y[k + 1], y[k + 2]);
    [v(0), v(3), v(6), v(9)]
}

impl EndoModel {
    /// The model of a mission's `input` flying `history` (from
    /// [`ThrustHistory::full_throttle`] or [`ThrustHistory::from_samples`] of the same input).
    pub fn new(input: &EndoInput, history: ThrustHistory) -> Result<Self, EndoModelError> {
        let v = &input.vehicle;
        let area = v.reference_area_m2;
        if !(area.is_finite() && area > 0.0) {
            return Err(EndoModelError::ReferenceArea { area_m2: area });
        }
        let engines = history
            .spans()
            .iter()
            .map(|s| {
                let seg = v.segments.get(s.segment).filter(|g| g.atmospheric).ok_or(
                    EndoModelError::HistoryMismatch {
                        segment: s.segment,
                        count: v.segments.len(),
                    },
                )?;
                Engine::new(seg).map_err(|message| EndoModelError::Engine {
                    segment: s.segment,
                    message,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let scales = Scales::new(&input.planet);
        let tau1 = history.tau1();
        Ok(Self {
            scales,
            omega: input.planet.omega_vec() * scales.time_s,
            atmosphere: input.atmosphere,
            aero: v.aero.clone(),
            reference_area_m2: area,
            y_g: input.y_g?.normalize(),
            aero_frame: input.aero_frame,
            engines,
            history,
            aero_scale: 1.0,
            vertical_rise: {
                let x0 = input.x0;
                let up = Vector3::new(x0[0], x0[1], x0[2]).normalize();
                // The rise ends on the grid node nearest to vertical_rise_s, so that the
                // corner of the control sits on a node of Eq. 5.5.
                let h = tau1 / input.nodes.max(1) as f64;
                let t = scales.time_nd(input.vertical_rise_s);
                ((t / h).round() * h, up)
            },
            id: next_model_id(),
        })
    }

    /// The same model with the aerodynamic forces (and their slopes) scaled by `s`: s = 0 is
    /// flight without air, s = 1 the mission's model. The cold start continues in s from 0
    /// to 1 where the full problem does not converge directly ([`crate::junction`]).
    pub fn with_aero_scale(&self, s: f64) -> Self {
        Self {
            aero_scale: s,
            id: next_model_id(),
            ..self.clone()
        }
    }

    /// The factor on the aerodynamic forces ([`EndoModel::with_aero_scale`]).
    pub fn aero_scale(&self) -> f64 {
        self.aero_scale
    }

    pub fn history(&self) -> &ThrustHistory {
        &self.history
    }
    /// tau_1 (nondimensional).
    pub fn tau1(&self) -> f64 {
        self.history.tau1()
    }
    pub fn scales(&self) -> &Scales {
        &self.scales
    }
    /// Unit Y_G (ECI) that fixes the sign of alpha.
    pub fn y_g(&self) -> Vector3<f64> {
        self.y_g
    }
    /// Nondimensional omega_E (ECI).
    pub fn omega(&self) -> Vector3<f64> {
        self.omega
    }
    /// Convention for alpha and 1_n.
    pub fn aero_frame(&self) -> AeroFrame {
        self.aero_frame
    }

    fn local(&self, tau: f64, r: &Vector3<f64>, v: &Vector3<f64>) -> Local {
        let key = [tau, r.x, r.y, r.z, v.x, v.y, v.z].map(f64::to_bits);
        if let Some((id, k, local)) = LOCAL_CACHE.get() {
            if id == self.id && k == key {
                return local;
            }
        }
        let local = self.local_uncached(tau, r, v);
        LOCAL_CACHE.set(Some((self.id, key, local)));
        local
    }

    fn local_uncached(&self, tau: f64, r: &Vector3<f64>, v: &Vector3<f64>) -> Local {
        let rn = r.norm();
        let r0 = self.scales.length_m;
        let altitude_m = self.scales.len_m(rn - 1.0);
        let air = self.atmosphere.sample(altitude_m);
        let vr = v - self.omega.cross(r);
        let speed = vr.norm();
        let mass_kg = self.history.mass_kg(tau);
        let throttle = self.history.throttle(tau);
        // The atmospheric segments are the vehicle's first ones, so spans[k].segment = k.
        let engine = &self.engines[self.history.segment(tau)];
        let area_per_2m = self.reference_area_m2 / (2.0 * mass_kg);
        let mach_per_speed = self.scales.speed_mps / air.sound_speed_mps;
        let mach = speed * mach_per_speed;
        let weight_n = mass_kg * self.scales.accel_mps2;
        let speed_mps = speed * self.scales.speed_mps;
        // The fits at this Mach number, once; the heads-up side-force slope
        // C_N,alpha(Ma, 0) and its Mach derivative.
        let fits = MachFits::new(&self.aero, mach);
        let (cn_alpha0, cn_alpha0_mach) = match self.aero_frame {
            AeroFrame::HeadsUp => {
                let c0 = match &fits {
                    Some(f) => f.coefficients(0.0),
                    None => self.aero.coefficients(mach, 0.0),
                };
                (c0.cn_alpha, c0.cn_mach_alpha)
            }
            AeroFrame::ZeroSideslip => (0.0, 0.0),
        };
        Local {
            r: *r,
            rn,
            v: *v,
            vr,
            speed,
            altitude_m,
            k: self.aero_scale * r0 * air.density_kg_m3 * area_per_2m,
            k_r: self.aero_scale * r0 * r0 * air.density_slope_kg_m4 * area_per_2m,
            mach,
            mach_r: -mach * air.sound_speed_slope_per_s * r0 / air.sound_speed_mps,
            mach_per_speed,
            thrust: engine.thrust_n(throttle, altitude_m) / weight_n,
            thrust_r: engine.thrust_slope_n_per_m(altitude_m) * r0 / weight_n,
            throttle,
            mass_kg,
            q_pa: 0.5 * air.density_kg_m3 * speed_mps * speed_mps,
            cn_alpha0,
            cn_alpha0_mach,
            fits,
        }
    }

    fn forces(&self, local: &Local, ub: &Vector3<f64>) -> Forces {
        Forces::new(local, ub, &self.y_g, &self.aero, self.aero_frame)
    }

    fn control_at(&self, tau: f64, local: &Local, pr: &Vector3<f64>, pv: &Vector3<f64>) -> Control {
        self.control_near(tau, local, pr, pv, None)
    }

    /// [`EndoModel::control_at`] with the heads-up refinement started from `seed` (see
    /// [`optimal_axis`]).
    fn control_near(
        &self,
        tau: f64,
        local: &Local,
        pr: &Vector3<f64>,
        pv: &Vector3<f64>,
        seed: Option<&Vector3<f64>>,
    ) -> Control {
        if tau < self.vertical_rise.0 {
            return Control {
                body_axis: self.vertical_rise.1,
                phi_rad: 0.0,
                beta_rad: 0.0,
                case: ControlCase::VerticalRise,
            };
        }
        let kv2 = local.k * local.speed * local.speed;
        optimal_axis(
            self.aero_frame,
            &local.vr,
            pv,
            &self.y_g,
            &(local.r / local.rn),
            |phi, s| Plane {
                thrust: local.thrust,
                kv2,
                slice: AlphaSlice::at(&self.aero, local),
                phi,
                s,
            },
            |ub| self.forces(local, ub).hamiltonian(local, pr, pv),
            seed,
        )
    }

    /// [`EndoModel::control_at`] for the right-hand side: heads-up, the refinement starts
    /// from the last stationary axis found at this tau ([`AXIS_SEEDS`]), which the answer
    /// then replaces.
    fn control_for_rhs(
        &self,
        tau: f64,
        local: &Local,
        pr: &Vector3<f64>,
        pv: &Vector3<f64>,
    ) -> Control {
        if self.aero_frame != AeroFrame::HeadsUp || tau < self.vertical_rise.0 {
            return self.control_at(tau, local, pr, pv);
        }
        let key = tau.to_bits();
        let seed = AXIS_SEEDS.with(|s| {
            let s = s.borrow();
            (s.0 == self.id).then(|| s.1.get(&key).copied()).flatten()
        });
        let control = self.control_near(tau, local, pr, pv, seed.as_ref());
        AXIS_SEEDS.with(|s| {
            let mut s = s.borrow_mut();
            if s.0 != self.id {
                s.0 = self.id;
                s.1.clear();
            }
            if control.case == ControlCase::Stationary {
                s.1.insert(key, control.body_axis);
            } else {
                s.1.remove(&key);
            }
        });
        control
    }

    /// The optimal body axis at (tau, y) with where it lies in the plane of p_V and V_r
    /// (Eqs. 3.28-3.33; see [`control`]).
    pub fn control(&self, tau: f64, y: &Y) -> Control {
        let [r, v, pr, pv] = parts(y);
        self.control_at(tau, &self.local(tau, &r, &v), &pr, &pv)
    }

    /// The optimal unit body axis 1_b (ECI) and its angle of attack (rad, docs/model.md sign).
    pub fn body_axis(&self, tau: f64, y: &Y) -> (Vector3<f64>, f64) {
        let [r, v, pr, pv] = parts(y);
        let local = self.local(tau, &r, &v);
        let ub = self.control_at(tau, &local, &pr, &pv).body_axis;
        let f = self.forces(&local, &ub);
        (f.ub, f.geo.alpha_rad)
    }

    /// q, Mach, alpha, A, N, T ... at the optimal body axis.
    pub fn aero_state(&self, tau: f64, y: &Y) -> AeroState {
        let (ub, _) = self.body_axis(tau, y);
        self.aero_state_at(tau, y, &ub)
    }

    /// [`EndoModel::aero_state`] with the optimal-axis search started from `seed` (the
    /// optimal body axis at a nearby point of the same trajectory; heads-up only, see
    /// [`optimal_axis`]): a sampler along a trajectory refines from the last sample's axis
    /// instead of scanning the bracket at every sample.
    pub fn aero_state_near(&self, tau: f64, y: &Y, seed: Option<&Vector3<f64>>) -> AeroState {
        let [r, v, pr, pv] = parts(y);
        let local = self.local(tau, &r, &v);
        let ub = self.control_near(tau, &local, &pr, &pv, seed).body_axis;
        self.aero_state_at(tau, y, &ub)
    }

    /// The same at a given body axis `ub` (normalised here).
    pub fn aero_state_at(&self, tau: f64, y: &Y, ub: &Vector3<f64>) -> AeroState {
        let [r, v, _, _] = parts(y);
        let local = self.local(tau, &r, &v);
        let f = self.forces(&local, ub);
        AeroState {
            altitude_m: local.altitude_m,
            relative_speed_mps: local.speed * self.scales.speed_mps,
            q_pa: local.q_pa,
            mach: local.mach,
            alpha_rad: f.geo.alpha_rad,
            axial_g0: f.axial,
            normal_g0: f.normal,
            thrust_g0: local.thrust,
            throttle: local.throttle,
            mass_kg: local.mass_kg,
            segment: self.history.segment(tau),
            body_axis: f.ub,
            normal_axis: f.geo.un,
        }
    }

    /// Eq. 3.24 at body axis `ub` (non-zero; normalised here, so the constraint term vanishes):
    /// p_r.V + p_V.[-r/r^3 + (T - A) 1_b + N 1_n] - m', with m' = dm/dtau in kg per unit
    /// of nondimensional time (constant in x and p: it does not enter any derivative).
    pub fn hamiltonian(&self, tau: f64, y: &Y, ub: &Vector3<f64>) -> f64 {
        self.hamiltonian_xp(tau, y, ub) - self.history.mass_rate_kg_per_tau(tau)
    }

    /// Eq. 3.24 without the -m' term (the part that depends on x and p).
    pub(crate) fn hamiltonian_xp(&self, tau: f64, y: &Y, ub: &Vector3<f64>) -> f64 {
        let [r, v, pr, pv] = parts(y);
        let local = self.local(tau, &r, &v);
        self.forces(&local, ub).hamiltonian(&local, &pr, &pv)
    }

    /// The state equations f1 (Eq. 3.2) at body axis `ub`: (V, V').
    pub fn state_rates(&self, tau: f64, y: &Y, ub: &Vector3<f64>) -> Half {
        let [r, v, _, _] = parts(y);
        let local = self.local(tau, &r, &v);
        let a = self.forces(&local, ub).acceleration(&local);
        Half::from_column_slice(&[v.x, v.y, v.z, a.x, a.y, a.z])
    }

    /// The costate equations f2 at fixed body axis `ub`: (-dH/dr, -dH/dV) (Eqs. 3.25-3.27).
    pub fn costate_rates(&self, tau: f64, y: &Y, ub: &Vector3<f64>) -> Half {
        let [r, v, pr, pv] = parts(y);
        let local = self.local(tau, &r, &v);
        let (hr, hv) = self
            .forces(&local, ub)
            .hamiltonian_gradient(&local, &pr, &pv, &self.omega);
        Half::from_column_slice(&[-hr.x, -hr.y, -hr.z, -hv.x, -hv.y, -hv.z])
    }
}

impl EndoModel {
    /// Eq. 5.2 at (tau, y) from its local data and optimal control.
    fn rhs_at(&self, y: &Y, local: &Local, control: &Control) -> Y {
        let [_, v, pr, pv] = parts(y);
        let f = self.forces(local, &control.body_axis);
        let a = f.acceleration(local);
        let (hr, hv) = f.hamiltonian_gradient(local, &pr, &pv, &self.omega);
        let mut out = Y::zeros();
        for k in 0..3 {
            out[k] = v[k];
            out[3 + k] = a[k];
            out[6 + k] = -hr[k];
            out[9 + k] = -hv[k];
        }
        out
    }
}

/// The optimal control at one (tau, y) and what it was found from, [`EndoModel::local`]
/// (kept for the Jacobian at the same (tau, y)).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Found {
    pub control: Control,
    pub(crate) local: Local,
}

/// What the right-hand side at one (tau, y) leaves for the Jacobian there: the optimal
/// control and the local atmosphere, Mach fits and thrust. Empty by default.
#[derive(Debug, Clone, Copy, Default)]
pub struct Memo {
    pub(crate) found: Option<Found>,
}

impl Rhs for EndoModel {
    type Memo = Memo;
    /// Eq. 5.2: f = (f1, f2) with the optimal body axis substituted.
    fn rhs(&self, tau: f64, y: &Y) -> Y {
        let [r, v, pr, pv] = parts(y);
        let local = self.local(tau, &r, &v);
        let control = self.control_for_rhs(tau, &local, &pr, &pv);
        self.rhs_at(y, &local, &control)
    }

    /// f with its optimal control and local data, which [`Rhs::jacobian_memo`] then need
    /// not compute again.
    fn rhs_memo(&self, tau: f64, y: &Y) -> (Y, Memo) {
        let [r, v, pr, pv] = parts(y);
        let local = self.local(tau, &r, &v);
        let control = self.control_for_rhs(tau, &local, &pr, &pv);
        let f = self.rhs_at(y, &local, &control);
        (
            f,
            Memo {
                found: Some(Found { control, local }),
            },
        )
    }

    /// [`Rhs::jacobian`] with the control of the memo (a fresh search without one).
    fn jacobian_memo(&self, tau: f64, y: &Y, memo: &Memo) -> Jac {
        self.analytic_jacobian_from(tau, y, memo.found.as_ref())
    }

    /// df/dy of Eq. 5.2 by [`EndoModel::analytic_jacobian`] (forward-mode AD through the
    /// optimality condition, both conventions) instead of the default central differences.
    fn jacobian(&self, tau: f64, y: &Y) -> Jac {
        self.analytic_jacobian(tau, y)
    }
}
