//! The CCSDS messages of `oem.rs` in XML (CCSDS 505.0-B-2, NDM/XML 2.0, the unqualified
//! variant most tools read: no namespace, `xsi:noNamespaceSchemaLocation` naming the
//! master schema). The same keys, values and rounding as the KVN: an OEM has a `segment`
//! (`metadata`, `data` of `stateVector`s) per arc; an OPM one segment with one
//! `stateVector`. Contract: docs/output-format.md ("export").

use super::oem::{km, km_s, object_metadata, segment_arcs, segment_metadata, Arc};
use super::oem::{MessageInfo, State};
use crate::model::frames::epoch::ccsds_utc;
use std::fmt::Write;

/// The master schema of NDM/XML 2.0 (unqualified element names).
pub const NDM_XML_SCHEMA: &str =
    "https://sanaregistry.org/r/ndmxml_unqualified/ndmxml-2.0.0-master-2.0.xsd";

/// Text as XML character data: the five special characters escaped, and characters XML 1.0
/// does not allow (control characters but tab, newline, carriage return) replaced by U+FFFD.
pub fn xml_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if (c as u32) < 0x20 || c == '\u{fffe}' || c == '\u{ffff}' => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out
}

fn element(out: &mut String, indent: usize, key: &str, value: &str) {
    let _ = writeln!(out, "{:indent$}<{key}>{}</{key}>", "", xml_text(value));
}

fn open(out: &mut String, kind: &str, info: &MessageInfo) {
    let _ = writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        out,
        r#"<{kind} xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="{NDM_XML_SCHEMA}" id="CCSDS_{}_VERS" version="2.0">"#,
        kind.to_uppercase()
    );
    let _ = writeln!(out, "  <header>");
    for c in &info.comments {
        element(out, 4, "COMMENT", c);
    }
    element(out, 4, "CREATION_DATE", &ccsds_utc(info.creation));
    element(out, 4, "ORIGINATOR", "ascent");
    let _ = writeln!(out, "  </header>");
    let _ = writeln!(out, "  <body>");
}

fn state_vector(out: &mut String, info: &MessageInfo, s: &State) {
    let _ = writeln!(out, "        <stateVector>");
    element(out, 10, "EPOCH", &ccsds_utc(info.epoch.at(s.t_s)));
    for (k, x) in ["X", "Y", "Z"].iter().zip(s.r_m.iter()) {
        let _ = writeln!(out, r#"          <{k} units="km">{}</{k}>"#, km(*x));
    }
    for (k, x) in ["X_DOT", "Y_DOT", "Z_DOT"].iter().zip(s.v_mps.iter()) {
        let _ = writeln!(out, r#"          <{k} units="km/s">{}</{k}>"#, km_s(*x));
    }
    let _ = writeln!(out, "        </stateVector>");
}

/// The OEM in XML: one `segment` per arc of at least two states, as the KVN.
pub fn oem_xml(info: &MessageInfo, arcs: &[Arc]) -> String {
    let mut out = String::new();
    open(&mut out, "oem", info);
    for arc in segment_arcs(arcs) {
        let _ = writeln!(out, "    <segment>");
        let _ = writeln!(out, "      <metadata>");
        element(&mut out, 8, "COMMENT", &format!("arc: {}", arc.phase));
        for (key, value) in segment_metadata(info, arc) {
            element(&mut out, 8, key, &value);
        }
        let _ = writeln!(out, "      </metadata>");
        let _ = writeln!(out, "      <data>");
        for s in &arc.states {
            state_vector(&mut out, info, s);
        }
        let _ = writeln!(out, "      </data>");
        let _ = writeln!(out, "    </segment>");
    }
    out.push_str("  </body>\n</oem>\n");
    out
}

/// The OPM in XML of one state (the state vector only, as the KVN).
pub fn opm_xml(info: &MessageInfo, s: &State) -> String {
    let mut out = String::new();
    open(&mut out, "opm", info);
    let _ = writeln!(out, "    <segment>");
    let _ = writeln!(out, "      <metadata>");
    for (key, value) in object_metadata(info) {
        element(&mut out, 8, key, &value);
    }
    let _ = writeln!(out, "      </metadata>");
    let _ = writeln!(out, "      <data>");
    state_vector(&mut out, info, s);
    let _ = writeln!(out, "      </data>");
    let _ = writeln!(out, "    </segment>");
    out.push_str("  </body>\n</opm>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::frames::epoch::LiftoffEpoch;
    use crate::model::frames::standard::StandardFrame;
    use nalgebra::Vector3;

    fn info(name: &str) -> MessageInfo {
        MessageInfo {
            object_name: name.into(),
            object_id: "id-1".into(),
            frame: StandardFrame::Eme2000,
            epoch: LiftoffEpoch::parse("2026-06-01T12:00:00Z", 0.0).unwrap(),
            creation: LiftoffEpoch::parse("2026-01-01T00:00:00Z", 0.0)
                .unwrap()
                .utc,
            comments: vec!["a < b & c".into()],
        }
    }

    fn st(t_s: f64, x: f64) -> State {
        State {
            t_s,
            r_m: Vector3::new(x, -1.0, 2.0),
            v_mps: Vector3::new(7000.0, 0.5, -0.25),
        }
    }

    #[test]
    fn special_and_forbidden_characters_are_escaped() {
        assert_eq!(xml_text("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&apos;");
        assert_eq!(xml_text("bell\u{7}tab\t"), "bell\u{fffd}tab\t");
    }

    #[test]
    fn oem_xml_has_the_kvn_values_in_the_standard_layout() {
        let arcs = vec![
            Arc {
                phase: "s1".into(),
                states: vec![st(0.0, 6378137.0), st(0.5, 6378138.0)],
            },
            Arc {
                phase: "lone".into(),
                states: vec![st(0.5, 6378138.0)],
            },
        ];
        let x = oem_xml(&info("R&D <1>"), &arcs);
        assert!(x.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<oem "));
        assert!(x.contains(r#"id="CCSDS_OEM_VERS" version="2.0""#));
        assert!(x.contains("<COMMENT>a &lt; b &amp; c</COMMENT>"));
        assert!(x.contains("<OBJECT_NAME>R&amp;D &lt;1&gt;</OBJECT_NAME>"));
        assert!(x.contains("<REF_FRAME>EME2000</REF_FRAME>"));
        assert!(x.contains("<STOP_TIME>2026-06-01T12:00:00.500000000</STOP_TIME>"));
        assert!(x.contains("<INTERPOLATION_DEGREE>3</INTERPOLATION_DEGREE>"));
        assert!(x.contains(r#"<X units="km">6378.138000</X>"#));
        assert!(x.contains(r#"<Z_DOT units="km/s">-0.000250000</Z_DOT>"#));
        // One segment (the one-state arc has nothing to interpolate), two states.
        assert_eq!(x.matches("<segment>").count(), 1);
        assert_eq!(x.matches("<stateVector>").count(), 2);
        // Metadata in the standard's order.
        let order = [
            "OBJECT_NAME",
            "OBJECT_ID",
            "CENTER_NAME",
            "REF_FRAME",
            "TIME_SYSTEM",
        ];
        let pos: Vec<usize> = order
            .iter()
            .map(|k| x.find(&format!("<{k}>")).unwrap())
            .collect();
        assert!(pos.windows(2).all(|w| w[0] < w[1]), "{pos:?}");
        assert!(x.ends_with("  </body>\n</oem>\n"));
        let opm = opm_xml(&info("v"), &arcs[0].states[1]);
        assert!(opm.contains(r#"id="CCSDS_OPM_VERS" version="2.0""#));
        assert!(opm.contains("<EPOCH>2026-06-01T12:00:00.500000000</EPOCH>"));
        assert_eq!(opm.matches("<stateVector>").count(), 1);
    }
}
