//! From the vacuum input ([`super::input::VacuumInput`], built once from the mission) to a
//! solved vacuum plan: SI inputs converted once through
//! [`crate::model::units::Scales`], the arc sequence built from the vehicle's segments, the
//! initial guess ladder of [`super::guess`], and the Newton solve of [`super::newton`].

use super::burn::State;
use super::costate_flow::CostateFlow;
use super::gravity::{ArcGravity, Forcing};
use super::guess;
use super::input::VacuumInput;
use super::newton::{self, NewtonReport};
use super::quadrature::Milne;
use super::reference::off_reference;
use super::shooting::{Arc, Duration, Problem};
use super::terminal::TerminalTarget;
use super::thrust::BurnThrust;
use crate::mission::{GravityReference, VacuumOptions};
use crate::model::units::Scales;
use nalgebra::DVector;

/// Where the vacuum phase starts (SI): the mission's given-state type.
pub type VacuumStart = crate::mission::StartState;

/// Why a vacuum plan could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error(
        "segment {index} ('{name}') is atmospheric: the vacuum solver starts at a vacuum segment"
    )]
    AtmosphericSegment { index: usize, name: String },
    #[error("segment {0} does not exist")]
    NoSegment(usize),
    #[error("the last segment ('{0}') must have burn = \"free\": it sets tau_f")]
    LastNotFree(String),
    #[error("segment '{name}' cannot burn {propellant_kg:.3} kg from {mass_kg:.3} kg")]
    Infeasible {
        name: String,
        propellant_kg: f64,
        mass_kg: f64,
    },
    #[error(
        "the target is out of reach with the propellant loaded: the last burn ('{name}') would need {needed_s:.2} s, its propellant lasts {available_s:.2} s ({shortfall_kg:.1} kg short)"
    )]
    OutOfReach {
        name: String,
        needed_s: f64,
        available_s: f64,
        shortfall_kg: f64,
    },
    #[error(transparent)]
    Sequence(#[from] super::shooting::SequenceError),
    #[error(
        "vacuum solver (AMS) did not converge: {termination:?} after {iterations} iterations, residual norm {residual:.3e} (tolerance {tolerance:.1e}); tried {attempts} initial guesses"
    )]
    NotConverged {
        termination: newton::Termination,
        iterations: usize,
        residual: f64,
        tolerance: f64,
        attempts: usize,
    },
}

/// The vacuum problem together with what maps it back to SI.
#[derive(Debug, Clone, PartialEq)]
pub struct VacuumSetup {
    pub scales: Scales,
    pub problem: Problem,
    pub start: VacuumStart,
    /// Vehicle segment flown on each arc (None for a coast).
    pub arc_segments: Vec<Option<usize>>,
}

impl VacuumSetup {
    /// Reference radius behind each sub-arc's Schuler frequency, r_bar = omega^-2/3 (m),
    /// per arc.
    pub fn reference_radii_m(&self) -> Vec<Vec<f64>> {
        self.problem
            .arcs
            .iter()
            .map(|a| {
                a.gravity()
                    .omegas()
                    .iter()
                    .map(|w| self.scales.len_m(w.powf(-2.0 / 3.0)))
                    .collect()
            })
            .collect()
    }
}

/// Build the arc sequence: the remaining fixed burns, an optimal coast before the last
/// (free) burn if the mission asks for one, then the last burn.
pub fn setup(
    input: &VacuumInput,
    start: &VacuumStart,
    coast: bool,
) -> Result<VacuumSetup, PlanError> {
    let scales = Scales::new(&input.planet);
    let veh = &input.vehicle;
    let segs = &veh.segments;
    let first = segs
        .get(start.segment)
        .ok_or(PlanError::NoSegment(start.segment))?;
    if first.atmospheric {
        return Err(PlanError::AtmosphericSegment {
            index: start.segment,
            name: first.name.clone(),
        });
    }
    let last = segs.len() - 1;
    if segs[last].burn != crate::model::vehicle::BurnLength::Free {
        return Err(PlanError::LastNotFree(segs[last].name.clone()));
    }
    let g0 = scales.accel_mps2;
    let accel_max = veh.limits.max_axial_accel_mps2.map(|a| scales.accel_nd(a));
    // The optimal coast goes before the last burn: its first segment, when a drop split it
    // (`continues_previous`).
    let last_burn = veh.last_burn_start();
    let mut arcs = Vec::new();
    let mut arc_segments = Vec::new();
    let mut mass = start.mass_kg;
    for (k, seg) in segs.iter().enumerate().skip(start.segment) {
        let propellant = seg.propellant_kg
            - if k == start.segment {
                start.segment_propellant_used_kg
            } else {
                0.0
            };
        let thrust = BurnThrust {
            force_kg: seg.vacuum_thrust_n / g0,
            flow_kg: scales.mass_flow_nd(seg.mass_flow_kg_s),
            mass0_kg: mass,
            accel_max,
            min_throttle: veh.limits.min,
        };
        let infeasible = || PlanError::Infeasible {
            name: seg.name.clone(),
            propellant_kg: propellant,
            mass_kg: mass,
        };
        let t = thrust.time_to_burn(propellant).ok_or_else(infeasible)?;
        if k == last_burn && coast && !arcs.is_empty() {
            arcs.push(Arc::Coast {
                gravity: ArcGravity::uniform(1.0),
            });
            arc_segments.push(None);
        }
        if k == last {
            arcs.push(Arc::Burn {
                thrust,
                duration: Duration::Free { max: t },
                gravity: ArcGravity::uniform(1.0),
            });
        } else {
            arcs.push(Arc::Burn {
                thrust,
                duration: Duration::Fixed(t),
                gravity: ArcGravity::uniform(1.0),
            });
            mass = thrust.mass(t) - seg.jettison_kg;
        }
        arc_segments.push(Some(k));
    }
    let target = &input.target;
    let r_star = scales.len_nd(target.insertion_radius_m(&input.planet));
    let r0 = scales.pos_nd(&start.position_m);
    let r_bar = match input.options.gravity_reference {
        GravityReference::Mean | GravityReference::PerArc | GravityReference::AlongPath => {
            0.5 * (r0.norm() + r_star)
        }
        GravityReference::Fixed { radius_m } => scales.len_nd(radius_m),
    };
    for a in arcs.iter_mut() {
        a.set_omega(r_bar.powf(-1.5));
    }
    let v0 = scales.vel_nd(&start.velocity_mps);
    let problem = Problem {
        x0: State::new(r0.x, r0.y, r0.z, v0.x, v0.y, v0.z),
        arcs,
        target: terminal_target(target, r_star),
        rule: Milne::new(input.options.milne_panels),
        coast_method: input.options.coast_method,
    };
    problem.validate()?;
    Ok(VacuumSetup {
        scales,
        problem,
        start: start.clone(),
        arc_segments,
    })
}

/// The target in solver units; kind `Elements` maps each element to its constraint
/// (a* = r*/(1 - e*)).
pub fn terminal_target(target: &crate::mission::Target, r_star: f64) -> TerminalTarget {
    use super::elements_target::ElementConstraint as C;
    use crate::mission::{OrbitElement as E, TargetKind};
    let (e, i) = (target.eccentricity, target.inclination_deg.to_radians());
    let raan = target.raan_deg.map(f64::to_radians);
    if target.kind != TargetKind::Elements {
        return TerminalTarget::new(target.kind, r_star, e, i, raan.unwrap_or(0.0));
    }
    let set = target
        .elements
        .iter()
        .map(|el| match el {
            E::SemiMajorAxis => C::SemiMajorAxis(r_star / (1.0 - e)),
            E::Eccentricity => C::Eccentricity(e),
            E::Inclination => C::Inclination(i),
            E::Raan => C::Raan(raan.unwrap_or(0.0)),
            E::ArgPerigee => C::ArgPerigee(target.arg_perigee_deg.unwrap_or(0.0).to_radians()),
            E::FlightPath => C::FlightPathZero,
        })
        .collect();
    TerminalTarget::elements(r_star, e, i, raan, set)
}

/// A solved vacuum plan.
#[derive(Debug, Clone, PartialEq)]
pub struct VacuumPlan {
    pub setup: VacuumSetup,
    pub z: DVector<f64>,
    pub report: NewtonReport,
    /// Initial guesses tried before this one converged.
    pub attempts: usize,
}

impl VacuumPlan {
    /// Duration of each arc (s).
    pub fn durations_s(&self) -> Vec<f64> {
        self.setup
            .problem
            .durations(&self.z)
            .iter()
            .map(|&t| self.setup.scales.time_s(t))
            .collect()
    }
}

/// Longest burn sub-arc (s). Each burn is split into N = ceil(duration / MAX_SUBARC_S)
/// equal sub-arcs (at most [`MAX_SUBARCS`]): each gets the mission's Milne rule (Eq. 5.71,
/// `vacuum.milne_panels` panels), so a long burn keeps a short quadrature step, and its own
/// Schuler frequency, so the costate's linear gravity (Eq. 4.7) follows the radius.
pub const MAX_SUBARC_S: f64 = 150.0;

/// Most sub-arcs of one burn.
pub const MAX_SUBARCS: usize = 64;

/// States along arc k of a solution at SAMPLES + 1 equally spaced instants: the reference
/// trajectory of a burn's [`Forcing`] and the radius history behind each frequency (a
/// cubic Hermite interpolant of (r, dr/dt)).
const SAMPLES: usize = 16;

fn state_samples(problem: &Problem, z: &DVector<f64>, k: usize) -> Vec<(f64, State)> {
    let d = problem.durations(z)[k];
    let (x, p) = problem.arc_start(z, k);
    let h = d / SAMPLES as f64;
    let times: Vec<f64> = (0..=SAMPLES).map(|i| i as f64 * h).collect();
    times
        .iter()
        .copied()
        .zip(problem.states_at(k, &x, &p, &times))
        .collect()
}

fn radial(x: &State) -> (f64, f64) {
    let r = x.fixed_rows::<3>(0).norm();
    (r, x.fixed_rows::<3>(0).dot(&x.fixed_rows::<3>(3)) / r)
}

/// r(t) from the samples (cubic Hermite), for t inside the arc.
fn radius_at(samples: &[(f64, f64, f64)], t: f64) -> f64 {
    let n = samples.len() - 1;
    if n == 0 {
        return samples[0].1;
    }
    let h = samples[1].0 - samples[0].0;
    if h <= 0.0 {
        return samples[0].1;
    }
    let i = ((t / h).floor() as usize).min(n - 1);
    let (t0, r0, d0) = samples[i];
    let (_, r1, d1) = samples[i + 1];
    let s = ((t - t0) / h).clamp(0.0, 1.0);
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * r0
        + (s3 - 2.0 * s2 + s) * h * d0
        + (-2.0 * s3 + 3.0 * s2) * r1
        + (s3 - s2) * h * d1
}

/// Schuler frequency over [a, b] that makes the radial acceleration error of linear
/// gravity, w^2 r - 1/r^2, vanish on average: w^2 = int r^-2 dt / int r dt (composite
/// Simpson, 16 intervals on the interpolant).
fn balanced_omega(samples: &[(f64, f64, f64)], a: f64, b: f64) -> f64 {
    let n = 16;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..=n {
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let r = radius_at(samples, a + (b - a) * i as f64 / n as f64);
        num += w / (r * r);
        den += w * r;
    }
    if den > 0.0 && num > 0.0 {
        (num / den).sqrt()
    } else {
        samples[0].1.powf(-1.5)
    }
}

/// The gravity model of every arc from a solution (`along_path` reference): each burn
/// split into equal sub-arcs by the rule of [`MAX_SUBARC_S`] (never fewer than `previous`
/// has, so the refinement settles) and given the [`Forcing`] of its own trajectory, so that
/// its state flies the inverse-square field; each coast one arc (its state is the exact
/// Kepler solution, Eq. 5.72); the frequency of each (sub-)arc balanced on its radius
/// history ([`balanced_omega`]). Every arc, burn or coast, also gets the
/// [`CostateFlow`] of its trajectory: its costate is that of the inverse-square field
/// (Eq. 4.7 with the gravity gradient along the path), so that at the fixed point the
/// necessary conditions are those of the inverse-square problem. An arc whose path
/// passes within [`REFERENCE_TOLERANCE`] of its costate flow's reference states (the
/// same sample times: the model was taken along this path) keeps its model.
pub fn refine_gravity(
    problem: &Problem,
    z: &DVector<f64>,
    scales: &Scales,
    previous: &[ArcGravity],
) -> Vec<ArcGravity> {
    let durs = problem.durations(z);
    (0..problem.arcs.len())
        .map(|k| {
            let states = state_samples(problem, z, k);
            let samples: Vec<(f64, f64, f64)> = states
                .iter()
                .map(|(t, x)| {
                    let (r, rd) = radial(x);
                    (*t, r, rd)
                })
                .collect();
            let d = durs[k];
            if d <= 0.0 {
                return problem.arcs[k].gravity().clone();
            }
            let rv: Vec<_> = states
                .iter()
                .map(|(_, x)| {
                    (
                        x.fixed_rows::<3>(0).into_owned(),
                        x.fixed_rows::<3>(3).into_owned(),
                    )
                })
                .collect();
            // The path has not moved off the model's reference: re-taking it would give
            // the same model.
            let current = problem.arcs[k].gravity();
            if current
                .flow()
                .and_then(|f| f.reference_distance(&rv))
                .is_some_and(|dist| dist < REFERENCE_TOLERANCE)
            {
                return current.clone();
            }
            let pieces = match problem.arcs[k] {
                Arc::Coast { .. } => 1,
                Arc::Burn { .. } => {
                    let n = (scales.time_s(d) / MAX_SUBARC_S).ceil() as usize;
                    let before = previous.get(k).map_or(1, ArcGravity::len);
                    n.clamp(1, MAX_SUBARCS).max(before)
                }
            };
            let starts: Vec<f64> = (0..pieces).map(|j| d * j as f64 / pieces as f64).collect();
            let omegas = (0..pieces)
                .map(|j| balanced_omega(&samples, starts[j], d * (j + 1) as f64 / pieces as f64))
                .collect();
            let whole = states.len() == SAMPLES + 1;
            let forcing = match problem.arcs[k] {
                Arc::Burn { .. } if whole => Forcing::from_samples(d / SAMPLES as f64, &rv),
                _ => None,
            };
            let flow = if whole {
                CostateFlow::from_samples(d / SAMPLES as f64, &rv)
            } else {
                None
            };
            ArcGravity::new(starts, omegas)
                .with_forcing(forcing)
                .with_flow(flow)
        })
        .collect()
}

/// Largest relative change between two gravity models of the same sequence (frequencies
/// and sub-arc starts; a different sub-arc count is a change of 1).
fn gravity_change(a: &[ArcGravity], b: &[ArcGravity], durs: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .zip(durs)
        .map(|((ga, gb), &d)| {
            if ga.len() != gb.len() {
                return 1.0;
            }
            let w = ga
                .omegas()
                .iter()
                .zip(gb.omegas())
                .map(|(x, y)| (x / y - 1.0).abs())
                .fold(0.0, f64::max);
            let s = ga
                .starts()
                .iter()
                .zip(gb.starts())
                .map(|(x, y)| (x - y).abs() / d.max(1e-12))
                .fold(0.0, f64::max);
            let f = match (ga.forcing(), gb.forcing()) {
                (Some(x), Some(y)) => x.distance(y),
                (None, None) => 0.0,
                _ => 1.0,
            };
            let c = match (ga.flow(), gb.flow()) {
                (Some(x), Some(y)) => x.distance(y),
                (None, None) => 0.0,
                _ => 1.0,
            };
            w.max(s).max(f).max(c)
        })
        .fold(0.0, f64::max)
}

/// Time-averaged radius along each arc of a solution (9-point composite Simpson).
pub fn mean_radii(problem: &Problem, z: &DVector<f64>) -> Vec<f64> {
    let durs = problem.durations(z);
    (0..problem.arcs.len())
        .map(|k| {
            let (x, p) = problem.arc_start(z, k);
            let n = 8;
            let mut acc = 0.0;
            for i in 0..=n {
                let w = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                let t = durs[k] * i as f64 / n as f64;
                let r = problem
                    .propagate_arc(k, &x, &p, t)
                    .map_or(x.fixed_rows::<3>(0).norm(), |e| {
                        e.x.fixed_rows::<3>(0).norm()
                    });
                acc += w * r;
            }
            acc / (3.0 * n as f64)
        })
        .collect()
}

/// Most re-solves of the per-arc linear-gravity models.
pub const MAX_RADIUS_UPDATES: usize = 12;

/// The gravity models are settled once a re-take moves them by less than this (relative
/// frequencies and sub-arc nodes, reference positions and costate transition entries in
/// solver units), and a solution flies its models' paths when it passes within this of
/// their reference states ([`off_reference`]).
pub const REFERENCE_TOLERANCE: f64 = 1e-10;

/// Newton from z0; with [`GravityReference::PerArc`], then re-solve with each arc's
/// Schuler frequency set from its mean radius ([`mean_radii`]), with
/// [`GravityReference::AlongPath`] with each arc's gravity refined on the solution
/// ([`refine_gravity`]), until the frequencies (and sub-arc nodes and forcing) change by
/// less than [`REFERENCE_TOLERANCE`] (relative). The report sums the Newton
/// iterations of every re-solve. A warm start (`along_path`) that solves as it is and
/// passes through its models' reference states ([`off_reference`]) keeps its models.
pub fn newton_with_references(
    setup: &mut VacuumSetup,
    z0: DVector<f64>,
    options: &VacuumOptions,
) -> (DVector<f64>, NewtonReport) {
    let (tol, maxit) = (options.tolerance, options.max_iterations);
    let (mut z, mut report) = newton::solve(&setup.problem, z0, tol, maxit);
    let along = match options.gravity_reference {
        GravityReference::PerArc => false,
        GravityReference::AlongPath => true,
        _ => return (z, report),
    };
    // A warm start that Newton accepts as it is and that still flies the paths its models
    // were taken along is at the fixed point already ([`super::reference`]). (Models seen
    // from their own start are checked by `refine_gravity` on its samples, at no extra
    // cost; those of an arc in progress are sampled at other times.)
    if along
        && report.converged()
        && report.iterations == 0
        && setup.problem.arcs[0]
            .gravity()
            .flow()
            .is_some_and(|f| f.seen_from_inside())
        && off_reference(&setup.problem, &z).is_some_and(|d| d < REFERENCE_TOLERANCE)
    {
        return (z, report);
    }
    for _ in 0..MAX_RADIUS_UPDATES {
        if !report.converged() {
            break;
        }
        let change = if along {
            let old: Vec<ArcGravity> = setup
                .problem
                .arcs
                .iter()
                .map(|a| a.gravity().clone())
                .collect();
            let new = refine_gravity(&setup.problem, &z, &setup.scales, &old);
            let change = gravity_change(&new, &old, &setup.problem.durations(&z));
            for (a, g) in setup.problem.arcs.iter_mut().zip(new) {
                a.set_gravity(g);
            }
            if change == 0.0 {
                // Every arc kept its model: z solves it already.
                break;
            }
            change
        } else {
            // One frequency per arc from its time-averaged radius.
            let radii = mean_radii(&setup.problem, &z);
            let change = radii
                .iter()
                .zip(setup.problem.arcs.iter())
                .map(|(r, a)| (r.powf(-1.5) / a.gravity().first() - 1.0).abs())
                .fold(0.0, f64::max);
            for (a, r) in setup.problem.arcs.iter_mut().zip(&radii) {
                a.set_omega(r.powf(-1.5));
            }
            change
        };
        let (z2, r2) = newton::solve(&setup.problem, z.clone(), tol, maxit);
        let (its, ms) = (report.iterations, report.wall_ms);
        z = z2;
        report = NewtonReport {
            iterations: its + r2.iterations,
            wall_ms: ms + r2.wall_ms,
            ..r2
        };
        if change < REFERENCE_TOLERANCE {
            break;
        }
    }
    (z, report)
}

/// The out-of-reach error of a solution whose last burn runs past its propellant limit
/// ([`newton::Termination::PropellantLimit`]).
fn out_of_reach(input: &VacuumInput, setup: &VacuumSetup, z: &DVector<f64>) -> PlanError {
    let pb = &setup.problem;
    let k = pb.arcs.len() - 1;
    let d = pb.durations(z)[k];
    let (max, mass) = match &pb.arcs[k] {
        Arc::Burn {
            duration: Duration::Free { max },
            thrust,
            ..
        } => (*max, thrust.mass(*max) - thrust.mass(d)),
        _ => (d, 0.0),
    };
    let name = setup.arc_segments[k]
        .map(|s| input.vehicle.segments[s].name.clone())
        .unwrap_or_default();
    PlanError::OutOfReach {
        name,
        needed_s: setup.scales.time_s(d),
        available_s: setup.scales.time_s(max),
        shortfall_kg: mass,
    }
}

/// A kind `Elements` target by continuation: first the four-constraint problem (five if
/// the node is fixed) with the same insertion radius, eccentricity and inclination, whose
/// solution seeds the general problem (costate, durations, the per-arc radii; the
/// multipliers by least squares, [`Problem::shoot`]).
fn solve_elements(input: &VacuumInput, start: &VacuumStart) -> Result<VacuumPlan, PlanError> {
    use crate::mission::{OrbitElement, TargetKind};
    let mut seed_input = input.clone();
    let fixes_node = input.target.elements.contains(&OrbitElement::Raan);
    seed_input.target.kind = if fixes_node {
        TargetKind::Five
    } else {
        TargetKind::Four
    };
    // The seed's perigee insertion may need more propellant than the target itself: then
    // it is solved with the last burn's load raised by a fifth (it only seeds the costate,
    // the durations and the gravity model).
    let seed = match solve_cold(&seed_input, start) {
        Err(PlanError::OutOfReach { .. }) => {
            if let Some(last) = seed_input.vehicle.segments.last_mut() {
                last.propellant_kg *= 1.2;
            }
            solve_cold(&seed_input, start)?
        }
        other => other?,
    };
    let mut full = setup(input, start, input.options.coast)?;
    for (a, b) in full.problem.arcs.iter_mut().zip(&seed.setup.problem.arcs) {
        a.set_gravity(b.gravity().clone());
    }
    let durations = seed.setup.problem.durations(&seed.z);
    let (_, p0) = seed.setup.problem.arc_start(&seed.z, 0);
    let z0 = full
        .problem
        .shoot(&p0, &durations)
        .map_err(|_| PlanError::NotConverged {
            termination: newton::Termination::PropagationFailed,
            iterations: 0,
            residual: f64::NAN,
            tolerance: input.options.tolerance,
            attempts: seed.attempts + 1,
        })?;
    let (z, report) = newton_with_references(&mut full, z0, &input.options);
    if report.termination == newton::Termination::PropellantLimit {
        return Err(out_of_reach(input, &full, &z));
    }
    if !report.converged() {
        return Err(PlanError::NotConverged {
            termination: report.termination,
            iterations: report.iterations,
            residual: report.residual_norm,
            tolerance: input.options.tolerance,
            attempts: seed.attempts + 1,
        });
    }
    let report = NewtonReport {
        iterations: report.iterations + seed.report.iterations,
        wall_ms: report.wall_ms + seed.report.wall_ms,
        ..report
    };
    Ok(VacuumPlan {
        setup: full,
        z,
        report,
        attempts: seed.attempts + 1,
    })
}

/// Solve from an explicit initial z (a warm start, e.g. the previous guidance cycle).
pub fn solve_from(
    mut setup: VacuumSetup,
    z0: DVector<f64>,
    options: &VacuumOptions,
) -> (VacuumPlan, bool) {
    let (z, report) = newton_with_references(&mut setup, z0, options);
    let ok = report.converged();
    (
        VacuumPlan {
            setup,
            z,
            report,
            attempts: 1,
        },
        ok,
    )
}

/// Solve from the input alone: the guess ladder of [`guess`]; if the sequence has a
/// coast and no rung converges, the burn-burn problem is solved first and its primer
/// seeds the ladder again (continuation from the problem without the coast).
pub fn solve_cold(input: &VacuumInput, start: &VacuumStart) -> Result<VacuumPlan, PlanError> {
    if input.target.kind == crate::mission::TargetKind::Elements {
        return solve_elements(input, start);
    }
    let base = setup(input, start, input.options.coast)?;
    let tol = input.options.tolerance;
    let mut attempts = 0;
    let mut best: Option<NewtonReport> = None;
    let mut reach: Option<PlanError> = None;
    let mut try_z = |z0: DVector<f64>, attempts: &mut usize, best: &mut Option<NewtonReport>| {
        *attempts += 1;
        let mut s = base.clone();
        let (z, report) = newton_with_references(&mut s, z0, &input.options);
        if report.converged() {
            return Some((s, z, report));
        }
        if report.termination == newton::Termination::PropellantLimit && reach.is_none() {
            reach = Some(out_of_reach(input, &s, &z));
        }
        if best
            .as_ref()
            .is_none_or(|b| report.residual_norm < b.residual_norm)
        {
            *best = Some(report);
        }
        None
    };
    for th in guess::ELEVATION_LADDER_DEG {
        if let Some(z0) = guess::guess(&base.problem, th.to_radians()) {
            if let Some((setup, z, report)) = try_z(z0, &mut attempts, &mut best) {
                return Ok(VacuumPlan {
                    setup,
                    z,
                    report,
                    attempts,
                });
            }
        }
    }
    if let Some(e) = reach {
        return Err(e);
    }
    let b = best.unwrap_or(NewtonReport {
        termination: newton::Termination::PropagationFailed,
        iterations: 0,
        residual_norm: f64::NAN,
        wall_ms: 0.0,
        history: vec![],
    });
    Err(PlanError::NotConverged {
        termination: b.termination,
        iterations: b.iterations,
        residual: b.residual_norm,
        tolerance: tol,
        attempts,
    })
}
