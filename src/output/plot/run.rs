//! Reading one run directory (`summary.json` + `profile.csv`, docs/output-format.md) for
//! `ascent plot`. Every problem is an [`InputError`] that names the file and, for the
//! profile, the line and column.

use crate::error::InputError;
use std::collections::BTreeMap;
use std::path::Path;

/// A marked instant of the flight (staging, coast start or end, cut-off).
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    pub t_s: f64,
    pub label: String,
}

/// The columns of a profile.csv: `t_s`, every other numeric column by name, and the
/// `phase` text column when present. An empty field reads as NaN (a gap in the curve).
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    pub t_s: Vec<f64>,
    pub phase: Option<Vec<String>>,
    columns: BTreeMap<String, Vec<f64>>,
}

impl Profile {
    /// A profile from its columns (each as long as `t_s`).
    pub fn new(
        t_s: Vec<f64>,
        phase: Option<Vec<String>>,
        columns: BTreeMap<String, Vec<f64>>,
    ) -> Self {
        Self {
            t_s,
            phase,
            columns,
        }
    }

    /// A numeric column by its name, or None when the file has no such column or only
    /// empty fields in it.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .get(name)
            .filter(|c| c.iter().any(|v| v.is_finite()))
            .map(Vec::as_slice)
    }
}

/// One run to draw: its legend label, the mission name, its events and its profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub label: String,
    pub mission: String,
    pub events: Vec<Event>,
    pub profile: Profile,
}

/// What `ascent plot` takes from summary.json: the mission name and the event times.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryInfo {
    pub mission: Option<String>,
    pub events: Vec<Event>,
}

/// Read `DIR/summary.json` and `DIR/profile.csv`; `label` names the run in the legend.
pub fn read_run(dir: &Path, label: &str) -> Result<Run, InputError> {
    let summary = read_summary(&dir.join("summary.json"))?;
    let profile = read_profile(&dir.join("profile.csv"))?;
    let mut events = summary.events;
    let extra: Vec<Event> = phase_changes(&profile)
        .into_iter()
        .filter(|p| events.iter().all(|e| (e.t_s - p.t_s).abs() > 1e-3))
        .collect();
    events.extend(extra);
    events.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    Ok(Run {
        label: label.to_string(),
        mission: summary.mission.unwrap_or_else(|| label.to_string()),
        events,
        profile,
    })
}

/// The largest run file read (summary.json, profile.csv, cycles.csv): far above what a
/// flight writes (a ch6-m7 flight's profile.csv is about 0.2 MiB), low enough that a wrong
/// path (a disk image, /dev/zero through a link) is refused instead of filling the memory.
pub const MAX_RUN_FILE_BYTES: u64 = 256 << 20;

/// The text of a regular UTF-8 file of at most [`MAX_RUN_FILE_BYTES`].
pub fn read_text(path: &Path) -> Result<String, InputError> {
    use std::io::Read as _;
    let file = path.display().to_string();
    let bad = |m: String| InputError::new(&file, "", m);
    let meta = std::fs::metadata(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    if !meta.is_file() {
        return Err(bad(
            "not a regular file (a directory, a device, a FIFO or a socket); expected a file an ascent run wrote".into(),
        ));
    }
    let too_big = || {
        bad(format!(
            "it has more than {MAX_RUN_FILE_BYTES} bytes ({} MiB); expected a file an ascent run wrote",
            MAX_RUN_FILE_BYTES >> 20
        ))
    };
    if meta.len() > MAX_RUN_FILE_BYTES {
        return Err(too_big());
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_RUN_FILE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| bad(format!("cannot read: {e}")))?;
    if bytes.len() as u64 > MAX_RUN_FILE_BYTES {
        return Err(too_big());
    }
    String::from_utf8(bytes).map_err(|_| bad("it is not UTF-8 text".into()))
}

/// The summary's events (`events.tau1_s`, `meco_s`, `oms_s`, `final_s`; null or absent
/// ones are skipped) and `mission`.
pub fn read_summary(path: &Path) -> Result<SummaryInfo, InputError> {
    let file = path.display().to_string();
    let text = read_text(path)?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        InputError::new(&file, "", format!("not valid JSON: {e}")).at(e.line(), e.column())
    })?;
    let obj = v
        .as_object()
        .ok_or_else(|| InputError::new(&file, "", "expected a JSON object"))?;
    let mission = match obj.get("mission") {
        None | Some(serde_json::Value::Null) => None,
        Some(serde_json::Value::String(s)) => Some(s.clone()),
        Some(other) => {
            return Err(InputError::new(
                &file,
                "mission",
                format!("expected a string, found {other}"),
            ))
        }
    };
    let mut events = Vec::new();
    if let Some(ev) = obj.get("events").filter(|e| !e.is_null()) {
        for (key, label) in [
            ("tau1_s", "tau1"),
            ("meco_s", "MECO"),
            ("oms_s", "coast end"),
            ("final_s", "cut-off"),
        ] {
            match ev.get(key) {
                None | Some(serde_json::Value::Null) => {}
                Some(x) => match x.as_f64().filter(|t| t.is_finite()) {
                    Some(t_s) => events.push(Event {
                        t_s,
                        label: label.to_string(),
                    }),
                    None => {
                        return Err(InputError::new(
                            &file,
                            format!("events.{key}"),
                            format!("expected a time in seconds or null, found {x}"),
                        ))
                    }
                },
            }
        }
    }
    Ok(SummaryInfo { mission, events })
}

/// Read profile.csv: a header naming the columns (`t_s` required), then rows of numbers
/// (the `phase` column is text).
pub fn read_profile(path: &Path) -> Result<Profile, InputError> {
    let file = path.display().to_string();
    let text = read_text(path)?;
    let mut rdr = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let csv_err = |e: csv::Error| {
        let err = InputError::new(&file, "", format!("malformed CSV: {e}"));
        match e.position() {
            Some(p) => err.at(p.line() as usize, 1),
            None => err,
        }
    };
    let header: Vec<String> = rdr
        .headers()
        .map_err(csv_err)?
        .iter()
        .map(|h| h.trim().to_string())
        .collect();
    let t_col = header
        .iter()
        .position(|h| h == "t_s")
        .ok_or_else(|| InputError::new(&file, "t_s", "no t_s column in the header").at(1, 1))?;
    let phase_col = header.iter().position(|h| h == "phase");
    let mut numeric: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    let mut phase = phase_col.map(|_| Vec::new());
    for record in rdr.records() {
        let record = record.map_err(csv_err)?;
        let line = record.position().map_or(0, |p| p.line() as usize);
        for (k, field) in record.iter().enumerate() {
            if Some(k) == phase_col {
                if let Some(p) = phase.as_mut() {
                    p.push(field.to_string());
                }
                continue;
            }
            let field = field.trim();
            let value = if field.is_empty() {
                f64::NAN
            } else {
                field.parse::<f64>().map_err(|_| {
                    InputError::new(
                        &file,
                        &header[k],
                        format!(
                            "row {line} column {}: expected a number, found '{field}'",
                            k + 1
                        ),
                    )
                    .at(line, k + 1)
                })?
            };
            if k == t_col && !value.is_finite() {
                return Err(InputError::new(
                    &file,
                    "t_s",
                    format!("row {line}: expected a finite time, found '{field}'"),
                )
                .at(line, k + 1));
            }
            numeric[k].push(value);
        }
    }
    let t_s = std::mem::take(&mut numeric[t_col]);
    if t_s.is_empty() {
        return Err(InputError::new(&file, "", "no data rows after the header"));
    }
    let columns = header
        .into_iter()
        .zip(numeric)
        .enumerate()
        .filter(|(k, _)| *k != t_col && Some(*k) != phase_col)
        .map(|(_, c)| c)
        .collect();
    Ok(Profile {
        t_s,
        phase,
        columns,
    })
}

/// Phase changes in the profile as events: `staging`, `coast start`, `coast end`, at the
/// last row of the ending phase (the profile has a row at every event).
fn phase_changes(profile: &Profile) -> Vec<Event> {
    let Some(phase) = &profile.phase else {
        return Vec::new();
    };
    phase
        .windows(2)
        .zip(&profile.t_s)
        .filter(|(w, _)| w[0] != w[1])
        .map(|(w, &t_s)| Event {
            t_s,
            label: if w[1] == "coast" {
                "coast start".to_string()
            } else if w[0] == "coast" {
                "coast end".to_string()
            } else {
                "staging".to_string()
            },
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) {
        std::fs::create_dir_all(dir).unwrap();
        std::fs::write(dir.join(name), text).unwrap();
    }

    fn tmp(tag: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("ascent-plot-run-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn reads_columns_phases_and_events() {
        let d = tmp("ok");
        write(
            &d,
            "summary.json",
            r#"{"mission":"m","events":{"tau1_s":0.0,"meco_s":1.0,"oms_s":null,"final_s":3.0}}"#,
        );
        write(
            &d,
            "profile.csv",
            "t_s,phase,q_pa\n0,s1,\n1,s1,2.5\n2,coast,3\n3,s3,4\n",
        );
        let run = read_run(&d, "r").unwrap();
        assert_eq!(run.mission, "m");
        assert_eq!(run.profile.t_s, vec![0.0, 1.0, 2.0, 3.0]);
        let q = run.profile.column("q_pa").unwrap();
        assert!(q[0].is_nan() && q[1] == 2.5);
        assert!(run.profile.column("alpha_deg").is_none());
        let labels: Vec<(f64, &str)> = run
            .events
            .iter()
            .map(|e| (e.t_s, e.label.as_str()))
            .collect();
        // The phase change at 1 s coincides with MECO and is dropped; 2 s is the coast end
        // (the last coast row).
        assert_eq!(
            labels,
            vec![
                (0.0, "tau1"),
                (1.0, "MECO"),
                (2.0, "coast end"),
                (3.0, "cut-off")
            ]
        );
    }

    #[test]
    fn bad_number_names_row_and_column() {
        let d = tmp("bad");
        write(&d, "profile.csv", "t_s,phase,q_pa\n0,s1,1\n1,s1,x\n");
        let e = read_profile(&d.join("profile.csv")).unwrap_err();
        assert_eq!(e.field, "q_pa");
        assert_eq!(e.location, ":3:3");
        assert!(e.message.contains("row 3 column 3"), "{e}");
    }

    #[test]
    fn ragged_row_and_missing_time_column_are_errors() {
        let d = tmp("ragged");
        write(&d, "profile.csv", "t_s,q_pa\n0,1\n1\n");
        let e = read_profile(&d.join("profile.csv")).unwrap_err();
        assert!(
            e.message.contains("malformed CSV") && e.location == ":3:1",
            "{e}"
        );
        write(&d, "p2.csv", "time,q_pa\n0,1\n");
        let e = read_profile(&d.join("p2.csv")).unwrap_err();
        assert_eq!(e.field, "t_s");
    }

    #[test]
    fn bad_json_and_bad_event_are_errors() {
        let d = tmp("json");
        write(&d, "a.json", "{\"mission\": \"m\",\n \"events\": {");
        let e = read_summary(&d.join("a.json")).unwrap_err();
        assert!(e.location.starts_with(":2:"), "{e}");
        write(&d, "b.json", r#"{"events":{"final_s":"late"}}"#);
        let e = read_summary(&d.join("b.json")).unwrap_err();
        assert_eq!(e.field, "events.final_s");
    }

    #[test]
    fn directories_and_oversized_files_are_refused_before_reading() {
        let d = tmp("cap");
        std::fs::create_dir_all(&d).unwrap();
        let e = read_profile(&d).unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
        // A sparse file one byte over the cap: refused from its length, never read.
        let big = d.join("big.csv");
        let f = std::fs::File::create(&big).unwrap();
        f.set_len(MAX_RUN_FILE_BYTES + 1).unwrap();
        let e = read_profile(&big).unwrap_err();
        assert!(e.to_string().contains("more than 268435456 bytes"), "{e}");
        let _ = std::fs::remove_file(&big);
        std::fs::write(d.join("bin.csv"), [0x74, 0xff, 0xfe]).unwrap();
        let e = read_profile(&d.join("bin.csv")).unwrap_err();
        assert!(e.to_string().contains("not UTF-8"), "{e}");
    }
}
