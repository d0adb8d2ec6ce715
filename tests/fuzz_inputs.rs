//! Property test of the input boundary (issue 13, section 6): random mutations of the
//! shipped missions and vehicles (numbers scaled by 0 to 1e300, signs flipped, lines
//! deleted, keys duplicated, value types swapped, garbage inserted, arrays resized) never
//! make validation panic; they pass (exit 0) or are bad input (exit 2). A sample of the
//! mutants that pass is planned, and a plan that reports success has only finite numbers,
//! a final mass at most the start mass and, when it says it converged, meets its target.
//!
//! Deterministic: case k uses the seed `SEED + k`. `ASCENT_FUZZ_CASES` sets the number of
//! cases (default [`DEFAULT_CASES`]); a failure prints the case number and the mutated
//! text.

use ascent::mission::{load_mission, Mission, Start, TargetKind};
use std::path::{Path, PathBuf};
use std::process::Command;

const DEFAULT_CASES: usize = 4000;
const SEED: u64 = 0x005E_EDA5_CE17;
/// Mutants that pass validation and are planned in this process (vacuum starts: ms each).
const PLANNED: usize = 150;
/// Cases also run through the binary's `check`.
const THROUGH_BINARY: usize = 40;

/// splitmix64: small, deterministic, good enough to pick mutations.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Byte ranges of the numbers in a line (outside quotes and comments).
fn numbers(line: &str) -> Vec<(usize, usize)> {
    let b = line.as_bytes();
    let mut out = Vec::new();
    let (mut k, mut quoted) = (0, false);
    while k < b.len() {
        let c = b[k];
        if c == b'"' {
            quoted = !quoted;
        } else if c == b'#' && !quoted {
            break;
        } else if !quoted
            && (c.is_ascii_digit() || (c == b'-' && k + 1 < b.len() && b[k + 1].is_ascii_digit()))
            && (k == 0 || !(b[k - 1].is_ascii_alphanumeric() || b[k - 1] == b'_'))
        {
            let start = k;
            k += 1;
            while k < b.len()
                && (b[k].is_ascii_digit()
                    || matches!(b[k], b'.' | b'e' | b'E' | b'-' | b'+' | b'_'))
            {
                k += 1;
            }
            out.push((start, k));
            continue;
        }
        k += 1;
    }
    out
}

/// One random mutation of a TOML text.
fn mutate(text: &str, rng: &mut Rng) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    if lines.is_empty() {
        return "x".into();
    }
    let with_value: Vec<usize> = (0..lines.len())
        .filter(|&i| lines[i].contains('=') && !lines[i].trim_start().starts_with('#'))
        .collect();
    let pick_value_line = |rng: &mut Rng| with_value[rng.below(with_value.len())];
    match rng.below(8) {
        // A number scaled by 0 or 10^U(-300, 300).
        0 | 1 => {
            let numeric: Vec<usize> = (0..lines.len())
                .filter(|&i| !numbers(&lines[i]).is_empty())
                .collect();
            if let Some(&i) = numeric.get(rng.below(numeric.len())) {
                let spots = numbers(&lines[i]);
                let (a, b) = spots[rng.below(spots.len())];
                let v: f64 = lines[i][a..b].replace('_', "").parse().unwrap_or(1.0);
                let factor = if rng.below(5) == 0 {
                    0.0
                } else {
                    10f64.powf(600.0 * rng.unit() - 300.0)
                };
                let new = format!("{:e}", v * factor);
                lines[i].replace_range(a..b, &new);
            }
        }
        // A sign flipped.
        2 => {
            let numeric: Vec<usize> = (0..lines.len())
                .filter(|&i| !numbers(&lines[i]).is_empty())
                .collect();
            if let Some(&i) = numeric.get(rng.below(numeric.len())) {
                let spots = numbers(&lines[i]);
                let (a, _) = spots[rng.below(spots.len())];
                if lines[i][a..].starts_with('-') {
                    lines[i].remove(a);
                } else {
                    lines[i].insert(a, '-');
                }
            }
        }
        // A line deleted.
        3 => {
            let i = rng.below(lines.len());
            lines.remove(i);
        }
        // A key duplicated (same or another value).
        4 => {
            if !with_value.is_empty() {
                let i = pick_value_line(rng);
                let dup = lines[i].clone();
                lines.insert(i + 1, dup);
            }
        }
        // A value's type swapped.
        5 => {
            if !with_value.is_empty() {
                let i = pick_value_line(rng);
                let key = lines[i].split('=').next().unwrap().to_string();
                let values = [
                    "\"x\"",
                    "true",
                    "[1.0, 2.0]",
                    "{ a = 1 }",
                    "5",
                    "-7",
                    "1.5",
                    "[]",
                    "nan",
                    "inf",
                    "\"\"",
                    "[1, \"x\", 3]",
                ];
                lines[i] = format!("{key}= {}", values[rng.below(values.len())]);
            }
        }
        // Garbage inserted.
        6 => {
            let i = rng.below(lines.len());
            let junk = [
                "\u{0}",
                "]]",
                "[[",
                "=",
                "\"",
                "#",
                "\\",
                "é",
                "[x]",
                "a.b.c = 1",
                "\t",
            ];
            let g = junk[rng.below(junk.len())];
            let at = rng.below(lines[i].len() + 1);
            if lines[i].is_char_boundary(at) {
                lines[i].insert_str(at, g);
            }
        }
        // An array resized.
        _ => {
            let arrays: Vec<usize> = (0..lines.len())
                .filter(|&i| {
                    lines[i].contains('[') && lines[i].contains(']') && lines[i].contains('=')
                })
                .collect();
            if let Some(&i) = arrays.get(rng.below(arrays.len())) {
                let l = &mut lines[i];
                if let (Some(a), Some(b)) = (l.find('['), l.rfind(']')) {
                    if a < b {
                        if rng.below(2) == 0 {
                            l.insert_str(b, ", 1.0");
                        } else if let Some(c) = l[a..b].rfind(',') {
                            l.replace_range(a + c..b, "");
                        } else {
                            l.replace_range(a + 1..b, "");
                        }
                    }
                }
            }
        }
    }
    lines.join("\n") + "\n"
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

/// Every number in a JSON document is finite (serde_json writes NaN and inf as null, so a
/// null where a number belongs is the sign; the optional fields that may be null are
/// listed).
fn non_finite(v: &serde_json::Value, path: &str, out: &mut Vec<String>) {
    const MAY_BE_NULL: &[&str] = &[
        "draan_deg",
        "meco_s",
        "oms_s",
        "tau1_s",
        "raan_deg",
        // Errors of what the target does not constrain (docs/output-format.md).
        "dr_m",
        "dv_mps",
        "dgamma_deg",
        "da_m",
        "dargp_deg",
        // No lift-off epoch; a plan from a given state has no tau_1 breakdown.
        "epoch_utc",
        "ut1_minus_utc_s",
        "at_tau1",
        "vacuum_only",
        "largest_error",
    ];
    match v {
        serde_json::Value::Null => {
            let key = path.rsplit('.').next().unwrap_or("");
            if !MAY_BE_NULL.contains(&key) {
                out.push(path.to_string());
            }
        }
        serde_json::Value::Number(n) if !n.as_f64().is_some_and(f64::is_finite) => {
            out.push(path.to_string());
        }
        serde_json::Value::Array(a) => {
            for (k, x) in a.iter().enumerate() {
                non_finite(x, &format!("{path}[{k}]"), out);
            }
        }
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                non_finite(x, &format!("{path}.{k}"), out);
            }
        }
        _ => {}
    }
}

/// The properties of a plan that reports success.
fn check_plan(case: usize, m: &Mission, text: &str) {
    let plan =
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| ascent::app::plan::plan(m)));
    let plan = match plan {
        Ok(p) => p,
        Err(_) => panic!("case {case}: plan panicked on\n{text}"),
    };
    let Ok(out) = plan else {
        return; // did not converge: exit 1, allowed
    };
    let s = &out.summary;
    let json = serde_json::to_value(s).unwrap();
    let mut bad = Vec::new();
    non_finite(&json, "summary", &mut bad);
    // The truth check's numbers are in the same summary.
    assert!(
        bad.is_empty(),
        "case {case}: non-finite {bad:?} in a successful plan of\n{text}"
    );
    let start_mass = match &m.start {
        Start::State(st) => st.mass_kg,
        Start::Liftoff => m.vehicle.liftoff_mass_kg,
    };
    assert!(
        s.final_mass_kg <= start_mass && s.final_mass_kg > 0.0,
        "case {case}: final mass {} kg against start {start_mass} kg in\n{text}",
        s.final_mass_kg
    );
    if s.converged && m.target.kind != TargetKind::Elements {
        // The plan's own insertion against its target: at the loosest accepted vacuum
        // tolerance (1e-4) it is within a few metres (mission::plausible).
        // Four- and five-constraint targets fix the perigee insertion, so these are set.
        let e = &s.errors;
        let within = |v: Option<f64>, bound: f64| v.is_some_and(|v| v.abs() < bound);
        assert!(
            within(e.dr_m, 100.0) && within(e.dv_mps, 1.0) && within(e.dgamma_deg, 0.01),
            "case {case}: a converged plan misses its target by {e:?} in\n{text}"
        );
    }
}

#[test]
fn mutated_missions_and_vehicles_are_valid_or_bad_input_never_a_panic() {
    let cases: usize = std::env::var("ASCENT_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_CASES);
    let missions = toml_files(&root().join("missions"));
    let vehicles = toml_files(&root().join("missions/vehicles"));
    let work = std::env::temp_dir().join(format!("ascent-fuzz-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(work.join("vehicles")).unwrap();
    // A panic is caught and reported with its case; keep the default hook's message short.
    let (mut valid, mut invalid, mut planned, mut through_binary) = (0, 0, 0, 0);
    for case in 0..cases {
        let mut rng = Rng(SEED.wrapping_add(case as u64));
        let m_path = &missions[rng.below(missions.len())];
        let mission_text = std::fs::read_to_string(m_path).unwrap();
        let vehicle_line = mission_text
            .lines()
            .find(|l| l.starts_with("vehicle"))
            .unwrap()
            .to_string();
        let v_path = vehicles
            .iter()
            .find(|v| vehicle_line.contains(v.file_name().unwrap().to_str().unwrap()))
            .unwrap_or(&vehicles[0]);
        let mut vehicle = std::fs::read_to_string(v_path).unwrap();
        let mut text = mission_text.replace(&vehicle_line, "vehicle = \"vehicles/case.toml\"");
        let n = 1 + rng.below(3);
        for _ in 0..n {
            if rng.below(3) == 0 {
                vehicle = mutate(&vehicle, &mut rng);
            } else {
                text = mutate(&text, &mut rng);
            }
        }
        let mp = work.join("case.toml");
        std::fs::write(&mp, &text).unwrap();
        std::fs::write(work.join("vehicles/case.toml"), &vehicle).unwrap();
        let shown = || format!("--- mission\n{text}--- vehicle\n{vehicle}");
        let loaded = std::panic::catch_unwind(|| load_mission(&mp, &[]));
        let loaded = match loaded {
            Ok(r) => r,
            Err(_) => panic!("case {case}: validation panicked on\n{}", shown()),
        };
        match &loaded {
            Ok(_) => valid += 1,
            Err(e) => {
                invalid += 1;
                assert!(!e.message.is_empty(), "case {case}: empty message");
            }
        }
        if through_binary < THROUGH_BINARY && case % 7 == 0 {
            through_binary += 1;
            let o = Command::new(env!("CARGO_BIN_EXE_ascent"))
                .arg("check")
                .arg(&mp)
                .output()
                .unwrap();
            let code = o.status.code();
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert!(
                code == Some(0) || code == Some(2),
                "case {case}: check exited {code:?} ({stderr}) on\n{}",
                shown()
            );
            assert_eq!(
                code == Some(0),
                loaded.is_ok(),
                "case {case}: binary and library differ"
            );
            assert!(!stderr.contains("panicked"), "case {case}: {stderr}");
        }
        if let Ok(m) = &loaded {
            if planned < PLANNED && matches!(m.start, Start::State(_)) {
                planned += 1;
                check_plan(case, m, &shown());
            }
        }
    }
    let _ = std::fs::remove_dir_all(&work);
    eprintln!(
        "fuzz: {cases} cases, {valid} valid, {invalid} bad input, {planned} planned, {through_binary} through the binary"
    );
    assert_eq!(valid + invalid, cases);
    if cases >= 1000 {
        assert!(
            invalid > cases / 4,
            "the mutations must break most files: {invalid}"
        );
        assert!(valid > cases / 20, "and leave some valid: {valid}");
        assert!(planned >= 50, "only {planned} planned");
    }
}

#[test]
fn the_mutations_do_what_they_say() {
    assert_eq!(numbers("a = [1.5, -2e3] # 7"), [(5, 8), (10, 14)]);
    assert_eq!(numbers("name = \"ch6-m1\""), []);
    let text = "a = 1.0\nb = [1, 2]\n";
    let mut seen = std::collections::BTreeSet::new();
    for seed in 0..400 {
        let mut rng = Rng(seed);
        seen.insert(mutate(text, &mut rng));
    }
    assert!(seen.len() > 20, "{seen:?}");
    assert!(
        seen.iter().any(|t| t.contains("b = [1, 2, 1.0]")),
        "arrays grow"
    );
    assert!(
        seen.iter().any(|t| t.matches("a = 1.0").count() == 2),
        "keys duplicate"
    );
    assert!(seen.iter().any(|t| t.contains("-1.0")), "signs flip");
}
