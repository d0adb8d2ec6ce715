//! The built-in guesses of Tables 7.2-7.4 (`ascent robustness --guesses builtin`) and the
//! renderings of the work/fail matrix (CSV, JSON lines, markdown).

use super::robustness_row::{MatrixRow, Status, Verdict};
use crate::error::Error;
use crate::mission::{EndoSolver, JunctionGuess, RobustnessGuess};

/// One guess row of Tables 7.2-7.4: id, r_1 (km), v_1 (m/s), gamma_1 (deg), i (deg),
/// FPI works, FD works.
type TableRow = (u32, f64, f64, f64, f64, bool, bool);

/// Table 7.2 (Ch. 7 Mission 1, Initial Guesses 1-8).
const TABLE_7_2: [TableRow; 8] = [
    (1, 45.0, 2300.0, 15.0, 45.0, true, false),
    (2, 45.0, 2500.0, 5.0, 51.0, true, false),
    (3, 50.0, 2200.0, 25.0, 51.0, true, false),
    (4, 50.0, 2400.0, 22.0, 45.0, true, false),
    (5, 50.0, 2400.0, 30.0, 47.0, true, true),
    (6, 50.0, 2000.0, 15.0, 45.0, false, false),
    (7, 55.0, 2200.0, 20.0, 50.0, true, false),
    (8, 60.0, 2400.0, 25.0, 45.0, true, true),
];

/// Table 7.3 (Mission 2: the guesses of Table 7.2, other verdicts).
const TABLE_7_3: [TableRow; 8] = [
    (1, 45.0, 2300.0, 15.0, 45.0, true, true),
    (2, 45.0, 2500.0, 5.0, 51.0, true, true),
    (3, 50.0, 2200.0, 25.0, 51.0, true, true),
    (4, 50.0, 2400.0, 22.0, 45.0, true, true),
    (5, 50.0, 2400.0, 30.0, 47.0, true, false),
    (6, 50.0, 2000.0, 15.0, 45.0, false, false),
    (7, 55.0, 2200.0, 20.0, 50.0, true, true),
    (8, 60.0, 2400.0, 25.0, 45.0, true, true),
];

/// Table 7.4 (Mission 3, Initial Guesses 9-16).
const TABLE_7_4: [TableRow; 8] = [
    (9, 45.0, 2200.0, 20.0, 36.0, true, true),
    (10, 45.0, 2200.0, 18.0, 40.0, true, false),
    (11, 50.0, 2300.0, 15.0, 38.0, true, false),
    (12, 50.0, 2400.0, 20.0, 45.0, true, true),
    (13, 55.0, 2200.0, 30.0, 45.0, true, false),
    (14, 55.0, 2500.0, 10.0, 50.0, true, false),
    (15, 55.0, 2200.0, 20.0, 40.0, true, false),
    (16, 60.0, 2300.0, 10.0, 38.0, true, false),
];

/// The table of a Ch. 7 mission by its name: `ch7-m1` Table 7.2, `ch7-m2` Table 7.3,
/// `ch7-m3` Table 7.4; `None` for any other mission.
pub fn builtin_guesses(mission_name: &str) -> Option<Vec<RobustnessGuess>> {
    let table = match mission_name {
        "ch7-m1" => &TABLE_7_2,
        "ch7-m2" => &TABLE_7_3,
        "ch7-m3" => &TABLE_7_4,
        _ => return None,
    };
    Some(
        table
            .iter()
            .map(
                |&(id, r1_km, v1_mps, gamma1_deg, inclination_deg, fpi, fd)| {
                    let works = [(fpi, EndoSolver::Fpi), (fd, EndoSolver::Fd)];
                    RobustnessGuess {
                        id,
                        guess: JunctionGuess {
                            r1_km,
                            v1_mps,
                            gamma1_deg,
                            inclination_deg,
                        },
                        table_works: Some(works.iter().filter(|w| w.0).map(|w| w.1).collect()),
                    }
                },
            )
            .collect(),
    )
}

/// Output format of the matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Csv,
    Jsonl,
    /// A markdown table (the README's), without `detail`.
    Markdown,
}

fn opt<T>(v: Option<T>, f: impl Fn(T) -> String) -> String {
    v.map_or_else(String::new, f)
}

fn markdown(rows: &[MatrixRow]) -> String {
    let mut s = String::from(
        "| guess | r1 km | v1 m/s | gamma1 deg | i deg | solver | table | result | junction its | solver its | throttle updates | wall ms | m(tau_f) kg | pass | reason |\n\
         |---:|---:|---:|---:|---:|---|---|---|---:|---:|---:|---:|---:|---|---|\n",
    );
    for r in rows {
        let status = match r.status {
            Status::Converged => "converged",
            Status::Failed => "failed",
            Status::Timeout => "timeout",
            Status::Crashed => "crashed",
        };
        let table = opt(r.table, |v| {
            match v {
                Verdict::Works => "works",
                Verdict::Fails => "fails",
            }
            .to_string()
        });
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {table} | {status} | {} | {} | {} | {:.0} | {} | {} | {} |\n",
            r.guess,
            r.r1_km,
            r.v1_mps,
            r.gamma1_deg,
            r.inclination_deg,
            r.solver.to_uppercase(),
            opt(r.junction_iterations, |v| v.to_string()),
            opt(r.solver_iterations, |v| v.to_string()),
            opt(r.throttle_updates, |v| v.to_string()),
            r.wall_ms,
            opt(r.final_mass_kg, |v| format!("{v:.3}")),
            opt(r.pass, |p| format!("{p:?}").to_lowercase()),
            r.reason.as_deref().unwrap_or("").replace('|', "/"),
        ));
    }
    s
}

/// Render the matrix.
pub fn render(rows: &[MatrixRow], format: Format) -> Result<Vec<u8>, Error> {
    let other = |e: &dyn std::fmt::Display| Error::Output(e.to_string());
    match format {
        Format::Markdown => Ok(markdown(rows).into_bytes()),
        Format::Jsonl => {
            let mut out = Vec::new();
            for r in rows {
                serde_json::to_writer(&mut out, r).map_err(|e| other(&e))?;
                out.push(b'\n');
            }
            Ok(out)
        }
        Format::Csv => {
            let mut w = csv::Writer::from_writer(Vec::new());
            for r in rows {
                w.serialize(r).map_err(|e| other(&e))?;
            }
            w.into_inner().map_err(|e| other(&e))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::robustness::Pass;

    fn row(status: Status) -> MatrixRow {
        MatrixRow {
            mission: "m".into(),
            guess: 5,
            r1_km: 50.0,
            v1_mps: 2400.0,
            gamma1_deg: 30.0,
            inclination_deg: 47.0,
            solver: "fd".into(),
            table: Some(Verdict::Works),
            status,
            junction_iterations: Some(3),
            solver_iterations: Some(12),
            throttle_updates: Some(0),
            wall_ms: 12.4,
            final_mass_kg: Some(39000.1234),
            tau1_s: Some(164.0),
            final_s: Some(1100.0),
            pass: Some(Pass::Descending),
            reason: None,
            detail: None,
        }
    }

    #[test]
    fn builtin_tables_are_keyed_by_mission() {
        let t2 = builtin_guesses("ch7-m1").unwrap();
        let t3 = builtin_guesses("ch7-m2").unwrap();
        let t4 = builtin_guesses("ch7-m3").unwrap();
        assert!(builtin_guesses("ch6-m1").is_none());
        // Tables 7.2 and 7.3 share the guesses, not the verdicts (guess 5: FD works on
        // Mission 1, fails on Mission 2).
        for (a, b) in t2.iter().zip(&t3) {
            assert_eq!((a.id, &a.guess), (b.id, &b.guess));
        }
        assert_eq!(
            t2[4].table_works,
            Some(vec![EndoSolver::Fpi, EndoSolver::Fd])
        );
        assert_eq!(t3[4].table_works, Some(vec![EndoSolver::Fpi]));
        assert_eq!(t2[5].table_works, Some(vec![]));
        let ids: Vec<u32> = t4.iter().map(|g| g.id).collect();
        assert_eq!(ids, (9..=16).collect::<Vec<_>>());
    }

    #[test]
    fn renders_every_format_with_a_header() {
        let rows = [row(Status::Converged), row(Status::Timeout)];
        let csv = String::from_utf8(render(&rows, Format::Csv).unwrap()).unwrap();
        assert!(csv.starts_with(
            "mission,guess,r1_km,v1_mps,gamma1_deg,inclination_deg,solver,table,status,"
        ));
        assert!(csv
            .lines()
            .nth(1)
            .unwrap()
            .contains(",fd,works,converged,3,12,0,"));
        assert!(csv.lines().nth(2).unwrap().contains(",timeout,"));
        let jsonl = String::from_utf8(render(&rows, Format::Jsonl).unwrap()).unwrap();
        let back: MatrixRow = serde_json::from_str(jsonl.lines().next().unwrap()).unwrap();
        assert_eq!(back, rows[0]);
        let md = String::from_utf8(render(&rows, Format::Markdown).unwrap()).unwrap();
        assert_eq!(md.lines().count(), 4);
        assert!(md.contains("| 5 | 50 | 2400 | 30 | 47 | FD | works | converged | 3 | 12 | 0 | 12 | 39000.123 | descending |  |"));
    }
}
