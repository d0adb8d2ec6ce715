//! One table of exit statuses (`ascent::cli::EXIT_STATUSES`): README.md, docs/guide.md,
//! docs/mission-format.md and `ascent --help` show exactly it, and `main` maps the
//! error kinds to it.

use ascent::cli::EXIT_STATUSES;
use std::path::Path;
use std::process::Command;

/// The (status, meaning) rows of the Markdown table whose header starts `| exit status |`.
fn table_rows(md: &str) -> Vec<(i32, String)> {
    let lines: Vec<&str> = md.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.starts_with("| exit status |"))
        .expect("an exit-status table");
    lines[start + 2..]
        .iter()
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split(" | ").collect();
            (
                cells[0].trim().parse().expect("a status"),
                cells[1].trim().to_string(),
            )
        })
        .collect()
}

fn expected() -> Vec<(i32, String)> {
    EXIT_STATUSES
        .iter()
        .map(|(c, m)| (*c, m.to_string()))
        .collect()
}

#[test]
fn every_document_has_the_same_table() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for doc in ["README.md", "docs/guide.md", "docs/mission-format.md"] {
        let text = std::fs::read_to_string(root.join(doc)).unwrap();
        assert_eq!(table_rows(&text), expected(), "{doc}");
        assert_eq!(
            text.matches("| exit status |").count(),
            1,
            "{doc} has one exit-status table"
        );
    }
}

#[test]
fn help_shows_the_table() {
    let o = Command::new(env!("CARGO_BIN_EXE_ascent"))
        .arg("--help")
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&o.stdout);
    let listed: Vec<(i32, String)> = help
        .lines()
        .skip_while(|l| !l.starts_with("Exit status:"))
        .skip(1)
        .filter_map(|l| {
            let (c, m) = l.trim().split_once("  ")?;
            Some((c.parse().ok()?, m.trim().to_string()))
        })
        .collect();
    assert_eq!(listed, expected(), "{help}");
}

#[test]
fn the_statuses_are_zero_to_three_and_bad_input_is_two() {
    let codes: Vec<i32> = EXIT_STATUSES.iter().map(|(c, _)| *c).collect();
    assert_eq!(codes, [0, 1, 2, 3]);
    let bad: ascent::error::Error = ascent::error::InputError::new("f", "k", "m").into();
    assert_eq!(bad.exit_code(), 2);
    assert_eq!(ascent::error::Error::Other("x".into()).exit_code(), 1);
}
