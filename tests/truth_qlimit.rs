//! Truth simulator, atmospheric flight of the generic vehicle (Table 6.1) from the pad
//! under a gravity turn, with the dynamic-pressure throttle law (Eqs. 3.39-3.42).

mod truth_support;

use ascent::model::planet::{LaunchSite, Planet};
use ascent::truth::{EventKind, Trajectory, TruthSettings, TruthState};
use truth_support::*;

const Q_MAX_PA: f64 = 18_194.0;
const KICK_DEG: f64 = 6.0;

fn fly_stage_1(q_limit: bool) -> Trajectory {
    let planet = Planet::default();
    let site = LaunchSite::default();
    // C_D = 0.1 (drag only): light enough drag that the unconstrained ascent peaks near
    // 31 kPa, 1.7 q_max.
    let vehicle = generic_vehicle(0.1);
    let start = TruthState {
        t_s: 0.0,
        position_m: site.position_m(&planet),
        velocity_mps: site.velocity_mps(&planet),
        mass_kg: vehicle.liftoff_mass_kg,
        segment: 0,
        segment_propellant_used_kg: 0.0,
    };
    let m = model(
        vehicle,
        nominal_truth(),
        TruthSettings {
            q_limit,
            ..Default::default()
        },
    );
    let mut steering = GravityTurn::new(KICK_DEG, east_launch_y_g());
    m.fly(&start, &steering.schedule(), &mut steering).unwrap()
}

fn peak_q(t: &Trajectory) -> f64 {
    t.samples.iter().map(|s| s.q_pa).fold(0.0, f64::max)
}

#[test]
fn q_limited_ascent_stays_below_q_max() {
    // Without the law this ascent exceeds q_max clearly, so the check below can fail.
    let free = fly_stage_1(false);
    let q_free = peak_q(&free);
    assert!(
        q_free > 1.5 * Q_MAX_PA,
        "unconstrained peak q {q_free:.0} Pa"
    );
    let t_free = free.final_state.t_s;
    assert!(
        (t_free - 43_008.0 / 275.0).abs() < 1e-9,
        "full-throttle burnout at {t_free}"
    );

    let limited = fly_stage_1(true);
    let q = peak_q(&limited);
    assert!(
        q <= 1.005 * Q_MAX_PA,
        "q-limited peak q {q:.1} Pa above q_max + 0.5 %"
    );
    assert!(
        q > 0.98 * Q_MAX_PA,
        "the law rides the limit: peak q {q:.1} Pa"
    );
    // The throttle is lowered (but not below eta_min) and the stage burns longer.
    let eta_min = limited
        .samples
        .iter()
        .map(|s| s.throttle)
        .fold(1.0, f64::min);
    assert!((0.4..0.95).contains(&eta_min), "lowest throttle {eta_min}");
    let burnout = limited
        .events
        .iter()
        .find(|e| matches!(e.kind, EventKind::Burnout { segment: 0 }))
        .unwrap();
    assert!(
        burnout.t_s > t_free + 1.0,
        "throttled burnout {} vs {t_free}",
        burnout.t_s
    );
    assert!((limited.final_state.mass_kg - (122_176.39 - 43_008.0)).abs() < 1e-6);
    // Samples: every whole second from 0 to burnout, monotone in time.
    let whole = limited
        .samples
        .iter()
        .filter(|s| s.t_s.fract() == 0.0)
        .count();
    assert!(
        whole as f64 >= burnout.t_s.floor(),
        "{whole} whole-second samples"
    );
    assert!(limited
        .samples
        .windows(2)
        .all(|w| w[1].t_s >= w[0].t_s && w[1].t_s - w[0].t_s <= 1.0));
    // Mach, speed and altitude are sensible at burnout (a gravity turn, still climbing).
    let last = limited.samples.last().unwrap();
    assert!(
        last.altitude_m > 30_000.0 && last.fpa_deg > 5.0 && last.mach > 3.0,
        "{last:?}"
    );
    // Zero angle of attack on the gravity-turn arc.
    for s in limited.samples.iter().filter(|s| s.phase == 2) {
        assert!(
            s.alpha_deg.abs() < 1e-6,
            "t {} alpha {}",
            s.t_s,
            s.alpha_deg
        );
    }
    // Regression pin (STYLE.md practice 9) of the integrator work at the default
    // tolerances: 3 phases x 2 start-up evaluations + 6 per attempted step + 1 at the
    // located burnout. The kinks of the throttle law cost the rejections. Heads-up frame
    // (the default); the zero-sideslip frame gives (325, 52, 2269) here.
    let st = limited.stats;
    assert_eq!(
        (st.accepted, st.rejected, st.evaluations),
        (323, 46, 2221),
        "{st:?}"
    );
}
