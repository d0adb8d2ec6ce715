//! The lift-off vacuum guesses of Sec. 7.3 (Tables 7.2-7.4): every one of the sixteen
//! (r_1, v_1, gamma_1, i) converges and reaches its conditions.

mod common;
use ascent::mission::JunctionGuess;
use ascent::model::units::Scales;
use ascent::vacuum::liftoff;

/// (r_1 km, v_1 m/s, gamma_1 deg, i deg), Initial Guesses 1-16.
const GUESSES: [(f64, f64, f64, f64); 16] = [
    (45.0, 2300.0, 15.0, 45.0),
    (45.0, 2500.0, 5.0, 51.0),
    (50.0, 2200.0, 25.0, 51.0),
    (50.0, 2400.0, 22.0, 45.0),
    (50.0, 2400.0, 30.0, 47.0),
    (50.0, 2000.0, 15.0, 45.0),
    (55.0, 2200.0, 20.0, 50.0),
    (60.0, 2400.0, 25.0, 45.0),
    (45.0, 2200.0, 20.0, 36.0),
    (45.0, 2200.0, 18.0, 40.0),
    (50.0, 2300.0, 15.0, 38.0),
    (50.0, 2400.0, 20.0, 45.0),
    (55.0, 2200.0, 30.0, 45.0),
    (55.0, 2500.0, 10.0, 50.0),
    (55.0, 2200.0, 20.0, 40.0),
    (60.0, 2300.0, 10.0, 38.0),
];

#[test]
fn all_sixteen_liftoff_guesses_converge_and_reach_their_state() {
    let m = common::mission("ch7-m1", &[]);
    let sc = Scales::new(&m.planet);
    let input = ascent::vacuum::VacuumInput::from_mission(&m);
    for (k, &(r1, v1, g1, i)) in GUESSES.iter().enumerate() {
        let g = JunctionGuess {
            r1_km: r1,
            v1_mps: v1,
            gamma1_deg: g1,
            inclination_deg: i,
        };
        let sol = liftoff::solve(&input, &g).unwrap_or_else(|e| panic!("guess {}: {e}", k + 1));
        let x = sol.state_at_fraction(1.0);
        let (r, v) = (
            x.fixed_rows::<3>(0).into_owned(),
            x.fixed_rows::<3>(3).into_owned(),
        );
        let alt_km = (sc.len_m(r.norm()) - m.planet.radius_m) / 1e3;
        let speed = sc.speed_mps(v.norm());
        let fpa = (r.dot(&v) / (r.norm() * v.norm())).asin().to_degrees();
        let incl = (r.cross(&v).z / r.cross(&v).norm()).acos().to_degrees();
        assert!(
            (alt_km - r1).abs() < 1e-6 && (speed - v1).abs() < 1e-5,
            "guess {}: {alt_km} km {speed} m/s",
            k + 1
        );
        assert!(
            (fpa - g1).abs() < 1e-7 && (incl - i).abs() < 1e-7,
            "guess {}: {fpa} deg {incl} deg",
            k + 1
        );
        // It burns less than the stage's propellant (a feasible guess).
        assert!(sc.time_s(sol.duration()) < 156.4, "guess {}", k + 1);
    }
}
