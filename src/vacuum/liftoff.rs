//! The lift-off initial guess of Sec. 7.3: a vacuum optimal ascent with the atmospheric
//! stage's propulsion from the pad to a state (r_1, v_1, gamma_1, i), solved by the same
//! multiple-shooting machinery with the general terminal conditions
//! (|r| = r_1, |V| = v_1, flight-path angle gamma_1, inclination i; free final time).
//! Its state history is the initial guess of the atmospheric solvers, its end the first
//! x(tau_1) of the junction iteration (Sec. 5.1).

use super::burn::State;
use super::elements_target::ElementConstraint;
use super::gravity::ArcGravity;
use super::guess;
use super::input::VacuumInput;
use super::newton;
use super::quadrature::Milne;
use super::shooting::{Arc, Duration, Problem};
use super::terminal::TerminalTarget;
use super::thrust::BurnThrust;
use crate::mission::{CoastMethod, JunctionGuess, OrbitElement, TargetKind};
use crate::model::units::Scales;
use nalgebra::{DVector, Vector3};

/// Primer elevations (deg above the start horizontal) tried in turn: a lift-off primer
/// points far above the horizontal.
pub const LIFTOFF_ELEVATION_LADDER_DEG: [f64; 5] = [60.0, 45.0, 75.0, 30.0, 85.0];

/// The default (r_1, v_1, gamma_1, i) when a mission gives no `[guess]`: derived from the
/// vehicle by a quick pitch-program flight ([`super::pitch_program`]), the target's
/// inclination.
pub fn default_guess(input: &VacuumInput) -> JunctionGuess {
    super::pitch_program::derived_guess(input)
}

/// The plane the lift-off guess starts in (step 1 of [`guess`]): one of the two planes
/// of inclination i through the pad, the ascending pass (launch azimuth of Eq. 3.9) or the
/// descending pass (Eq. 3.10).
///
/// - The mission's target fixes the node Omega* (five constraints, or `Elements` with
///   `Raan`): the pass whose node is nearer Omega*. The target plane itself crosses the
///   pad's latitude once northbound and once southbound, and the insertion, not far
///   downrange, is on the crossing near the pad. The other pass's node is pi - 2a further
///   round ([`guess::planes_through`]; 126 deg for i = 47 deg from latitude 28.5 deg): from
///   a guess there the cold vacuum solve of the junction iteration (Sec. 5.1) has to turn
///   the plane round, and fails (Mission 2, guesses 5 and 7 of Table 7.3, before this
///   rule).
/// - Otherwise the node is free and both passes lead to optima (Missions 1 and 3,
///   Tables 7.2 and 7.4): the pass the mission asks for with `target.descending` (Eqs.
///   3.9-3.10), the pass whose launch azimuth also fixes the guidance frame Y_G of the
///   plan and the truth model. (The nearest-normal rule of
///   [`guess::target_plane_normal`] ties from the pad, because the pad's angular momentum
///   lies in its meridian plane and the two planes are mirror images across it, so
///   rounding picked the pass guess by guess: guesses 5 and 7 of Table 7.2 ended
///   southbound, and the closed-loop flight from guess 5 of Table 7.5 found the
///   southbound optimum, 27 kg heavier. It remains the fallback where no plane of
///   inclination i passes through the pad.)
pub fn guess_plane(input: &VacuumInput, problem: &Problem) -> Vector3<f64> {
    let t = &input.target;
    let fixes_node = match t.kind {
        TargetKind::Five => true,
        TargetKind::Elements => t.elements.contains(&OrbitElement::Raan),
        TargetKind::Four => false,
    };
    let r0 = Vector3::new(problem.x0[0], problem.x0[1], problem.x0[2]);
    let planes = guess::planes_through(&r0, problem.target.inclination_rad);
    match (fixes_node, t.raan_deg, planes) {
        (true, Some(raan_deg), Some(planes)) => {
            let off = |n: &Vector3<f64>| {
                let d = guess::node_of_normal(n) - raan_deg.to_radians();
                d.sin().atan2(d.cos()).abs()
            };
            let [asc, desc] = planes;
            if off(&desc) < off(&asc) {
                desc
            } else {
                asc
            }
        }
        (_, _, Some([asc, desc])) if !fixes_node => {
            let wanted = if t.descending { desc } else { asc };
            // Where the old rule already lands on that pass (or the passes coincide, as
            // for i = latitude), its normal as it was.
            let nearest = guess::target_plane_normal(problem);
            if (nearest - wanted).norm() < 1e-6 {
                nearest
            } else {
                wanted
            }
        }
        _ => guess::target_plane_normal(problem),
    }
}

/// A solved lift-off vacuum guess.
#[derive(Debug, Clone, PartialEq)]
pub struct LiftoffSolution {
    pub problem: Problem,
    pub z: DVector<f64>,
    pub report: newton::NewtonReport,
}

impl LiftoffSolution {
    /// State (nondimensional) at fraction `s` in [0, 1] of the powered flight.
    pub fn state_at_fraction(&self, s: f64) -> State {
        let durs = self.problem.durations(&self.z);
        let total: f64 = durs.iter().sum();
        let mut t = s.clamp(0.0, 1.0) * total;
        for (k, d) in durs.iter().enumerate() {
            if t <= *d || k + 1 == durs.len() {
                let (x, p) = self.problem.arc_start(&self.z, k);
                return self
                    .problem
                    .propagate_arc(k, &x, &p, t.min(*d))
                    .map(|e| e.x)
                    .unwrap_or(x);
            }
            t -= d;
        }
        self.problem.x0
    }

    /// Total powered time (nondimensional).
    pub fn duration(&self) -> f64 {
        self.problem.durations(&self.z).iter().sum()
    }
}

/// Solve the lift-off vacuum problem for `g` (one reference radius: the mean of the pad
/// radius and r_1).
pub fn solve(
    input: &VacuumInput,
    g: &JunctionGuess,
) -> Result<LiftoffSolution, super::plan::PlanError> {
    let sc = Scales::new(&input.planet);
    let veh = &input.vehicle;
    let r0 = sc.pos_nd(&input.site.position_m(&input.planet));
    let v0 = sc.vel_nd(&input.site.velocity_mps(&input.planet));
    let r1 = sc.len_nd(input.planet.radius_m + g.r1_km * 1e3);
    let omega = (0.5 * (r0.norm() + r1)).powf(-1.5);
    let atm: Vec<usize> = (0..veh.segments.len())
        .filter(|&k| veh.segments[k].atmospheric)
        .collect();
    let mut arcs = Vec::new();
    let mut mass = veh.liftoff_mass_kg;
    for (j, &k) in atm.iter().enumerate() {
        let seg = &veh.segments[k];
        let thrust = BurnThrust {
            force_kg: seg.vacuum_thrust_n / sc.accel_mps2,
            flow_kg: sc.mass_flow_nd(seg.mass_flow_kg_s),
            mass0_kg: mass,
            accel_max: veh.limits.max_axial_accel_mps2.map(|a| sc.accel_nd(a)),
            min_throttle: veh.limits.min,
        };
        let t = thrust.time_to_burn(seg.propellant_kg).unwrap_or(0.0);
        let duration = if j + 1 == atm.len() {
            Duration::Free { max: t }
        } else {
            Duration::Fixed(t)
        };
        arcs.push(Arc::Burn {
            thrust,
            duration,
            gravity: ArcGravity::uniform(omega),
        });
        mass = thrust.mass(t) - seg.jettison_kg;
    }
    let i = g.inclination_deg.to_radians();
    let set = vec![
        ElementConstraint::Radius(r1),
        ElementConstraint::Speed(sc.speed_nd(g.v1_mps)),
        ElementConstraint::FlightPathAngle(g.gamma1_deg.to_radians()),
        ElementConstraint::Inclination(i),
    ];
    let problem = Problem {
        x0: State::new(r0.x, r0.y, r0.z, v0.x, v0.y, v0.z),
        arcs,
        target: TerminalTarget::elements(r1, 0.0, i, None, set),
        rule: Milne::new(input.options.milne_panels),
        coast_method: CoastMethod::Universal,
    };
    problem.validate()?;
    let plane = guess_plane(input, &problem);
    let mut best: Option<newton::NewtonReport> = None;
    for th in LIFTOFF_ELEVATION_LADDER_DEG {
        let Some(z0) = guess::guess_in_plane(&problem, &plane, th.to_radians()) else {
            continue;
        };
        let (z, report) = newton::solve(
            &problem,
            z0,
            input.options.tolerance,
            input.options.max_iterations,
        );
        if report.converged() {
            return Ok(LiftoffSolution { problem, z, report });
        }
        if best
            .as_ref()
            .is_none_or(|b| report.residual_norm < b.residual_norm)
        {
            best = Some(report);
        }
    }
    let b = best.unwrap_or(newton::NewtonReport {
        termination: newton::Termination::PropagationFailed,
        iterations: 0,
        residual_norm: f64::NAN,
        wall_ms: 0.0,
        history: vec![],
    });
    Err(super::plan::PlanError::NotConverged {
        termination: b.termination,
        iterations: b.iterations,
        residual: b.residual_norm,
        tolerance: input.options.tolerance,
        attempts: LIFTOFF_ELEVATION_LADDER_DEG.len(),
    })
}
