//! Whole plans (atmospheric FD solver + AMS, Sec. 5.1) in both aerodynamic frames.

use crate::app::plan::plan;
use crate::mission::load_mission;
use crate::model::frames::AeroFrame;
use std::path::Path;

/// Final mass (kg) of Mission 4 planned with FD, no q limit, and `set`. The vacuum arcs
/// start at the junction's own x(tau_1) (`endo.junction_state = "grid"`): these tests are of
/// the atmospheric problem, and the re-solve from the truth-flown state (the default) adds
/// the truth flight of each plan's steering to what they compare (the two frames' flown
/// plans are 2.1e-4 kg apart, 38 720.052 kg).
fn final_mass_kg(frame: AeroFrame, set: &[&str]) -> f64 {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/ch6-m4.toml");
    let mut over = vec![
        "endo.q_limit=false".to_string(),
        "endo.solver=fd".to_string(),
        "endo.junction_state=\"grid\"".to_string(),
    ];
    over.extend(set.iter().map(|s| s.to_string()));
    let mut m = load_mission(&path, &over).expect("mission loads");
    m.aero_frame = frame;
    plan(&m)
        .unwrap_or_else(|e| panic!("{frame:?} {set:?}: {e}"))
        .summary
        .final_mass_kg
}

/// Without Earth rotation the i = 28.5 deg ascent from 28.5 deg N is exactly planar, and
/// (without the vertical rise, whose alpha = 0 start the zero-sideslip frame's kink at
/// alpha = 0 cannot take) both conventions give one plan: 38 718.179 kg, 3e-8 kg apart
/// (measured; the two runs take different Newton paths and the junction of Sec. 5.1 stops
/// at its tolerance delta, not at rounding). Tolerance 1e-4 kg. (With per-arc linear
/// gravity: 38 721.338 kg, 1.2e-5 kg apart; with the true field along the path for the state
/// but the costate of linear gravity, 1.5e-4 kg apart: the steering was then the optimum of
/// neither problem and where the junction stopped showed more.)
#[test]
fn planar_ascent_is_the_same_in_both_conventions() {
    let set = ["planet.rotation_rad_s=0", "endo.vertical_rise_s=0"];
    let (hu, zs) = (
        final_mass_kg(AeroFrame::HeadsUp, &set),
        final_mass_kg(AeroFrame::ZeroSideslip, &set),
    );
    assert!(
        (hu - zs).abs() < 1e-4,
        "heads-up {hu} kg, zero sideslip {zs} kg"
    );
    assert!((hu - 38_718.179).abs() < 0.01, "{hu} kg");
}

/// Regression: the non-planar Mission 4 at i = 35 deg (FD, no q limit) converges in the
/// heads-up frame (zero sideslip stalls at |E| ~ 7e-4 there); final mass 40 670.518 kg
/// measured (10 s vertical rise, smooth planner atmosphere; 40 666.000 kg with per-arc
/// linear gravity), tolerance 0.01 kg.
#[test]
fn regress_non_planar_fd_plan_converges() {
    let m = final_mass_kg(AeroFrame::HeadsUp, &["target.inclination_deg=35"]);
    assert!((m - 40_670.518).abs() < 0.01, "{m} kg");
}
