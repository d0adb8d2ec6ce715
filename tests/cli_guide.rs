//! docs/guide.md is executable: every command of its ```sh blocks runs, in order, in a
//! fresh directory holding a copy of `missions/`, with the built binary standing in for
//! `ascent` and `cargo run --release --`.
//!
//! The guide's conventions, which this test enforces:
//! - a ```toml block whose first line is `# file: PATH` is written to PATH (verbatim) when
//!   the walk reaches it;
//! - a command ends with `# exit status N` when it should exit N; otherwise it must exit 0;
//! - a ```text block right after a ```sh block is the exact output (stdout then stderr,
//!   trimmed) of that block's last command.

use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Debug)]
enum Block {
    Sh(Vec<String>),
    Toml(String),
    Text(String),
    Other,
}

/// The fenced blocks of a Markdown document, in order.
fn blocks(md: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut lines = md.lines();
    while let Some(line) = lines.next() {
        let Some(lang) = line.trim_start().strip_prefix("```") else {
            continue;
        };
        let lang = lang.trim().to_string();
        let body: Vec<&str> = lines.by_ref().take_while(|l| l.trim() != "```").collect();
        out.push(match lang.as_str() {
            "sh" => Block::Sh(commands(&body)),
            "toml" => Block::Toml(body.join("\n") + "\n"),
            "text" => Block::Text(body.join("\n")),
            _ => Block::Other,
        });
    }
    out
}

/// Commands of a sh block: comment-only and blank lines dropped, `\` continuations joined.
fn commands(body: &[&str]) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    for line in body {
        let line = line.trim();
        if cur.is_empty() && (line.is_empty() || line.starts_with('#')) {
            continue;
        }
        match line.strip_suffix('\\') {
            Some(head) => {
                cur.push_str(head.trim_end());
                cur.push(' ');
            }
            None => {
                cur.push_str(line);
                out.push(std::mem::take(&mut cur));
            }
        }
    }
    out
}

/// The command with the binary substituted, and the exit status it should have.
fn prepare(cmd: &str, bin: &str) -> (String, i32) {
    let (cmd, expected) = match cmd.split_once("# exit status ") {
        Some((c, n)) => (c.trim(), n.trim().parse().expect("exit status is a number")),
        None => (cmd.trim(), 0),
    };
    let rest = cmd
        .strip_prefix("cargo run --release -- ")
        .or_else(|| cmd.strip_prefix("ascent "))
        .unwrap_or_else(|| panic!("guide command is not an ascent command: {cmd}"));
    (format!("'{bin}' {rest}"), expected)
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

/// Relative paths and contents of every file under a directory, sorted.
fn listing(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_path_buf();
                out.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn every_guide_command_runs_as_the_guide_says() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let md = std::fs::read_to_string(root.join("docs/guide.md")).unwrap();
    let work = std::env::temp_dir().join(format!("ascent-guide-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    copy_dir(&root.join("missions"), &work.join("missions"));
    let bin = env!("CARGO_BIN_EXE_ascent");

    let mut ran = 0;
    let mut compared = 0;
    let mut last_output: Option<(String, String)> = None;
    for block in blocks(&md) {
        match block {
            Block::Toml(text) => {
                if let Some(path) = text.lines().next().and_then(|l| l.strip_prefix("# file: ")) {
                    let p = work.join(path.trim());
                    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
                    std::fs::write(p, &text).unwrap();
                }
                last_output = None;
            }
            Block::Sh(cmds) => {
                assert!(!cmds.is_empty(), "empty sh block");
                for cmd in cmds {
                    let (line, expected) = prepare(&cmd, bin);
                    let out = Command::new("sh")
                        .arg("-c")
                        .arg(&line)
                        .current_dir(&work)
                        .output()
                        .unwrap();
                    let (so, se) = (
                        String::from_utf8_lossy(&out.stdout).into_owned(),
                        String::from_utf8_lossy(&out.stderr).into_owned(),
                    );
                    assert_eq!(
                        out.status.code(),
                        Some(expected),
                        "`{cmd}`\nstdout: {so}\nstderr: {se}"
                    );
                    last_output = Some((cmd, format!("{so}{se}")));
                    ran += 1;
                }
            }
            Block::Text(text) => {
                let (cmd, got) = last_output.take().expect("a text block follows a sh block");
                assert_eq!(got.trim(), text.trim(), "output of `{cmd}`");
                compared += 1;
            }
            Block::Other => last_output = None,
        }
    }
    assert!(ran >= 8, "only {ran} commands found in the guide");
    assert!(compared >= 3, "only {compared} outputs compared");
    // What the guide says the walk leaves behind.
    for f in [
        "out/ch6-m1/summary.json",
        "out/ch6-m1/plot.svg",
        "out/iss/profile.csv",
        "out/iss-sweep.csv",
        "out/iss-sweep.svg",
        "out/compare.svg",
    ] {
        assert!(work.join(f).is_file(), "{f} not written");
    }
    assert!(
        !work.join("out/never").exists(),
        "a failed plan writes nothing"
    );
    // The walk writes its own files elsewhere: the shipped missions/ is as it came.
    assert_eq!(
        listing(&work.join("missions")),
        listing(&root.join("missions")),
        "the guide wrote into missions/"
    );
    let _ = std::fs::remove_dir_all(&work);
}

#[test]
fn parser_reads_the_conventions() {
    let md = "x\n```sh\n# c\nascent a \\\n  b  # exit status 2\n```\n```text\nerr\n```\n```toml\n# file: m.toml\nk = 1\n```\n";
    let b = blocks(md);
    assert!(matches!(&b[0], Block::Sh(c) if c == &["ascent a b  # exit status 2".to_string()]));
    assert!(matches!(&b[1], Block::Text(t) if t == "err"));
    assert!(matches!(&b[2], Block::Toml(t) if t.starts_with("# file: m.toml")));
    assert_eq!(
        prepare("ascent a b  # exit status 2", "/bin/x"),
        ("'/bin/x' a b".to_string(), 2)
    );
    assert_eq!(
        prepare("cargo run --release -- plan m", "/bin/x"),
        ("'/bin/x' plan m".to_string(), 0)
    );
}
