//! The `ascent` binary: `--help`, `ascent check` on every shipped mission, `--set`, and
//! the exit status and stderr message of bad input.

mod common;
use common::cli::{run as ascent, shipped as mission};
use std::path::Path;
use std::process::Output;

const MISSIONS: [&str; 15] = [
    "ch6-m1",
    "ch6-m2",
    "ch6-m3",
    "ch6-m3-fairing",
    "ch6-m4",
    "ch6-m5",
    "ch6-m6",
    "ch6-m6-dispersed",
    "ch6-m7",
    "ch6-m8",
    "ch7-m1",
    "ch7-m2",
    "ch7-m3",
    "delta3",
    "dogleg",
];

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn help_lists_check() {
    let o = ascent(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    let text = stdout(&o);
    assert!(
        text.contains("check") && text.contains("Validate a mission file"),
        "{text}"
    );
    assert!(ascent(&["check", "--help"]).status.success());
}

#[test]
fn check_accepts_every_shipped_mission() {
    for name in MISSIONS {
        let path = mission(name);
        let o = ascent(&["check", path.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
        let text = stdout(&o);
        assert!(
            text.starts_with(&format!("mission \"{name}\"")),
            "{name}: {text}"
        );
        let vehicle = match name {
            "delta3" => "Delta III",
            "ch6-m3-fairing" => "generic with fairing",
            _ => "generic",
        };
        assert!(text.contains(&format!("vehicle \"{vehicle}\"")), "{name}");
        assert!(text.contains("launch azimuth"), "{name}");
        assert!(stderr(&o).is_empty(), "{name}: {}", stderr(&o));
    }
    // Exactly these missions are shipped.
    let mut shipped: Vec<String> =
        std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("missions"))
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter_map(|n| n.strip_suffix(".toml").map(str::to_string))
            .collect();
    shipped.sort();
    assert_eq!(shipped, MISSIONS);
}

#[test]
fn check_prints_the_resolved_mission() {
    let o = ascent(&["check", mission("ch6-m1").to_str().unwrap()]);
    let text = stdout(&o);
    for expect in [
        // Table 6.1 burn times and the stage masses of docs/model.md.
        "propellant 43008 kg, jettison 0 kg; burns to depletion, 156.393 s at full throttle; mass at start 122176.39 kg",
        "burns to depletion, 208.195 s at full throttle; mass at start 79168.39 kg",
        "free burn, at most 436.364 s at full throttle; mass at start 41000 kg",
        // Eq. 3.9: asin(cos 51.6 / cos 28.5).
        "launch azimuth 44.9751 deg from north, ascending (Eq. 3.9)",
        // The Sec. 6.2 start (docs/model.md): 59.0767 km, 2164.76 m/s, 10.11 deg.
        "altitude 59.0767 km, inertial speed 2164.7600 m/s, inertial flight-path angle 10.1097 deg",
        // a = 185.2 km altitude to 10 m (Table 6.2), e = 0.005.
        "perigee altitude 152.383325 km, apogee altitude 218.016695 km, a 6563.337010 km, e 0.005, i 51.6 deg, node free",
        "insertion at perigee: radius 6530.520325 km (Eq. 4.16), speed 7832.0964 m/s (Eq. 4.15)",
    ] {
        assert!(text.contains(expect), "missing `{expect}` in\n{text}");
    }
    let o = ascent(&["check", mission("ch6-m4").to_str().unwrap()]);
    assert!(
        stdout(&o).contains("launch azimuth 90.0000 deg"),
        "{}",
        stdout(&o)
    );
    let o = ascent(&["check", mission("ch6-m5").to_str().unwrap()]);
    assert!(stdout(&o).contains("node -104 deg"));
    assert!(
        stdout(&o).contains("propellant 37168.39 kg, jettison 0 kg; burns to depletion, 202.740 s")
    );
}

#[test]
fn set_overrides_on_the_command_line() {
    let path = mission("ch6-m3");
    let o = ascent(&[
        "check",
        path.to_str().unwrap(),
        "--set",
        "target.insertion_altitude_km=285.2",
        "--set",
        "endo.solver=fd",
        "--set",
        "target.descending=true",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("perigee altitude 285.200000 km"), "{text}");
    assert!(text.contains("finite differences (FD)"), "{text}");
    assert!(text.contains("descending (Eq. 3.10)"), "{text}");
}

#[test]
fn bad_input_exits_2_with_one_message_on_stderr() {
    let path = mission("ch6-m3");
    let o = ascent(&[
        "check",
        path.to_str().unwrap(),
        "--set",
        "target.eccentricity=1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stdout(&o).is_empty());
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains(
            "ch6-m3.toml: target.eccentricity: expected an eccentricity in [0, 0.99], got 1"
        ),
        "{err}"
    );

    let o = ascent(&[
        "check",
        path.to_str().unwrap(),
        "--set",
        "target.no_such_key=1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("target.no_such_key: unknown field `no_such_key`"),
        "{}",
        stderr(&o)
    );

    let o = ascent(&["check", "/no/such/mission.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("/no/such/mission.toml: cannot read file"),
        "{}",
        stderr(&o)
    );

    // A usage error is bad input too.
    assert_eq!(ascent(&["check"]).status.code(), Some(2));
    assert_eq!(ascent(&["no-such-command"]).status.code(), Some(2));
}

/// Issue 14 item 6: an elements target that leaves the insertion point free is not described
/// as a perigee insertion, and its argument of perigee is printed.
#[test]
fn check_describes_a_free_insertion_point_and_the_argument_of_perigee() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/long-burn.toml");
    let o = ascent(&["check", path.to_str().expect("utf-8 path")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("argument of perigee 130.5 deg"), "{text}");
    assert!(
        text.contains("insertion point free along the orbit"),
        "{text}"
    );
    assert!(!text.contains("insertion at perigee"), "{text}");
}
