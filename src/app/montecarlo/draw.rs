//! One run's truth: the nominal mission with the draws of its `[dispersions]` applied
//! (docs/mission-format.md, "[dispersions]"). The draws are made in a fixed order, so run
//! i's truth depends on (seed, i) only: segments in vehicle order (thrust, mass flow,
//! propellant, jettison), start mass, C_A, C_N, density (bias, then the Gauss-Markov path
//! from the ground up), wind (speed, direction, east then north turbulence paths), start
//! state (six normals).

use super::rng::RunRng;
use super::sample::{draw as sample, gauss_markov};
use crate::mission::dispersions::{Dispersions, MIN_DENSITY_FACTOR};
use crate::mission::{DensityFactorProfile, Mission, Start, WindProfile};
use nalgebra::Vector6;

/// A drawn truth: the values drawn (by name, in draw order) and the truth mission.
#[derive(Debug, Clone)]
pub struct Draw {
    pub values: Vec<(String, f64)>,
    pub truth: Mission,
}

/// The names of the values a mission's dispersions draw, in order (the drawn columns of
/// the run rows).
pub fn value_names(d: &Dispersions, mission: &Mission) -> Vec<String> {
    // A draw with any seed gives the names; the values are discarded.
    draw_truth(mission, d, 0, 0)
        .values
        .into_iter()
        .map(|(k, _)| k)
        .collect()
}

/// Run `run`'s truth for `mission` with seed `seed`.
pub fn draw_truth(mission: &Mission, d: &Dispersions, seed: u64, run: u64) -> Draw {
    let mut rng = RunRng::new(seed, run);
    let mut truth = mission.clone();
    let mut values = Vec::new();
    let start_segment = match &mission.start {
        Start::Liftoff => 0,
        Start::State(s) => s.segment,
    };
    // Mass on board at the start changes with every load of a segment not yet spent.
    let mut start_mass_change = 0.0;
    for sd in &d.segments {
        let seg = &mut truth.vehicle.segments[sd.segment];
        if let Some(dist) = &sd.thrust {
            let x = sample(dist, &mut rng);
            values.push((format!("{}.thrust", sd.name), x));
            seg.vacuum_thrust_n *= 1.0 + x;
            if let Some(bp) = seg.back_pressure.as_mut() {
                bp.delta_thrust_n.iter_mut().for_each(|t| *t *= 1.0 + x);
            }
        }
        if let Some(dist) = &sd.mass_flow {
            let x = sample(dist, &mut rng);
            values.push((format!("{}.mass_flow", sd.name), x));
            seg.mass_flow_kg_s *= 1.0 + x;
        }
        if let Some(dist) = &sd.propellant {
            let x = sample(dist, &mut rng);
            values.push((format!("{}.propellant", sd.name), x));
            let change = seg.propellant_kg * x;
            seg.propellant_kg += change;
            if sd.segment >= start_segment {
                start_mass_change += change;
            }
        }
        if let Some(dist) = &sd.jettison {
            let x = sample(dist, &mut rng);
            values.push((format!("{}.jettison", sd.name), x));
            let change = seg.jettison_kg * x;
            seg.jettison_kg += change;
            if sd.segment >= start_segment {
                start_mass_change += change;
            }
        }
    }
    if let Some(dist) = &d.start_mass_kg {
        let x = sample(dist, &mut rng);
        values.push(("start_mass_kg".into(), x));
        start_mass_change += x;
    }
    truth.vehicle.liftoff_mass_kg += start_mass_change;
    if let Start::State(s) = &mut truth.start {
        s.mass_kg += start_mass_change;
    }
    if let Some(dist) = &d.axial_coefficient {
        let x = sample(dist, &mut rng);
        values.push(("axial_coefficient".into(), x));
        truth.truth.axial_scale *= 1.0 + x;
    }
    if let Some(dist) = &d.normal_coefficient {
        let x = sample(dist, &mut rng);
        values.push(("normal_coefficient".into(), x));
        truth.truth.normal_scale *= 1.0 + x;
    }
    if let Some(dd) = &d.density {
        let bias = dd.bias.as_ref().map_or(0.0, |b| sample(b, &mut rng));
        values.push(("density.bias".into(), bias));
        let n = (dd.top_m / dd.step_m).ceil() as usize + 1;
        let x = gauss_markov(n, dd.step_m, dd.correlation_length_m, dd.sigma, &mut rng);
        let rms = (x.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        values.push(("density.gauss_markov_rms".into(), rms));
        let nominal = truth.truth.density_factor.take();
        let altitude_m: Vec<f64> = (0..n).map(|k| k as f64 * dd.step_m).collect();
        let factor = altitude_m
            .iter()
            .zip(&x)
            .map(|(&h, &xk)| {
                let base = nominal.as_ref().map_or(1.0, |p| p.at(h).0);
                (base * (1.0 + bias) * (1.0 + xk)).max(MIN_DENSITY_FACTOR)
            })
            .collect();
        truth.truth.density_factor = Some(DensityFactorProfile { altitude_m, factor });
    }
    if let Some(w) = &d.wind {
        let speed = sample(&w.speed_mps, &mut rng);
        let dir = sample(&w.direction_deg, &mut rng);
        values.push(("wind.speed_mps".into(), speed));
        values.push(("wind.direction_deg".into(), dir));
        let n = (w.top_m / w.step_m).ceil() as usize + 1;
        let te = gauss_markov(
            n,
            w.step_m,
            w.correlation_length_m,
            w.turbulence_sigma_mps,
            &mut rng,
        );
        let tn = gauss_markov(
            n,
            w.step_m,
            w.correlation_length_m,
            w.turbulence_sigma_mps,
            &mut rng,
        );
        let nominal = truth.truth.wind.take();
        let (s, c) = dir.to_radians().sin_cos();
        let mut p = WindProfile {
            altitude_m: Vec::with_capacity(n),
            east_mps: Vec::with_capacity(n),
            north_mps: Vec::with_capacity(n),
        };
        let mut peak = 0.0f64;
        for k in 0..n {
            let h = k as f64 * w.step_m;
            let z = (h - w.peak_altitude_m) / w.width_m;
            let jet = speed * (-0.5 * z * z).exp();
            let (e0, n0) = nominal.as_ref().map_or((0.0, 0.0), |p| p.at(h));
            let (e, nn) = (e0 + jet * s + te[k], n0 + jet * c + tn[k]);
            peak = peak.max(e.hypot(nn));
            p.altitude_m.push(h);
            p.east_mps.push(e);
            p.north_mps.push(nn);
        }
        values.push(("wind.max_speed_mps".into(), peak));
        truth.truth.wind = Some(p);
    }
    if let (Some(sd), Start::State(s)) = (&d.start, &mut truth.start) {
        let z = Vector6::from_fn(|_, _| rng.normal());
        let dx = sd.square_root * z;
        let names = ["x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"];
        for (k, name) in names.iter().enumerate() {
            values.push((format!("start.d{name}"), dx[k]));
        }
        for k in 0..3 {
            s.position_m[k] += dx[k];
            s.velocity_mps[k] += dx[k + 3];
        }
    }
    Draw { values, truth }
}
