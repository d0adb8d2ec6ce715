//! Issue 14 item 6: a last burn whose optimum ends within a fraction of a second of its
//! propellant limit, and one that would need more than is loaded. A Delta-III-like upper
//! stage (tests/data/long-burn.toml: 24.03 kg/s, so 16091.2 kg last 669.67 s) to the
//! benchmark orbit, whose optimum burns 669.27 s (668.89 s under per-arc linear gravity,
//! whose optimism needed less propellant; the tight load was 16082.1 kg then).

use ascent::app::plan::plan;
use ascent::mission::load_mission;
use std::path::PathBuf;

fn mission(propellant_kg: f64) -> ascent::mission::Mission {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/long-burn.toml");
    load_mission(&p, &[format!("propellant_kg.stage2={propellant_kg}")]).expect("loads")
}

/// The optimum 0.4 s inside the limit: the Newton iterates may run past the limit (up to
/// 1.25 times it) and come back, where a hard bound stopped the line search (before:
/// "LineSearchFailed after 23 iterations, residual norm 1.049e-2"). Same burn as with a
/// generous load (16820 kg, 700 s), to 1e-6 s.
#[test]
fn an_optimum_just_inside_the_propellant_limit_converges() {
    let tight = plan(&mission(16091.2)).expect("converges 0.4 s inside the limit");
    let loose = plan(&mission(16820.0)).expect("converges");
    let (a, b) = (tight.summary.stage3_burn_s, loose.summary.stage3_burn_s);
    assert!(a < 16091.2 / (16820.0 / 700.0), "{a} s");
    assert!((a - 669.27).abs() < 0.01, "{a} s");
    assert!((a - b).abs() < 1e-6, "{a} vs {b}");
}

/// Too little propellant: the solution needs a longer burn than the load lasts; exit 1 with
/// the shortfall (measured: needs 668.65 s, the load lasts 660.05 s, 206.7 kg short; with
/// per-arc linear gravity 668.33 s and 199.0 kg).
#[test]
fn a_target_out_of_reach_says_so_with_the_shortfall() {
    let err = plan(&mission(15860.0)).expect_err("out of reach");
    let msg = err.to_string();
    assert!(
        msg.contains("out of reach with the propellant loaded"),
        "{msg}"
    );
    assert!(
        msg.contains("'stage2'") && msg.contains("kg short"),
        "{msg}"
    );
    assert!(msg.contains("lasts 660.05 s"), "{msg}");
    assert_eq!(err.exit_code(), 1, "{msg}");
}
