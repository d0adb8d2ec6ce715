//! From a mission to a solved vacuum plan: SI inputs converted once through
//! [`crate::model::units::Scales`], the arc sequence built from the vehicle's segments, the
//! initial guess ladder of [`super::guess`], and the Newton solve of [`super::newton`].

use super::burn::State;
use super::guess;
use super::newton::{self, NewtonReport};
use super::quadrature::Milne;
use super::shooting::{Arc, Duration, Problem};
use super::terminal::TerminalTarget;
use super::thrust::BurnThrust;
use crate::mission::{GravityReference, Mission};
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
    /// Reference radius behind omega (m), per arc.
    pub reference_radius_m: Vec<f64>,
}

/// Build the arc sequence: the remaining fixed burns, an optimal coast before the last
/// (free) burn if the mission asks for one, then the last burn.
pub fn setup(
    mission: &Mission,
    start: &VacuumStart,
    coast: bool,
) -> Result<VacuumSetup, PlanError> {
    let scales = Scales::new(&mission.planet);
    let veh = &mission.vehicle;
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
        if k == last {
            if coast && !arcs.is_empty() {
                arcs.push(Arc::Coast { omega: 1.0 });
                arc_segments.push(None);
            }
            arcs.push(Arc::Burn {
                thrust,
                duration: Duration::Free { max: t },
                omega: 1.0,
            });
        } else {
            arcs.push(Arc::Burn {
                thrust,
                duration: Duration::Fixed(t),
                omega: 1.0,
            });
            mass = thrust.mass(t) - seg.jettison_kg;
        }
        arc_segments.push(Some(k));
    }
    let target = &mission.target;
    let r_star = scales.len_nd(target.insertion_radius_m(&mission.planet));
    let r0 = scales.pos_nd(&start.position_m);
    let r_bar = match mission.vacuum.gravity_reference {
        GravityReference::Mean | GravityReference::PerArc => 0.5 * (r0.norm() + r_star),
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
        rule: Milne::new(mission.vacuum.milne_panels),
        coast_method: mission.vacuum.coast_method,
    };
    problem.validate()?;
    let reference_radius_m = vec![scales.len_m(r_bar); problem.arcs.len()];
    Ok(VacuumSetup {
        scales,
        problem,
        start: start.clone(),
        arc_segments,
        reference_radius_m,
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

/// Most re-solves of the per-arc reference radii.
pub const MAX_RADIUS_UPDATES: usize = 12;

/// Newton from z0; with [`GravityReference::PerArc`], then re-solve with each arc's
/// Schuler frequency set from its mean radius until the radii change by less than 1e-10
/// (relative). The report sums the Newton iterations of every re-solve.
pub fn newton_with_references(
    setup: &mut VacuumSetup,
    z0: DVector<f64>,
    mission: &Mission,
) -> (DVector<f64>, NewtonReport) {
    let (tol, maxit) = (mission.vacuum.tolerance, mission.vacuum.max_iterations);
    let (mut z, mut report) = newton::solve(&setup.problem, z0, tol, maxit);
    if mission.vacuum.gravity_reference != GravityReference::PerArc {
        return (z, report);
    }
    for _ in 0..MAX_RADIUS_UPDATES {
        if !report.converged() {
            break;
        }
        let radii = mean_radii(&setup.problem, &z);
        let change = radii
            .iter()
            .zip(setup.problem.arcs.iter())
            .map(|(r, a)| (r.powf(-1.5) / a.omega() - 1.0).abs())
            .fold(0.0, f64::max);
        for (a, r) in setup.problem.arcs.iter_mut().zip(&radii) {
            a.set_omega(r.powf(-1.5));
        }
        setup.reference_radius_m = radii.iter().map(|&r| setup.scales.len_m(r)).collect();
        let (z2, r2) = newton::solve(&setup.problem, z.clone(), tol, maxit);
        let (its, ms) = (report.iterations, report.wall_ms);
        z = z2;
        report = NewtonReport {
            iterations: its + r2.iterations,
            wall_ms: ms + r2.wall_ms,
            ..r2
        };
        if change < 1e-10 {
            break;
        }
    }
    (z, report)
}

/// A kind `Elements` target by continuation: first the four-constraint problem (five if
/// the node is fixed) with the same insertion radius, eccentricity and inclination, whose
/// solution seeds the general problem (costate, durations, the per-arc radii; the
/// multipliers by least squares, [`Problem::shoot`]).
fn solve_elements(mission: &Mission, start: &VacuumStart) -> Result<VacuumPlan, PlanError> {
    use crate::mission::{OrbitElement, TargetKind};
    let mut seed_mission = mission.clone();
    let fixes_node = mission.target.elements.contains(&OrbitElement::Raan);
    seed_mission.target.kind = if fixes_node {
        TargetKind::Five
    } else {
        TargetKind::Four
    };
    let seed = solve_cold(&seed_mission, start)?;
    let mut full = setup(mission, start, mission.vacuum.coast)?;
    for (a, b) in full.problem.arcs.iter_mut().zip(&seed.setup.problem.arcs) {
        a.set_omega(b.omega());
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
            tolerance: mission.vacuum.tolerance,
            attempts: seed.attempts + 1,
        })?;
    let (z, report) = newton_with_references(&mut full, z0, mission);
    if !report.converged() {
        return Err(PlanError::NotConverged {
            termination: report.termination,
            iterations: report.iterations,
            residual: report.residual_norm,
            tolerance: mission.vacuum.tolerance,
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
    mission: &Mission,
) -> (VacuumPlan, bool) {
    let (z, report) = newton_with_references(&mut setup, z0, mission);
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

/// Solve from the mission alone: the guess ladder of [`guess`]; if the sequence has a
/// coast and no rung converges, the burn-burn problem is solved first and its primer
/// seeds the ladder again (continuation from the problem without the coast).
pub fn solve_cold(mission: &Mission, start: &VacuumStart) -> Result<VacuumPlan, PlanError> {
    if mission.target.kind == crate::mission::TargetKind::Elements {
        return solve_elements(mission, start);
    }
    let base = setup(mission, start, mission.vacuum.coast)?;
    let tol = mission.vacuum.tolerance;
    let mut attempts = 0;
    let mut best: Option<NewtonReport> = None;
    let try_z = |z0: DVector<f64>, attempts: &mut usize, best: &mut Option<NewtonReport>| {
        *attempts += 1;
        let mut s = base.clone();
        let (z, report) = newton_with_references(&mut s, z0, mission);
        if report.converged() {
            return Some((s, z, report));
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
