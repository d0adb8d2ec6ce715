//! CCSDS Orbit Data Messages (CCSDS 502.0-B-2, "ODM" 2.0) in KVN: the Orbit Ephemeris
//! Message (OEM) of a trajectory, one segment per continuous arc, and the Orbit Parameter
//! Message (OPM) of one state (the same messages in XML: `ndm_xml.rs`). States in km and km/s as the standard requires; time tags
//! in UTC (`YYYY-MM-DDThh:mm:ss.fffffffff`). Contract: docs/output-format.md ("export").

use crate::model::frames::epoch::{ccsds_utc, LiftoffEpoch};
use crate::model::frames::standard::StandardFrame;
use hifitime::Epoch;
use nalgebra::Vector3;
use std::fmt::Write;

/// One state: seconds from lift-off, position (m) and velocity (m/s) in the message's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    pub t_s: f64,
    pub r_m: Vector3<f64>,
    pub v_mps: Vector3<f64>,
}

/// A continuous arc of the trajectory (one OEM segment): the states between two events
/// where the acceleration jumps (staging, coast start or end), both ends included.
#[derive(Debug, Clone, PartialEq)]
pub struct Arc {
    /// The thrust segment's name or `coast` (a COMMENT of the segment).
    pub phase: String,
    pub states: Vec<State>,
}

/// What the header and metadata say.
#[derive(Debug, Clone, PartialEq)]
pub struct MessageInfo {
    pub object_name: String,
    pub object_id: String,
    pub frame: StandardFrame,
    pub epoch: LiftoffEpoch,
    pub creation: Epoch,
    /// Header comments (one line each).
    pub comments: Vec<String>,
}

/// The degree of the Hermite interpolation the OEM announces: cubic between neighbouring
/// rows (positions and velocities at both ends).
pub const INTERPOLATION_DEGREE: usize = 3;

/// Split a profile into arcs. `rows` are (t_s, phase, state) in profile order; `events`
/// are the instants where the motion is not smooth (the summary's `events.*`). A new arc
/// starts at each change of phase; the row at the event instant (the profile has one,
/// labelled with either phase) ends the old arc and starts the new one, the state being
/// continuous there. Rows repeating the time of the row before in the same phase are
/// dropped (a duplicated event row); at the same time in a new phase the arcs meet there.
pub fn split_arcs(rows: &[(String, State)], events: &[f64]) -> Vec<Arc> {
    let mut arcs: Vec<Arc> = Vec::new();
    let at_event = |t: f64| {
        events
            .iter()
            .any(|e| (e - t).abs() <= 1e-9 * t.abs().max(1.0))
    };
    for (phase, s) in rows {
        let Some(cur) = arcs.last_mut() else {
            arcs.push(Arc {
                phase: phase.clone(),
                states: vec![*s],
            });
            continue;
        };
        let last = *cur.states.last().expect("arcs are never empty");
        if *phase == cur.phase {
            if s.t_s > last.t_s {
                cur.states.push(*s);
            }
            continue;
        }
        // A change of phase between `last` and `s`.
        let mut next = Arc {
            phase: phase.clone(),
            states: Vec::new(),
        };
        if s.t_s <= last.t_s {
            // The same instant twice (before and after the event): the arcs meet there.
            next.states.push(*s);
        } else if at_event(s.t_s) && !at_event(last.t_s) {
            // The event row carries the new phase: it also ends the old arc.
            cur.states.push(*s);
            next.states.push(*s);
        } else if at_event(last.t_s) {
            // The event row carries the old phase: it also starts the new arc.
            next.states.push(last);
            next.states.push(*s);
        } else {
            next.states.push(*s);
        }
        arcs.push(next);
    }
    arcs
}

pub(super) fn km(x: f64) -> String {
    format!("{:.6}", x / 1e3)
}

pub(super) fn km_s(x: f64) -> String {
    format!("{:.9}", x / 1e3)
}

fn header(out: &mut String, kind: &str, info: &MessageInfo) {
    let _ = writeln!(out, "CCSDS_{kind}_VERS = 2.0");
    for c in &info.comments {
        let _ = writeln!(out, "COMMENT {c}");
    }
    let _ = writeln!(out, "CREATION_DATE = {}", ccsds_utc(info.creation));
    let _ = writeln!(out, "ORIGINATOR = ascent");
}

/// The arcs an OEM has a segment for: those with at least two states (an arc of one
/// state has nothing to interpolate).
pub fn segment_arcs(arcs: &[Arc]) -> impl Iterator<Item = &Arc> {
    arcs.iter().filter(|a| a.states.len() >= 2)
}

/// The object's keys, in the order both messages' metadata give them.
pub fn object_metadata(info: &MessageInfo) -> Vec<(&'static str, String)> {
    vec![
        ("OBJECT_NAME", info.object_name.clone()),
        ("OBJECT_ID", info.object_id.clone()),
        ("CENTER_NAME", "EARTH".to_string()),
        ("REF_FRAME", info.frame.ccsds_name().to_string()),
        ("TIME_SYSTEM", "UTC".to_string()),
    ]
}

/// An OEM segment's metadata keys and values after its COMMENT, in the standard's order
/// (CCSDS 502.0-B-2 Table 5-3).
pub fn segment_metadata(info: &MessageInfo, arc: &Arc) -> Vec<(&'static str, String)> {
    let first = arc.states[0].t_s;
    let last = arc.states[arc.states.len() - 1].t_s;
    let mut m = object_metadata(info);
    m.extend([
        ("START_TIME", ccsds_utc(info.epoch.at(first))),
        ("STOP_TIME", ccsds_utc(info.epoch.at(last))),
        ("INTERPOLATION", "HERMITE".to_string()),
        ("INTERPOLATION_DEGREE", INTERPOLATION_DEGREE.to_string()),
    ]);
    m
}

/// The OEM in KVN: header, then per arc a META block and the ephemeris lines
/// `epoch x y z x_dot y_dot z_dot` (km, km/s). Arcs with fewer than two states are left
/// out (nothing to interpolate).
pub fn oem_kvn(info: &MessageInfo, arcs: &[Arc]) -> String {
    let mut out = String::new();
    header(&mut out, "OEM", info);
    for arc in segment_arcs(arcs) {
        out.push('\n');
        let _ = writeln!(out, "META_START");
        let _ = writeln!(out, "COMMENT arc: {}", arc.phase);
        for (key, value) in segment_metadata(info, arc) {
            let _ = writeln!(out, "{key} = {value}");
        }
        let _ = writeln!(out, "META_STOP");
        out.push('\n');
        for s in &arc.states {
            let _ = writeln!(
                out,
                "{} {} {} {} {} {} {}",
                ccsds_utc(info.epoch.at(s.t_s)),
                km(s.r_m.x),
                km(s.r_m.y),
                km(s.r_m.z),
                km_s(s.v_mps.x),
                km_s(s.v_mps.y),
                km_s(s.v_mps.z)
            );
        }
    }
    out
}

/// The OPM in KVN of one state (the state vector only; no elements, covariance or
/// manoeuvres).
pub fn opm_kvn(info: &MessageInfo, s: &State) -> String {
    let mut out = String::new();
    header(&mut out, "OPM", info);
    for (key, value) in object_metadata(info) {
        let _ = writeln!(out, "{key} = {value}");
    }
    let _ = writeln!(out, "EPOCH = {}", ccsds_utc(info.epoch.at(s.t_s)));
    for (k, x) in ["X", "Y", "Z"].iter().zip(s.r_m.iter()) {
        let _ = writeln!(out, "{k} = {} [km]", km(*x));
    }
    for (k, x) in ["X_DOT", "Y_DOT", "Z_DOT"].iter().zip(s.v_mps.iter()) {
        let _ = writeln!(out, "{k} = {} [km/s]", km_s(*x));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn st(t_s: f64, x: f64) -> State {
        State {
            t_s,
            r_m: Vector3::new(x, 0.0, 0.0),
            v_mps: Vector3::zeros(),
        }
    }

    fn times(a: &Arc) -> Vec<f64> {
        a.states.iter().map(|s| s.t_s).collect()
    }

    #[test]
    fn arcs_share_the_event_row() {
        let p = |s: &str| s.to_string();
        // Event row labelled with the new phase (t = 2.5), then with the old one (t = 4),
        // then a duplicated instant (t = 6 twice) and a duplicated row in one phase (t = 1).
        let rows = vec![
            (p("s1"), st(0.0, 0.0)),
            (p("s1"), st(1.0, 1.0)),
            (p("s1"), st(1.0, 1.0)),
            (p("s1"), st(2.0, 2.0)),
            (p("s2"), st(2.5, 2.5)),
            (p("s2"), st(3.0, 3.0)),
            (p("s2"), st(4.0, 4.0)),
            (p("coast"), st(5.0, 5.0)),
            (p("coast"), st(6.0, 6.0)),
            (p("s3"), st(6.0, 6.0)),
            (p("s3"), st(7.0, 7.0)),
        ];
        let arcs = split_arcs(&rows, &[2.5, 4.0, 6.0]);
        assert_eq!(arcs.len(), 4);
        assert_eq!(times(&arcs[0]), vec![0.0, 1.0, 2.0, 2.5]);
        assert_eq!(times(&arcs[1]), vec![2.5, 3.0, 4.0]);
        assert_eq!(times(&arcs[2]), vec![4.0, 5.0, 6.0]);
        assert_eq!(times(&arcs[3]), vec![6.0, 7.0]);
        assert_eq!(arcs[2].phase, "coast");
    }

    #[test]
    fn kvn_layout() {
        let info = MessageInfo {
            object_name: "test".into(),
            object_id: "test-1".into(),
            frame: StandardFrame::Gcrf,
            epoch: LiftoffEpoch::parse("2026-06-01T12:00:00Z", 0.0).unwrap(),
            creation: LiftoffEpoch::parse("2026-01-01T00:00:00Z", 0.0)
                .unwrap()
                .utc,
            comments: vec!["hello".into()],
        };
        let arcs = vec![Arc {
            phase: "s1".into(),
            states: vec![st(0.0, 6378137.0), st(0.5, 6378138.0)],
        }];
        let text = oem_kvn(&info, &arcs);
        assert!(text.starts_with("CCSDS_OEM_VERS = 2.0\nCOMMENT hello\n"));
        assert!(text.contains("REF_FRAME = GCRF\n"));
        assert!(text.contains("START_TIME = 2026-06-01T12:00:00.000000000\n"));
        assert!(text.contains("STOP_TIME = 2026-06-01T12:00:00.500000000\n"));
        assert!(text.contains(
            "2026-06-01T12:00:00.500000000 6378.138000 0.000000 0.000000 0.000000000 0.000000000 0.000000000\n"
        ));
        let opm = opm_kvn(&info, &arcs[0].states[1]);
        assert!(opm.contains("EPOCH = 2026-06-01T12:00:00.500000000\nX = 6378.138000 [km]\n"));
    }
}
