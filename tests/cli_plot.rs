//! `ascent plot` and `ascent sweep --plot` end to end through the binary: the SVG parses,
//! carries the panel titles, the legend and the notes; bad input exits 2 naming the file.

mod common;
use common::cli::{ascent, shipped as mission, tmpdir_created as tmpdir};
use std::path::Path;
use std::process::Output;

fn ok(out: Output) -> Output {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// `ascent plan MISSION -o DIR`.
fn plan(mission_file: &str, dir: &Path) {
    ok(ascent()
        .arg("plan")
        .arg(mission(mission_file))
        .arg("-o")
        .arg(dir)
        .output()
        .unwrap());
}

/// Parse an SVG document and return every text element's content, trimmed.
fn svg_texts(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.starts_with("<svg"), "{}", &text[..text.len().min(80)]);
    let doc = roxmltree::Document::parse(&text).expect("well-formed SVG");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

#[test]
fn sheet_from_a_real_plan_has_every_panel_and_the_events() {
    let d = tmpdir("sheet");
    let run = d.join("m1");
    plan("ch6-m1.toml", &run);
    let out = ok(ascent()
        .arg("plot")
        .arg(&run)
        .arg("--mission")
        .arg(mission("ch6-m1.toml"))
        .output()
        .unwrap());
    assert!(String::from_utf8_lossy(&out.stdout).contains("plot.svg"));
    let texts = svg_texts(&run.join("plot.svg"));
    for panel in ascent::output::plot::layout::SHEET {
        assert!(
            texts.iter().any(|t| t == panel.title),
            "no panel '{}'",
            panel.title
        );
    }
    for event in ["MECO", "coast end", "cut-off"] {
        assert!(texts.iter().any(|t| t == event), "no event '{event}'");
    }
    // Table 6.1's vehicle: 18 194 Pa.
    assert!(texts.iter().any(|t| t == "q limit 18.194 kPa"), "{texts:?}");
    assert!(!texts.iter().any(|t| t.starts_with("n/a")), "{texts:?}");
}

#[test]
fn overlay_has_a_legend_with_both_runs() {
    let d = tmpdir("overlay");
    plan("ch6-m1.toml", &d.join("low"));
    plan("ch6-m2.toml", &d.join("circular"));
    let svg = d.join("both.svg");
    ok(ascent()
        .arg("plot")
        .arg(d.join("low"))
        .arg(d.join("circular"))
        .arg("-o")
        .arg(&svg)
        .output()
        .unwrap());
    let texts = svg_texts(&svg);
    assert!(texts.iter().any(|t| t == "low (ch6-m1)"), "{texts:?}");
    assert!(texts.iter().any(|t| t == "circular (ch6-m2)"), "{texts:?}");
    // Without --mission there is no q limit to draw.
    assert!(!texts.iter().any(|t| t.starts_with("q limit")));
}

#[test]
fn absent_columns_are_noted_not_fatal() {
    let d = tmpdir("na");
    let run = d.join("m1");
    plan("ch6-m1.toml", &run);
    // Drop alpha_deg and q_pa from the profile, as a profile without aerodynamics would.
    let csv = std::fs::read_to_string(run.join("profile.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let drop: Vec<usize> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| **h == "alpha_deg" || **h == "q_pa")
        .map(|(k, _)| k)
        .collect();
    assert_eq!(drop.len(), 2);
    let stripped: String = csv
        .lines()
        .map(|l| {
            let f: Vec<&str> = l
                .split(',')
                .enumerate()
                .filter(|(k, _)| !drop.contains(k))
                .map(|(_, f)| f)
                .collect();
            f.join(",") + "\n"
        })
        .collect();
    std::fs::write(run.join("profile.csv"), stripped).unwrap();
    ok(ascent().arg("plot").arg(&run).output().unwrap());
    let texts = svg_texts(&run.join("plot.svg"));
    assert!(
        texts.iter().any(|t| t == "n/a: m1 has no alpha_deg"),
        "{texts:?}"
    );
    assert!(
        texts.iter().any(|t| t == "n/a: m1 has no q_pa"),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t == "Altitude"));
}

#[test]
fn missing_profile_exits_2_naming_the_file() {
    let d = tmpdir("missing");
    let run = d.join("m1");
    plan("ch6-m1.toml", &run);
    std::fs::remove_file(run.join("profile.csv")).unwrap();
    let out = ascent().arg("plot").arg(&run).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    let name = run.join("profile.csv").display().to_string();
    assert!(err.contains(&name) && err.contains("cannot read"), "{err}");
    assert!(!run.join("plot.svg").exists(), "nothing written");
}

#[test]
fn malformed_profile_exits_2_naming_row_and_column() {
    let d = tmpdir("malformed");
    let run = d.join("m1");
    plan("ch6-m1.toml", &run);
    let csv = std::fs::read_to_string(run.join("profile.csv")).unwrap();
    let mut lines: Vec<String> = csv.lines().map(String::from).collect();
    // Row 4 of the file: the mass (column 9) becomes text.
    let mut f: Vec<String> = lines[3].split(',').map(String::from).collect();
    f[8] = "heavy".into();
    lines[3] = f.join(",");
    std::fs::write(run.join("profile.csv"), lines.join("\n") + "\n").unwrap();
    let out = ascent().arg("plot").arg(&run).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("profile.csv:4:9: mass_kg: row 4 column 9: expected a number, found 'heavy'"),
        "{err}"
    );
}

#[test]
fn several_dirs_need_an_output_file() {
    let d = tmpdir("noout");
    let out = ascent()
        .arg("plot")
        .arg(d.join("a"))
        .arg(d.join("b"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("-o FILE.svg"));
}

#[test]
fn sweep_plot_draws_three_panels_and_keeps_stdout_for_results() {
    let d = tmpdir("sweep");
    let svg = d.join("sweep.svg");
    let out = ok(ascent()
        .arg("sweep")
        .arg(mission("ch6-m2.toml"))
        .args([
            "--over",
            "target.insertion_altitude_km=185.2:285.2:100",
            "--plot",
        ])
        .arg(&svg)
        .output()
        .unwrap());
    // Results on stdout (header + two rows); no progress bar when stderr is not a terminal.
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 3);
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let texts = svg_texts(&svg);
    for title in [
        "Final mass",
        "Coast time",
        "Stage-3 burn",
        "target.insertion_altitude_km",
    ] {
        assert!(
            texts.iter().any(|t| t == title),
            "no '{title}' in {texts:?}"
        );
    }
    assert!(!texts.iter().any(|t| t.contains("failed")));
}

#[test]
fn sweep_plot_notes_failed_cases() {
    let d = tmpdir("sweepfail");
    let svg = d.join("sweep.svg");
    // Every case fails: the sweep exits 1 after writing its rows and the plot.
    let o = ascent()
        .arg("sweep")
        .arg(mission("ch6-m1.toml"))
        .args([
            "--over",
            "target.insertion_altitude_km=152.383325:251.883325:99.5",
        ])
        .args(["--set", "vacuum.max_iterations=2", "--quiet", "--plot"])
        .arg(&svg)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let texts = svg_texts(&svg);
    assert!(
        texts.iter().any(|t| t == "2 failed case(s) left out"),
        "{texts:?}"
    );
    assert!(
        texts.iter().any(|t| t == "n/a: no converged case"),
        "{texts:?}"
    );
}
