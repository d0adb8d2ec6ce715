//! The junction of the atmospheric and vacuum portions, Sec. 5.1: a fixed-point iteration
//! on the state at tau_1.
//!
//! 1. From x(tau_1)^(k) the vacuum solver (AMS) returns p(tau_1)^(k) (the costate at the
//!    start of its first arc).
//! 2. The atmospheric solver (FD or FPI) solves the TPBVP with x(0) = x0 (Eq. 5.3) and
//!    p(tau_1) = p(tau_1)^(k) (Eq. 5.4); its x_N is the new x~(tau_1).
//! 3. Stop when |x~ - x^(k)| <= delta, else x^(k+1) = eps x~ + (1 - eps) x^(k) (Eq. 5.1).
//!
//! At convergence state and costate are continuous at tau_1. Each step warm-starts both
//! solvers from the previous one; with `endo.fpi_acceleration` the FPI solves are inexact
//! until the last ([`FPI_REDUCTION`]) and hand their stored nodal Jacobians and outer
//! Anderson differences on ([`FpiWorkspace`]). The first x(tau_1) and the atmospheric profile come
//! from the lift-off vacuum guess of Sec. 7.3 ([`crate::vacuum::liftoff`]), its time
//! rescaled onto [0, tau_1]; the first costate profile is the vacuum costate (Eq. 5.66)
//! run back from p(tau_1).

pub mod accel;
pub mod homotopy;
pub mod input;
pub mod node_continuation;
pub mod sampling;
mod start;
pub mod throttle;

use crate::endo::bvp::{join, split, Boundary, Half, Y};
use crate::endo::fd::{solve_fd, solve_fd_carried, FdCarry, FdOptions};
use crate::endo::fpi::{solve_fpi_with, FpiOptions, FpiWorkspace};
use crate::endo::problem::{EndoModel, EndoModelError, ThrustHistory};
use crate::endo::EndoError;
use crate::mission::{EndoSolver, Mission, StartState};
use crate::model::frames::FrameError;
use crate::model::vehicle::Vehicle;
use crate::solver::{diagnostics, Reported, SolveReport, Termination};
use crate::truth::TruthError;
use crate::vacuum::costate;
use crate::vacuum::plan::{self as vplan, VacuumPlan};
use homotopy::ContinuationError;
pub use input::JunctionInput;
use nalgebra::Vector3;
use serde::Serialize;
use std::time::Instant;

/// Inexact FPI solves inside the junction (with `endo.fpi_acceleration`; not in the
/// dissertation): each atmospheric solve is one step of the junction's own fixed-point
/// iteration, so solving it far more finely than x(tau_1) still moves is wasted work.
/// Junction iteration k > 0 solves to FPI_REDUCTION times the last jump (Eq. 5.13 sum,
/// at least the mission's outer tolerance), iteration 0 until the outer residual has
/// fallen by this factor; the solve whose jump meets the tolerance is repeated tight
/// unless it already was. 0.1 measured best among 0.01-0.3 on Missions 3-5 (q-limit on
/// and off, fewest right-hand sides).
pub const FPI_REDUCTION: f64 = 0.1;

/// The same for FD (not in the dissertation): junction iteration k > 0 stops Newton once
/// |E|_inf and the last correction are below FD_REDUCTION times the last jump (at least
/// the defaults of [`FdOptions`]); the solve whose jump meets the tolerance is repeated
/// tight unless it already was. The first solve (no jump known) is tight. Newton's
/// quadratic convergence makes the saving about one iteration in four.
pub const FD_REDUCTION: f64 = 1e-2;
/// A warm-started junction iteration (in flight, a throttle update) solves tight once its
/// jump is below this many tolerances (see `plan_leg`).
pub const TIGHT_AHEAD: f64 = 10.0;

/// How finely one junction iteration solves the FPI (or FD) problem ([`FPI_REDUCTION`],
/// [`FD_REDUCTION`]).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Accuracy {
    /// To the mission's outer tolerance.
    Tight,
    /// Until the outer residual falls by [`FPI_REDUCTION`] (no jump known yet).
    Relative,
    /// To [`FPI_REDUCTION`] times the last junction jump.
    Jump(f64),
}

/// Settings of the junction iteration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JunctionOptions {
    /// eps of Eq. 5.1, in (0, 1].
    pub relaxation: f64,
    /// delta: largest |x~(tau_1) - x(tau_1)| (nondimensional, Euclidean) at convergence.
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Anderson depth of [`crate::junction::accel`]; 0 is the plain Eq. 5.1.
    pub anderson_depth: usize,
    /// Least residual tolerance of the atmospheric solves (FD |E|_inf and correction, FPI
    /// outer residual; nondimensional): 0 (default) leaves the solvers' own. A plan that
    /// is an intermediate iterate of an outer fixed point (the throttle updates of
    /// [`crate::junction::throttle`]) needs its atmospheric solves no finer than a fraction
    /// of its loose junction tolerance.
    pub endo_floor: f64,
}

impl JunctionOptions {
    /// The mission's `[endo]` junction settings.
    pub fn from_mission(mission: &Mission) -> Self {
        let e = &mission.endo;
        Self {
            relaxation: e.junction_relaxation,
            tolerance: e.junction_tolerance,
            max_iterations: Self::default().max_iterations,
            anderson_depth: e.junction_anderson_depth,
            endo_floor: 0.0,
        }
    }
}

/// The FPI settings of a mission: [`FpiOptions::default`] with `endo.fpi_acceleration`
/// (the project's accelerations, plus nodal starts from the previous junction
/// iteration's profile), else [`FpiOptions::dissertation`] (Sec. 5.2.5); the algorithm
/// and the relaxations as `[endo]` says.
pub fn fpi_options(endo: &crate::mission::EndoOptions) -> FpiOptions {
    use crate::endo::relax::Relaxation;
    use crate::mission::RelaxationChoice as R;
    let d = if endo.fpi_acceleration {
        FpiOptions {
            guess_start: true,
            ..FpiOptions::default()
        }
    } else {
        FpiOptions::dissertation()
    };
    let map = |r: R, dp: Relaxation| match r {
        R::None => Relaxation::None,
        R::DirectProportion => dp,
        R::SpectralRadius => Relaxation::SpectralRadius,
        R::MatrixNorm => Relaxation::MatrixNorm,
        R::FullMatrix => Relaxation::FullMatrix,
    };
    let dp = match d.outer {
        Relaxation::DirectProportion { c } => Relaxation::DirectProportion { c },
        _ => Relaxation::DirectProportion { c: 0.9 },
    };
    FpiOptions {
        algorithm: endo.algorithm,
        inner: map(endo.inner_relaxation, dp),
        outer: map(endo.outer_relaxation, dp),
        ..d
    }
}

impl Default for JunctionOptions {
    fn default() -> Self {
        Self {
            relaxation: 1.0,
            tolerance: 1e-9,
            max_iterations: 60,
            anderson_depth: 4,
            endo_floor: 0.0,
        }
    }
}

/// Where the solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum JunctionError {
    #[error("lift-off guess (vacuum solution to r1, v1, gamma1, i): {0}")]
    Guess(vplan::PlanError),
    #[error("vacuum solver (AMS) at junction iteration {iteration}: {source}")]
    Vacuum {
        iteration: usize,
        source: vplan::PlanError,
    },
    #[error("vacuum solver (AMS) at junction iteration {iteration} did not converge: residual norm {residual:.3e} after {iterations} iterations")]
    VacuumWarm {
        iteration: usize,
        residual: f64,
        iterations: usize,
    },
    #[error("atmospheric solver ({solver}) at junction iteration {iteration}: {source}")]
    Endo {
        solver: &'static str,
        iteration: usize,
        source: EndoError,
    },
    #[error("atmospheric solver ({solver}) at junction iteration {iteration}: {direct}; mesh continuation: {mesh}; aerodynamic continuation: {air}")]
    Continuation {
        solver: &'static str,
        iteration: usize,
        direct: Box<EndoError>,
        mesh: Box<ContinuationError>,
        air: Box<ContinuationError>,
    },
    /// The atmospheric model or a throttle history could not be built.
    #[error("atmospheric model: {0}")]
    Model(#[from] EndoModelError),
    /// The nominal truth flight of the throttle laws ([`throttle`]) failed.
    #[error("atmospheric model: {0}")]
    ThrottleFlight(#[from] TruthError),
    /// No guidance frame for the throttle flight (an unreachable inclination).
    #[error("atmospheric model: {0}")]
    Frame(#[from] FrameError),
    #[error("atmospheric model: re-plan time {t_s:.3} s is not before the end of the atmospheric stage ({tau1_s:.3} s)")]
    ReplanTime { t_s: f64, tau1_s: f64 },
    #[error("atmospheric model: an in-flight re-plan needs the plan being flown as its start")]
    NoFlownPlan,
    /// A re-plan of the throttle fixed point failed at the smallest throttle step.
    #[error("atmospheric model: throttle update {update} (step {step:.4}) failed: {source}")]
    ThrottleUpdate {
        update: usize,
        step: f64,
        source: Box<JunctionError>,
    },
    #[error("atmospheric model: the planned throttle history did not settle in {updates} updates")]
    ThrottleNotSettled { updates: usize },
    /// A dog-leg target ([`node_continuation`]): the cold start failed (`direct`) and the
    /// continuation on the node from the pad plane's did not reach the target's.
    #[error("{direct}; continuation on the node (dog-leg) from the pad plane's {pad_deg:.4} deg to the target's {target_deg:.4} deg stopped at {reached_deg:.4} deg after {plans} plans: {last}")]
    NodeContinuation {
        pad_deg: f64,
        target_deg: f64,
        /// The last node planned (deg).
        reached_deg: f64,
        plans: usize,
        direct: Box<JunctionError>,
        last: Box<JunctionError>,
    },
    #[error("junction iteration (Sec. 5.1) did not converge: |x~(tau_1) - x(tau_1)| = {residual:.3e} after {iterations} iterations (tolerance {tolerance:.1e})")]
    NotConverged {
        residual: f64,
        iterations: usize,
        tolerance: f64,
    },
}

/// A converged ascent from lift-off.
#[derive(Debug, Clone)]
pub struct AscentPlan {
    pub model: EndoModel,
    pub boundary: Boundary,
    /// The atmospheric solution at the nodes tau_i = i h (Eq. 5.5).
    pub nodes: Vec<Y>,
    pub vacuum: VacuumPlan,
    /// The atmospheric solver's work, summed over the junction iterations.
    pub endo_work: SolveReport,
    /// The vacuum solver's (AMS) work, summed over the junction iterations.
    pub vacuum_work: SolveReport,
    /// The junction iteration itself: iterations, the last jump |x~ - x| as residual.
    pub junction_work: SolveReport,
    /// The costate jump |p_endo(tau_1) - p_vac(tau_1)| (zero up to the atmospheric
    /// boundary condition) and state jump at the last iteration.
    pub state_jump: f64,
    /// The junction iteration's last Anderson secant pairs (its final iterate included):
    /// the next in-flight re-plan starts its junction iteration from them.
    pub junction_secants: Vec<crate::junction::accel::SecantPair>,
}

impl AscentPlan {
    /// The atmospheric solution interpolated linearly in time between the nodes at `tau`
    /// (clamped to [tau0, tau_1]).
    pub fn node_at(&self, tau: f64) -> Y {
        let (j, w) = self.boundary.locate(tau);
        self.nodes[j] * (1.0 - w) + self.nodes[j + 1] * w
    }
}

/// The staging times inside the atmospheric phase (every atmospheric segment's burnout
/// but the last, which is tau_1): the nodes the grid must hold ([`Boundary::new`]).
pub fn staging_events(model: &EndoModel) -> Vec<f64> {
    let spans = model.history().spans();
    spans[..spans.len().saturating_sub(1)]
        .iter()
        .map(|s| s.tau_end)
        .collect()
}

fn vacuum_start(model: &EndoModel, vehicle: &Vehicle, x1: &Half) -> StartState {
    let sc = model.scales();
    let first_vac = vehicle.first_vacuum_segment();
    StartState {
        time_s: sc.time_s(model.tau1()),
        position_m: sc.pos_m(&Vector3::new(x1[0], x1[1], x1[2])),
        velocity_mps: sc.vel_mps(&Vector3::new(x1[3], x1[4], x1[5])),
        mass_kg: model.history().mass_after_tau1_kg(),
        segment: first_vac,
        segment_propellant_used_kg: 0.0,
    }
}

/// One run of the mission's atmospheric solver on `model`.
#[allow(clippy::too_many_arguments)]
fn run_solver(
    input: &JunctionInput,
    model: &EndoModel,
    solver: EndoSolver,
    bc: &Boundary,
    guess: &[Y],
    fd: &FdOptions,
    accuracy: Accuracy,
    floor: f64,
    work: &mut FpiWorkspace,
    carry: Option<&mut Option<FdCarry>>,
) -> crate::junction::homotopy::SolveResult {
    let base = input.fpi;
    let (outer_tol, outer_reduction) = match accuracy {
        Accuracy::Tight => (base.outer_tol, 0.0),
        Accuracy::Relative => (base.outer_tol, FPI_REDUCTION),
        Accuracy::Jump(jump) => (base.outer_tol.max(FPI_REDUCTION * jump), 0.0),
    };
    let outer_tol = outer_tol.max(floor);
    let fpi = FpiOptions {
        outer_tol,
        outer_reduction,
        ..base
    };
    let fd = match accuracy {
        Accuracy::Jump(jump) => FdOptions {
            residual_tol: fd.residual_tol.max(FD_REDUCTION * jump),
            step_tol: fd.step_tol.max(FD_REDUCTION * jump),
            ..*fd
        },
        Accuracy::Tight | Accuracy::Relative => *fd,
    };
    let fd = FdOptions {
        residual_tol: fd.residual_tol.max(floor),
        step_tol: fd.step_tol.max(floor),
        ..fd
    };
    match solver {
        EndoSolver::Fd => {
            let t = Instant::now();
            let out = match carry {
                Some(c) => solve_fd_carried(model, bc, guess, &fd, c),
                None => solve_fd(model, bc, guess, &fd),
            };
            let observer = diagnostics();
            match &out {
                Ok((_, r)) => observer.event(
                    "fd",
                    format_args!(
                        "n {} s {}: {} its, {} halvings, {} rhs, {} jac, {:.2} ms",
                        bc.n,
                        model.aero_scale(),
                        r.iterations,
                        r.halvings,
                        r.rhs_evaluations,
                        r.jacobian_evaluations,
                        r.wall_ms
                    ),
                ),
                Err(e) => observer.event(
                    "fd",
                    format_args!(
                        "n {} s {}: failed after {:.2} ms: {e}",
                        bc.n,
                        model.aero_scale(),
                        t.elapsed().as_secs_f64() * 1e3
                    ),
                ),
            }
            out.map(|(y, r)| (y, r.solve_report()))
                .map_err(EndoError::from)
        }
        EndoSolver::Fpi => solve_fpi_with(model, bc, guess, &fpi, work)
            .map(|(y, r)| {
                let k = &r.first_costate_sweep;
                diagnostics().event(
                    "fpi",
                    format_args!(
                        "{} outer iterations, inner {} + {}, {} nodes by the full-matrix \
                         fallback, {} Anderson restarts; first costate sweep K max {} min {} \
                         avg {:.1}; {} rhs {} jac; {:.0} ms",
                        r.outer_iterations,
                        r.inner_state_iterations,
                        r.inner_costate_iterations,
                        r.newton_nodes,
                        r.anderson_restarts,
                        k.k_max,
                        k.k_min,
                        k.k_avg,
                        r.rhs_evaluations,
                        r.jacobian_evaluations,
                        r.wall_ms
                    ),
                );
                (y, r.solve_report())
            })
            .map_err(EndoError::from),
    }
}

/// Consecutive stalled FD iterations (accepted step below [`crate::endo::fd::STALL_LAMBDA`])
/// after which the direct FD solve from the cold start gives up for the continuations.
/// From the lift-off vacuum guess a direct solve that fails stalls first (Mission 3 at
/// 185.2 km: |E|_inf stuck at 1.26-1.42 from iteration 4 with steps 1/64 ... 1/2048, line
/// search failure at 20 without the limit; with it the solve stops at iteration 9, and
/// with [`crate::endo::fd::STALL_LAMBDA`] = 1/64 it stopped at 11, a third of the whole
/// q-limited plan's work); the direct solves that converge (the 12 Table 6.9-6.11 cases,
/// the Ch. 7 robustness matrices, whose pinned counts did not move when STALL_LAMBDA went
/// from 1/64 to 1/32) have no three stalled iterations in a row.
pub const COLD_START_MAX_STALLED: usize = 3;

/// The atmospheric solve of one junction iteration: directly from `guess` (FD with
/// `direct_fd`), and where that fails and `endo.aero_continuation` is on, by the
/// continuation of [`crate::junction::homotopy`] from the same guess (FD with the default
/// options). FPI solves to `accuracy` and starts from (and updates) `work`; the direct FD
/// solve starts from (and updates) the blocks `carry` of the last direct solve on this
/// model (the continuations run without).
#[allow(clippy::too_many_arguments)]
fn solve_endo(
    input: &JunctionInput,
    model: &EndoModel,
    solver: EndoSolver,
    bc: &Boundary,
    guess: &[Y],
    iteration: usize,
    direct_fd: &FdOptions,
    accuracy: Accuracy,
    floor: f64,
    work: &mut FpiWorkspace,
    carry: &mut Option<FdCarry>,
) -> Result<(Vec<Y>, SolveReport), JunctionError> {
    let fd = FdOptions::default();
    let name = solver.name();
    match run_solver(
        input,
        model,
        solver,
        bc,
        guess,
        direct_fd,
        accuracy,
        floor,
        work,
        Some(carry),
    ) {
        Ok(done) => Ok(done),
        Err(direct) if input.aero_continuation => {
            let mesh = crate::junction::homotopy::continue_in_mesh(model, bc, guess, |m, b, g| {
                run_solver(input, m, solver, b, g, &fd, accuracy, floor, work, None)
            });
            let mesh_error = match mesh {
                Ok(done) => return Ok(done),
                Err(e) => e,
            };
            diagnostics().event(
                "continuation",
                format_args!("mesh continuation after \"{direct}\": {mesh_error}"),
            );
            let (result, record) =
                crate::junction::homotopy::continue_in_air(model, bc, guess, |m, b, g| {
                    run_solver(input, m, solver, b, g, &fd, accuracy, floor, work, None)
                });
            diagnostics().event(
                "continuation",
                format_args!("continuation after \"{direct}\": {:?}", record.path),
            );
            result.map_err(|air| JunctionError::Continuation {
                solver: name,
                iteration,
                direct: Box::new(direct),
                mesh: Box::new(mesh_error),
                air: Box::new(air),
            })
        }
        Err(source) => Err(JunctionError::Endo {
            solver: name,
            iteration,
            source,
        }),
    }
}

/// Plan the whole ascent from lift-off with the mission's atmospheric solver, at the
/// full-throttle (prescribed) throttle history; a dog-leg target whose cold start fails
/// is continued in its node ([`node_continuation`]).
pub fn plan_from_liftoff(
    input: &JunctionInput,
    opts: &JunctionOptions,
) -> Result<AscentPlan, JunctionError> {
    let (history, _) = ThrustHistory::full_throttle(&input.endo)?;
    match plan_with_history(input, history.clone(), opts, None) {
        Ok(plan) => Ok(plan),
        Err(direct) => node_continuation::rescue(input, opts, &history, direct),
    }
}

/// Plan with a given throttle history, optionally warm-started from a previous plan.
pub fn plan_with_history(
    input: &JunctionInput,
    history: ThrustHistory,
    opts: &JunctionOptions,
    warm: Option<&AscentPlan>,
) -> Result<AscentPlan, JunctionError> {
    plan_leg(input, history, opts, warm, None)
}

/// Where an in-flight re-plan starts (Sec. 6.3: guidance re-solves the rest of the ascent
/// from the current state): nondimensional time tau0 in (0, tau_1) and state x(tau0).
#[derive(Debug, Clone, PartialEq)]
pub struct InFlightStart {
    pub tau0: f64,
    pub x0: Half,
}

/// Re-plan the rest of the ascent from an in-flight state with a given (re-based, see
/// [`ThrustHistory::rebased`]) throttle history, warm-started from the plan being flown.
pub fn plan_in_flight(
    input: &JunctionInput,
    history: ThrustHistory,
    opts: &JunctionOptions,
    flown: &AscentPlan,
    start: &InFlightStart,
) -> Result<AscentPlan, JunctionError> {
    plan_leg(input, history, opts, Some(flown), Some(start))
}

/// Fewest grid intervals of an in-flight re-plan.
pub const MIN_INFLIGHT_NODES: usize = 10;

/// The junction iteration of Sec. 5.1 on [tau0, tau_1]: from lift-off (`start` None,
/// tau0 = 0, x0 the pad) or from an in-flight state, which needs `warm` (the plan being
/// flown; its nodes, interpolated in time onto the new grid, start the solver). In flight
/// the grid keeps the mission's step: n = max(N (tau_1 - tau0) / tau_1, 10).
///
/// Each iteration k: the vacuum solver from x(tau_1)^(k) ([`vacuum_step`], step 1), the
/// atmospheric TPBVP with x(tau0) = x0 (Eq. 5.3) and p(tau_1) from the vacuum solution
/// (Eq. 5.4, step 2; [`solve_endo`] at the [`accuracy`] of this iteration), the jump
/// |x~(tau_1) - x(tau_1)^(k)| against delta (step 3), and the next x(tau_1) by Eq. 5.1,
/// Anderson-accelerated.
fn plan_leg(
    input: &JunctionInput,
    history: ThrustHistory,
    opts: &JunctionOptions,
    warm: Option<&AscentPlan>,
    start: Option<&InFlightStart>,
) -> Result<AscentPlan, JunctionError> {
    let t_start = Instant::now();
    let leg = Leg::new(input, history, start)?;
    let (tau0, tau1, n, x0) = (leg.tau0, leg.model.tau1(), leg.n, leg.x0);
    let model = leg.model;
    let solver = input.solver;
    let grid = Boundary::new(tau0, tau1, n, x0, Half::zeros(), &staging_events(&model));
    // The solvers' grid: the throttle's impulse over each of its intervals is exact.
    let model = model.on_grid(&grid);
    let first = start::first_iterate(input, &model, &grid, warm, start)?;
    let (mut x1, mut profile, mut vac) = (first.x1, Some(first.profile), first.vacuum);
    let mut endo_work = SolveReport::new(solver.name());
    let mut vac_work = SolveReport::new("ams");
    let mut first_profile_costate_pending = warm.is_none();
    // A warm start solved nearly the same junction map (the cycle before in flight, the
    // last throttle update from lift-off): its secant pairs make the first step a
    // quasi-Newton step (dropped if a step makes the jump grow).
    let mut accel = match warm {
        Some(w) => crate::junction::accel::Anderson::seeded(
            opts.anderson_depth,
            opts.relaxation,
            &w.junction_secants,
        ),
        None => crate::junction::accel::Anderson::new(opts.anderson_depth, opts.relaxation),
    };
    let (mut tight, mut last_jump) = (false, None);
    let mut jumps = Vec::new();
    // Carried from one FPI solve to the next (stored nodal G, outer Anderson differences).
    let mut work = FpiWorkspace::default();
    // The FD blocks of the last direct solve: the next iteration changes only p(tau_1)
    // (`solve_fd_carried`).
    let mut fd_carry = None;
    for k in 0..opts.max_iterations {
        // Step 1 of Sec. 5.1: the vacuum solver from x(tau_1).
        let plan = vacuum_step(input, &model, &x1, vac.take(), k)?;
        vac_work.absorb(&plan.report.solve_report());
        let (_, p1) = plan.setup.problem.arc_start(&plan.z, 0);
        // Step 2: the atmospheric TPBVP with x(tau0) = x0, p(tau_1) = p1.
        let bc = Boundary::new(tau0, tau1, n, x0, p1, &staging_events(&model));
        let mut guess = profile.take().expect("profile");
        if first_profile_costate_pending {
            seed_costates(&mut guess, &x0, &p1, tau1, &bc);
            first_profile_costate_pending = false;
        }
        let accuracy = accuracy(input, tight, last_jump);
        let (nodes, endo_report) = solve_endo(
            input,
            &model,
            solver,
            &bc,
            &guess,
            k,
            &direct_fd_options(warm.is_none() && k == 0),
            accuracy,
            opts.endo_floor,
            &mut work,
            &mut fd_carry,
        )?;
        let (its, res) = (endo_report.iterations, endo_report.residual);
        endo_work.absorb(&endo_report);
        // Step 3: the jump at tau_1.
        let (x1_new, _) = split(nodes.last().expect("nodes"));
        let jump = (x1_new - x1).norm();
        if last_jump.is_some_and(|j| jump > j) {
            accel.drop_prior();
        }
        diagnostics().iteration("junction", k, jump);
        diagnostics().event(
            "junction",
            format_args!(
                "{k}: jump {jump:.3e} endo its {its} res {res:.2e} ams its {}",
                plan.report.iterations
            ),
        );
        let precise = is_precise(input, accuracy, res, opts.endo_floor);
        tight |= jump <= tight_below(opts, warm.is_some());
        last_jump = Some(jump);
        jumps.push(jump);
        if jump <= opts.tolerance && precise {
            let junction_work = SolveReport {
                termination: Termination::Converged,
                iterations: k + 1,
                residual: jump,
                wall_ms: t_start.elapsed().as_secs_f64() * 1e3,
                history: jumps.clone(),
                ..SolveReport::new("junction")
            };
            return Ok(AscentPlan {
                model,
                boundary: bc,
                nodes,
                vacuum: plan,
                endo_work,
                vacuum_work: vac_work,
                junction_work,
                state_jump: jump,
                junction_secants: accel.secant_pairs(&x1, &x1_new),
            });
        }
        // Eq. 5.1, Anderson-accelerated (depth 0: the plain relaxation).
        x1 = accel.next(&x1, &x1_new);
        profile = Some(nodes);
        vac = Some(plan);
        if k + 1 == opts.max_iterations {
            return Err(JunctionError::NotConverged {
                residual: jump,
                iterations: k + 1,
                tolerance: opts.tolerance,
            });
        }
    }
    Err(JunctionError::NotConverged {
        residual: f64::NAN,
        iterations: opts.max_iterations,
        tolerance: opts.tolerance,
    })
}

/// The atmospheric model of one leg and where the leg starts: tau0 and x(tau0) (Eq. 5.3:
/// the pad at lift-off, the flight's state in flight), and the grid's n intervals.
struct Leg {
    model: EndoModel,
    tau0: f64,
    x0: Half,
    n: usize,
}

impl Leg {
    fn new(
        input: &JunctionInput,
        history: ThrustHistory,
        start: Option<&InFlightStart>,
    ) -> Result<Self, JunctionError> {
        let model = EndoModel::new(&input.endo, history)?;
        let tau1 = model.tau1();
        let (tau0, x0) = match start {
            Some(s) => (s.tau0, s.x0),
            None => (0.0, input.endo.x0),
        };
        if !(tau0 >= 0.0 && tau0 < tau1) {
            return Err(JunctionError::ReplanTime {
                t_s: model.scales().time_s(tau0),
                tau1_s: model.scales().time_s(tau1),
            });
        }
        let n = match start {
            Some(_) => ((input.endo.nodes as f64 * (tau1 - tau0) / tau1).round() as usize)
                .max(MIN_INFLIGHT_NODES),
            None => input.endo.nodes,
        };
        Ok(Self { model, tau0, x0, n })
    }
}

/// Step 1 of Sec. 5.1: the vacuum solution (AMS, Sec. 5.3) from x(tau_1)^(k), whose
/// costate at the start of its first arc is the p(tau_1)^(k) of Eq. 5.4. Warm-started
/// from `previous` (the last iteration's solution: its gravity model and unknowns) when
/// there is one, cold (the guess ladder) when there is none or the warm solve fails.
fn vacuum_step(
    input: &JunctionInput,
    model: &EndoModel,
    x1: &Half,
    previous: Option<VacuumPlan>,
    iteration: usize,
) -> Result<VacuumPlan, JunctionError> {
    let failed = |source| JunctionError::Vacuum { iteration, source };
    let start = vacuum_start(model, &input.vacuum.vehicle, x1);
    let Some(prev) = previous else {
        return vplan::solve_cold(&input.vacuum, &start).map_err(failed);
    };
    let mut s = vplan::setup(&input.vacuum, &start, input.vacuum.options.coast).map_err(failed)?;
    for (a, b) in s.problem.arcs.iter_mut().zip(&prev.setup.problem.arcs) {
        a.set_gravity(b.gravity().clone());
    }
    let (p, ok) = vplan::solve_from(s, prev.z.clone(), &input.vacuum.options);
    if ok {
        Ok(p)
    } else {
        vplan::solve_cold(&input.vacuum, &start).map_err(failed)
    }
}

/// The costates of the first profile: the vacuum costate of Eq. 5.66 run back from
/// p(tau_1) = `p1` (Schuler frequency at |r(tau0)|), the states kept.
fn seed_costates(guess: &mut [Y], x0: &Half, p1: &Half, tau1: f64, bc: &Boundary) {
    let w = x0.fixed_rows::<3>(0).norm().powf(-1.5);
    for (i, y) in guess.iter_mut().enumerate() {
        let (x, _) = split(y);
        let t = tau1 * (bc.fraction(i) - 1.0);
        *y = join(&x, &costate::propagate(w, p1, t));
    }
}

/// The direct FD solve's options: the cold start's first solve gives up once it stalls
/// ([`COLD_START_MAX_STALLED`]).
fn direct_fd_options(cold_first: bool) -> FdOptions {
    FdOptions {
        max_stalled_iterations: if cold_first {
            COLD_START_MAX_STALLED
        } else {
            FdOptions::default().max_stalled_iterations
        },
        ..FdOptions::default()
    }
}

/// How finely this iteration's atmospheric solve goes ([`FPI_REDUCTION`],
/// [`FD_REDUCTION`]): tight once a jump came within reach of delta (and always for the
/// dissertation's FPI), else relative to the last jump (the first: relative to its own
/// start).
fn accuracy(input: &JunctionInput, tight: bool, last_jump: Option<f64>) -> Accuracy {
    match last_jump {
        _ if tight => Accuracy::Tight,
        _ if input.solver == EndoSolver::Fpi && !input.fpi_acceleration => Accuracy::Tight,
        None => Accuracy::Relative,
        Some(j) => Accuracy::Jump(j),
    }
}

/// Whether an atmospheric solve with residual `res` met the solver's own tolerance (at
/// least `floor`): an inexact solve ([`FPI_REDUCTION`], [`FD_REDUCTION`]) is repeated
/// tight before the plan is accepted.
fn is_precise(input: &JunctionInput, accuracy: Accuracy, res: f64, floor: f64) -> bool {
    accuracy == Accuracy::Tight
        || match input.solver {
            EndoSolver::Fd => res <= FdOptions::default().residual_tol.max(floor),
            EndoSolver::Fpi => res <= input.fpi.outer_tol.max(floor),
        }
}

/// The jump below which the next solve is the tight one. Warm-started, the
/// secant-accelerated junction gains more than a factor [`TIGHT_AHEAD`] per iteration near
/// the end: a jump within that factor of delta makes the next solve the tight one (else an
/// inexact solve that meets delta would be repeated tight).
fn tight_below(opts: &JunctionOptions, warm: bool) -> f64 {
    if warm {
        TIGHT_AHEAD * opts.tolerance
    } else {
        opts.tolerance
    }
}

pub use homotopy::regrid;
