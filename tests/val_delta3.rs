//! The Delta III ascent benchmark (`missions/delta3.toml`, vehicle as parts): nine boosters
//! (six + three), stage 1 dropped at tau_1 = 261 s, a free stage-2 burn, drag only.
//! Published optimum (Benson 2004; Betts, Example 6.15; independent direct collocation
//! of the same data at two mesh sizes): m(t_f) = 7529.712 kg at t_f = 924.139 s. It is a
//! comparison value here only.

mod common;
use ascent::app::plan::plan;

/// The published optimum: final mass (kg) and final time (s).
const PUBLISHED_MASS_KG: f64 = 7529.712;
const PUBLISHED_TF_S: f64 = 924.139;

#[test]
fn the_parts_give_the_benchmark_vehicle() {
    let m = common::mission("delta3", &[]);
    let v = &m.vehicle;
    assert!(
        (v.liftoff_mass_kg - 301_454.0).abs() < 1e-6,
        "{}",
        v.liftoff_mass_kg
    );
    let names: Vec<&str> = v.segments.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(
        names,
        ["boosters6+stage1", "boosters3+stage1", "stage1", "stage2"]
    );
    let burn: Vec<f64> = v
        .segments
        .iter()
        .map(|s| s.full_throttle_burn_s())
        .collect();
    for (b, want) in burn.iter().zip([75.2, 75.2, 110.6, 700.0]) {
        assert!((b - want).abs() < 1e-9, "{burn:?}");
    }
    let thrust: Vec<f64> = v.segments.iter().map(|s| s.vacuum_thrust_n).collect();
    assert_eq!(
        thrust,
        [
            6.0 * 628_500.0 + 1_083_100.0,
            3.0 * 628_500.0 + 1_083_100.0,
            1_083_100.0,
            110_094.0
        ]
    );
    let jettison: Vec<f64> = v.segments.iter().map(|s| s.jettison_kg).collect();
    assert_eq!(jettison, [6.0 * 2280.0, 3.0 * 2280.0, 8830.0, 0.0]);
    assert!(m.guess.is_none(), "planned from the default guess");
    assert_eq!(m.endo.nodes, 100, "default node count");
}

#[test]
fn planned_from_the_defaults_with_fd_and_fpi_reaches_the_published_optimum() {
    for solver in ["fd", "fpi"] {
        let set = format!("endo.solver={solver}");
        let m = common::mission("delta3", &[&set]);
        let out = plan(&m).unwrap_or_else(|e| panic!("{solver}: {e}"));
        let s = &out.summary;
        assert!(s.converged);
        // Measured (100 nodes, both solvers): 7529.711 kg, 924.139 s with the vacuum arc
        // from the flown junction state (the default; 7529.343 kg, 924.155 s from the
        // grid's x(tau_1); 7528.854 kg, 924.175 s with per-arc linear gravity there).
        assert!(
            (s.final_mass_kg - PUBLISHED_MASS_KG).abs() < 1.0,
            "{solver}: m(t_f) {} kg",
            s.final_mass_kg
        );
        assert!(
            (s.events.final_s - PUBLISHED_TF_S).abs() < 0.1,
            "{solver}: t_f {} s",
            s.events.final_s
        );
        assert!((s.events.tau1_s.unwrap() - 261.0).abs() < 1e-9);
        // The planned insertion is on the target orbit (a, e, i, RAAN, argp).
        let ins = &s.insertion;
        assert!(
            (ins.semi_major_axis_km - 24_361.140).abs() < 1e-3,
            "{ins:?}"
        );
        assert!((ins.eccentricity - 0.7308).abs() < 1e-7, "{ins:?}");
        assert!((ins.inclination_deg - 28.5).abs() < 1e-6, "{ins:?}");
        assert!((ins.arg_perigee_deg - 130.5).abs() < 1e-5, "{ins:?}");
        // The whole truth check (the plan's steering flown open loop from lift-off under
        // inverse-square gravity) lands on the orbit: measured da 28.5 m, the vacuum
        // model's share (the vacuum part alone gives the same; with per-arc linear gravity
        // -4.2 km). From the grid's x(tau_1) it was 6.1 km at 100 nodes, 1.45 km at 200,
        // 0.30 km at 400: the atmospheric grid's error at tau_1 (0.24, 0.055, 0.012 m/s),
        // which the flown junction state takes out (docs/model.md, Sec. 11).
        let t = s.truth_check.as_ref().expect("plan runs the truth check");
        let da = t.errors.da_m.expect("a is constrained");
        assert!(da.abs() < 50.0, "{solver}: whole check da {da:.1} m");
        let v = t
            .vacuum_only
            .as_ref()
            .expect("lift-off: the vacuum part alone");
        let da = v.da_m.expect("a is constrained");
        assert!(da.abs() < 50.0, "{solver}: vacuum part da {da:.1} m");
        // profile.csv has a row at each atmospheric staging, 75.2 s and 150.4 s.
        for t in [75.2, 150.4] {
            assert!(
                out.rows.iter().any(|r| (r.t_s - t).abs() < 1e-9),
                "{solver}: no profile row at {t} s"
            );
        }
    }
}

#[test]
fn the_final_mass_converges_with_the_node_count() {
    // The junction's own solution (`endo.junction_state = "grid"`). Nodes on the staging
    // events (75.2 s, 150.4 s): the midpoint rule keeps its second order. Measured (FD):
    // 100 nodes 7529.343 kg, 200 7529.620 kg, 400 7529.688 kg (the Richardson
    // extrapolation of the last two, 7529.711 kg, is the published optimum; with per-arc
    // linear gravity: 7528.854, 7529.135, 7529.204 kg).
    let mass = |n: usize| {
        let set = format!("endo.nodes={n}");
        let m = common::mission(
            "delta3",
            &["endo.solver=fd", &set, "endo.junction_state=\"grid\""],
        );
        plan(&m).expect("converges").summary.final_mass_kg
    };
    let (m100, m200, m400) = (mass(100), mass(200), mass(400));
    let spread = m100.max(m200).max(m400) - m100.min(m200).min(m400);
    assert!(
        spread < 0.5,
        "100: {m100} kg, 200: {m200} kg, 400: {m400} kg"
    );
    // Second order: the 200 -> 400 change is about a quarter of the 100 -> 200 one.
    assert!(
        (m400 - m200).abs() < 0.5 * (m200 - m100).abs(),
        "{m100} {m200} {m400}"
    );
}

/// From the flown junction state (the default) the final mass hardly depends on the node
/// count: the vacuum arc starts where the atmospheric steering really takes the vehicle, so
/// the grid's error at tau_1 no longer enters m(t_f), and the steering's own departure from
/// the optimum costs mass only to second order. Measured (FD): 7529.7114 kg at 100, 200 and
/// 400 nodes (3.7e-5 kg apart), t_f 924.1392 s.
#[test]
fn from_the_flown_junction_state_the_final_mass_is_the_same_at_every_node_count() {
    let run = |n: usize| {
        let set = format!("endo.nodes={n}");
        let m = common::mission("delta3", &["endo.solver=fd", &set]);
        plan(&m).expect("converges").summary
    };
    let runs: Vec<_> = [100, 200, 400].into_iter().map(run).collect();
    let masses: Vec<f64> = runs.iter().map(|s| s.final_mass_kg).collect();
    let spread = masses.iter().cloned().fold(f64::MIN, f64::max)
        - masses.iter().cloned().fold(f64::MAX, f64::min);
    assert!(spread < 1e-3, "{masses:?}");
    assert!((masses[0] - 7529.711).abs() < 0.01, "{masses:?}");
    for s in &runs {
        let da = s.truth_check.as_ref().unwrap().errors.da_m.unwrap();
        assert!(da.abs() < 50.0, "da {da:.1} m");
    }
}
