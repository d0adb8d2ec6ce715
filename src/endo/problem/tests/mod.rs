//! Tests of the atmospheric model: fixtures shared by the test files.

mod control;
mod costate;
mod dual;
mod fits;
mod flight;
mod heads_up;
mod jacobian;
mod plans;
mod thrust;

use super::{EndoModel, ThrustHistory};
use crate::endo::bvp::{join, Half, Y};
use crate::mission::{load_mission, Mission};
use crate::model::aero::AeroModel;
use crate::model::frames::AeroFrame;
use nalgebra::{Vector2, Vector3};
use std::path::Path;

/// Mission 3 of Ch. 6 (generic vehicle, Appendix B aerodynamics, US76).
/// Mission 3 without the vertical rise, so that the optimality condition acts from the pad
/// (the rise is tested on its own in `control`).
pub(super) fn mission() -> Mission {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/ch6-m3.toml");
    let mut m = load_mission(&path, &[]).expect("shipped mission loads");
    m.endo.vertical_rise_s = 0.0;
    m
}

/// The model of Mission 3 at full throttle.
pub(super) fn model() -> EndoModel {
    model_of(&mission())
}

pub(super) fn model_of(m: &Mission) -> EndoModel {
    let (h, _) =
        ThrustHistory::full_throttle(&crate::endo::problem::EndoInput::from_mission(m)).unwrap();
    EndoModel::new(&crate::endo::problem::EndoInput::from_mission(m), h).unwrap()
}

/// Both conventions for alpha and 1_n.
pub(super) const FRAMES: [AeroFrame; 2] = [AeroFrame::HeadsUp, AeroFrame::ZeroSideslip];

/// The model of Mission 3 at full throttle in convention `frame`.
pub(super) fn model_in(frame: AeroFrame) -> EndoModel {
    let mut m = mission();
    m.aero_frame = frame;
    model_of(&m)
}

/// Mission 3 with the drag-only aerodynamics (C_D = `cd`): symmetric in alpha.
pub(super) fn drag_model(cd: f64) -> EndoModel {
    let mut m = mission();
    m.vehicle.aero = AeroModel::DragOnly { cd };
    model_of(&m)
}

/// Local axes at the launch site: up, downrange (Z_G = X_G x Y_G) and Y_G.
pub(super) struct SiteAxes {
    pub up: Vector3<f64>,
    pub down: Vector3<f64>,
    pub y_g: Vector3<f64>,
}

pub(super) fn axes(model: &EndoModel) -> SiteAxes {
    let x0 = crate::endo::problem::EndoInput::from_mission(&mission()).x0;
    let up = Vector3::new(x0[0], x0[1], x0[2]).normalize();
    let y_g = model.y_g();
    SiteAxes {
        up,
        down: up.cross(&y_g),
        y_g,
    }
}

/// A state above the site: altitude (m), relative speed (m/s) at flight-path angle
/// `gamma_deg` in the launch plane plus `lateral_mps` along Y_G, and the costates.
pub(super) fn state(
    model: &EndoModel,
    altitude_m: f64,
    speed_mps: f64,
    gamma_deg: f64,
    lateral_mps: f64,
    pr: Vector3<f64>,
    pv: Vector3<f64>,
) -> Y {
    let ax = axes(model);
    let s = model.scales();
    let r = ax.up * (1.0 + s.len_nd(altitude_m));
    let g = gamma_deg.to_radians();
    let vr = (ax.up * g.sin() + ax.down * g.cos()) * s.speed_nd(speed_mps)
        + ax.y_g * s.speed_nd(lateral_mps);
    let v = vr + model.omega().cross(&r);
    let x = Half::from_column_slice(&[r.x, r.y, r.z, v.x, v.y, v.z]);
    let p = Half::from_column_slice(&[pr.x, pr.y, pr.z, pv.x, pv.y, pv.z]);
    join(&x, &p)
}

/// Relative velocity V - omega x r of a state.
pub(super) fn vrel(model: &EndoModel, y: &Y) -> Vector3<f64> {
    let r = Vector3::new(y[0], y[1], y[2]);
    Vector3::new(y[3], y[4], y[5]) - model.omega().cross(&r)
}

/// The body axis at angle of attack `alpha` (docs/model.md sign) from V_r, rolled by `roll`
/// about V_r out of the plane of V_r and u = unit(Y_G x 1_Vr).
pub(super) fn axis_at(model: &EndoModel, y: &Y, alpha: f64, roll: f64) -> Vector3<f64> {
    let e = vrel(model, y).normalize();
    let u = model.y_g().cross(&e).normalize();
    let w = e.cross(&u);
    e * alpha.cos() + (u * roll.cos() + w * roll.sin()) * alpha.sin()
}

/// xorshift64*: a small deterministic generator for test states.
pub(super) struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1))
    }
    /// Uniform in [0, 1).
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    pub fn vector(&mut self, scale: f64) -> Vector3<f64> {
        Vector3::new(
            self.range(-scale, scale),
            self.range(-scale, scale),
            self.range(-scale, scale),
        )
    }
}

/// The thread's cache of [`EndoModel::local`] keeps models apart: two models at the same
/// (tau, r, V), asked in turn, each get their own local data, equal to a fresh evaluation.
#[test]
fn local_cache_keeps_models_apart() {
    let a = model();
    let b = a.with_aero_scale(0.5);
    let (tau, r, v) = (
        0.01,
        Vector3::new(1.01, 0.02, 0.3),
        Vector3::new(0.1, 0.05, 0.02),
    );
    for _ in 0..2 {
        for m in [&a, &b] {
            let (hit, fresh) = (m.local(tau, &r, &v), m.local_uncached(tau, &r, &v));
            assert_eq!(hit.k.to_bits(), fresh.k.to_bits());
            assert_eq!(hit.thrust.to_bits(), fresh.thrust.to_bits());
        }
    }
    assert_eq!(b.local(tau, &r, &v).k, 0.5 * a.local(tau, &r, &v).k);
}
