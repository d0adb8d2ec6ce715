//! `ascent export`: a `plan` or `fly` output directory (summary.json + profile.csv) as a
//! CCSDS message (docs/output-format.md, "export"): the profile's states rotated from the
//! model's ECI into a standard frame ([`crate::model::frames::standard`]) and written as an OEM
//! (every row, one segment per continuous arc) or an OPM (the last row: the insertion).

use crate::error::{Error, InputError};
use crate::model::frames::epoch::LiftoffEpoch;
use crate::model::frames::standard::{eci_to_frame, StandardFrame};
use crate::output::ndm_xml::{oem_xml, opm_xml};
use crate::output::oem::{oem_kvn, opm_kvn, split_arcs, MessageInfo, State};
use crate::output::plot::run::{read_profile, read_text};
use nalgebra::Vector3;
use std::path::Path;

/// Which message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MessageKind {
    /// Orbit Ephemeris Message: the whole trajectory.
    Oem,
    /// Orbit Parameter Message: the state at the last row (cut-off / insertion).
    Opm,
}

/// How the message is written (CCSDS 502.0-B-2 KVN, or NDM/XML 2.0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    Kvn,
    Xml,
}

/// Options of one export.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportOptions {
    pub kind: MessageKind,
    pub encoding: Encoding,
    pub frame: StandardFrame,
    /// Replaces the summary's epoch (`frame.epoch_utc`) when given.
    pub epoch: Option<LiftoffEpoch>,
    /// OBJECT_NAME; the summary's `mission` by default.
    pub object_name: Option<String>,
    /// OBJECT_ID; the object name by default.
    pub object_id: Option<String>,
}

/// What the export takes from summary.json.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFrame {
    pub mission: String,
    pub earth_rotation_rad_s: f64,
    pub epoch: Option<LiftoffEpoch>,
    /// `events.tau1_s`, `meco_s`, `oms_s`, `final_s` that are numbers, and `events.staging_s[]`.
    pub events: Vec<f64>,
}

fn bad(file: &str, field: &str, msg: impl Into<String>) -> Error {
    Error::Input(InputError::new(file, field, msg))
}

/// Read `mission`, `frame.*` and `events.*` of a summary.json.
pub fn read_run_frame(path: &Path) -> Result<RunFrame, Error> {
    let file = path.display().to_string();
    let text = read_text(path)?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        Error::Input(
            InputError::new(&file, "", format!("not valid JSON: {e}")).at(e.line(), e.column()),
        )
    })?;
    let mission = v
        .get("mission")
        .and_then(|m| m.as_str())
        .ok_or_else(|| bad(&file, "mission", "expected the mission name (a string)"))?
        .to_string();
    let frame = v.get("frame").filter(|f| f.is_object()).ok_or_else(|| {
        bad(
            &file,
            "frame",
            "no frame block (the Earth rotation rate and the lift-off epoch): written by an \
             older ascent; re-run plan or fly",
        )
    })?;
    let earth_rotation_rad_s = frame
        .get("earth_rotation_rad_s")
        .and_then(|w| w.as_f64())
        .filter(|w| w.is_finite())
        .ok_or_else(|| {
            bad(
                &file,
                "frame.earth_rotation_rad_s",
                "expected a number (rad/s)",
            )
        })?;
    let epoch = match frame.get("epoch_utc") {
        None | Some(serde_json::Value::Null) => None,
        Some(serde_json::Value::String(s)) => {
            let dut1 = match frame.get("ut1_minus_utc_s") {
                None | Some(serde_json::Value::Null) => 0.0,
                Some(x) => x.as_f64().ok_or_else(|| {
                    bad(
                        &file,
                        "frame.ut1_minus_utc_s",
                        "expected a number (s) or null",
                    )
                })?,
            };
            Some(LiftoffEpoch::parse(s, dut1).map_err(|m| bad(&file, "frame.epoch_utc", m))?)
        }
        Some(other) => {
            return Err(bad(
                &file,
                "frame.epoch_utc",
                format!("expected an ISO 8601 UTC string or null, found {other}"),
            ))
        }
    };
    let mut events: Vec<f64> = ["tau1_s", "meco_s", "oms_s", "final_s"]
        .iter()
        .filter_map(|k| {
            v.get("events")
                .and_then(|e| e.get(*k))
                .and_then(|t| t.as_f64())
        })
        .collect();
    // The stagings inside the atmosphere (a plan from lift-off; absent in older files).
    if let Some(list) = v
        .get("events")
        .and_then(|e| e.get("staging_s"))
        .and_then(|l| l.as_array())
    {
        events.extend(list.iter().filter_map(|t| t.as_f64()));
    }
    Ok(RunFrame {
        mission,
        earth_rotation_rad_s,
        epoch,
        events,
    })
}

/// The profile's rows as (phase, ECI state).
fn read_states(path: &Path) -> Result<Vec<(String, State)>, Error> {
    let file = path.display().to_string();
    let p = read_profile(path)?;
    let col = |name: &str| {
        p.column(name).ok_or_else(|| {
            bad(
                &file,
                name,
                format!("no {name} column (numbers) in the header"),
            )
        })
    };
    let (x, y, z) = (col("x_m")?, col("y_m")?, col("z_m")?);
    let (vx, vy, vz) = (col("vx_mps")?, col("vy_mps")?, col("vz_mps")?);
    let phase = p
        .phase
        .as_ref()
        .ok_or_else(|| bad(&file, "phase", "no phase column in the header"))?;
    let mut rows = Vec::with_capacity(p.t_s.len());
    for k in 0..p.t_s.len() {
        let r = Vector3::new(x[k], y[k], z[k]);
        let v = Vector3::new(vx[k], vy[k], vz[k]);
        if !(r.iter().chain(v.iter()).all(|c| c.is_finite())) {
            return Err(bad(
                &file,
                "",
                format!(
                    "data row {} (t_s = {}): a position or velocity is empty",
                    k + 1,
                    p.t_s[k]
                ),
            ));
        }
        rows.push((
            phase[k].clone(),
            State {
                t_s: p.t_s[k],
                r_m: r,
                v_mps: v,
            },
        ));
    }
    Ok(rows)
}

/// The message text for the run in `dir`.
pub fn export(dir: &Path, opts: &ExportOptions) -> Result<String, Error> {
    let summary_path = dir.join("summary.json");
    let run = read_run_frame(&summary_path)?;
    let epoch = opts.epoch.or(run.epoch).ok_or_else(|| {
        bad(
            &summary_path.display().to_string(),
            "frame.epoch_utc",
            "no lift-off epoch: the run's mission has no epoch_utc and --epoch is not given, so \
             no frame can be written: every CCSDS message has UTC time tags, and the EME2000 and \
             GCRF states also need the Earth's orientation at lift-off (the ECEF states alone \
             do not)",
        )
    })?;
    let rows = read_states(&dir.join("profile.csv"))?;
    let w = run.earth_rotation_rad_s;
    let converted: Vec<(String, State)> = rows
        .into_iter()
        .map(|(phase, s)| {
            let (r, v) = eci_to_frame(opts.frame, s.t_s, w, Some(&epoch), &s.r_m, &s.v_mps)
                .expect("the epoch is given");
            (
                phase,
                State {
                    t_s: s.t_s,
                    r_m: r,
                    v_mps: v,
                },
            )
        })
        .collect();
    let object_name = opts.object_name.clone().unwrap_or(run.mission.clone());
    let chain = match opts.frame {
        StandardFrame::Ecef => "ECEF = R3(omega_E t) ECI (the model's rotating sphere; no polar motion)",
        StandardFrame::Eme2000 => {
            "EME2000 = P^T N^T R3(-GAST) ECEF, ECEF = R3(omega_E t) ECI (IAU 1976/1980, no polar motion)"
        }
        StandardFrame::Gcrf => {
            "GCRF = B^T P^T N^T R3(-GAST) ECEF, ECEF = R3(omega_E t) ECI (IAU 1976/1980 with frame bias, no polar motion)"
        }
    };
    let info = MessageInfo {
        object_id: opts.object_id.clone().unwrap_or(object_name.clone()),
        object_name,
        frame: opts.frame,
        epoch,
        creation: hifitime::Epoch::now().unwrap_or(epoch.utc),
        comments: vec![
            format!(
                "ascent {} export of mission {}: states at the rows of profile.csv",
                env!("CARGO_PKG_VERSION"),
                run.mission
            ),
            format!(
                "lift-off {} (UT1 - UTC = {} s); omega_E = {} rad/s",
                epoch.iso_utc(),
                epoch.ut1_minus_utc_s,
                w
            ),
            chain.to_string(),
        ],
    };
    Ok(match opts.kind {
        MessageKind::Oem => {
            let arcs = split_arcs(&converted, &run.events);
            match opts.encoding {
                Encoding::Kvn => oem_kvn(&info, &arcs),
                Encoding::Xml => oem_xml(&info, &arcs),
            }
        }
        MessageKind::Opm => {
            let last = converted.last().map(|(_, s)| *s).ok_or_else(|| {
                bad(
                    &dir.join("profile.csv").display().to_string(),
                    "",
                    "no rows",
                )
            })?;
            match opts.encoding {
                Encoding::Kvn => opm_kvn(&info, &last),
                Encoding::Xml => opm_xml(&info, &last),
            }
        }
    })
}
