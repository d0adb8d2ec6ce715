//! Shell completions and manual pages generated from the clap definitions.

use std::process::Command;

fn ascent(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_ascent"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn completions_for_bash_zsh_and_fish_name_every_subcommand() {
    for (shell, marker) in [
        ("bash", "complete -F"),
        ("zsh", "#compdef ascent"),
        ("fish", "complete -c ascent"),
    ] {
        let out = ascent(&["completions", shell]);
        assert!(out.status.success(), "{shell}");
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.contains(marker), "{shell}: {text:.300}");
        for sub in ["plan", "fly", "export", "robustness", "man"] {
            assert!(text.contains(sub), "{shell} lacks {sub}");
        }
    }
    assert_eq!(ascent(&["completions", "tcsh"]).status.code(), Some(2));
}

#[test]
fn man_pages_for_the_tool_and_each_subcommand() {
    let page = String::from_utf8(ascent(&["man"]).stdout).unwrap();
    assert!(
        page.starts_with(".ie \\n(.g .ds Aq") || page.contains(".TH ascent"),
        "{page:.300}"
    );
    assert!(page.contains("export"));
    let dir = std::env::temp_dir().join(format!("ascent-test-man-{}", std::process::id()));
    let out = ascent(&["man", "-o", dir.to_str().unwrap()]);
    assert!(out.status.success());
    for name in ["ascent", "ascent-plan", "ascent-fly", "ascent-export"] {
        let text = std::fs::read_to_string(dir.join(format!("{name}.1"))).unwrap();
        assert!(text.contains(&format!(".TH {name}")), "{name}: {text:.300}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
