//! Helpers of the tests that run the `ascent` binary as a user does.

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

/// The binary under test, with no standard input (as CI runs it).
pub fn ascent() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_ascent"));
    c.stdin(Stdio::null());
    c
}

/// Run the binary with `args` and collect its output.
pub fn run(args: &[&str]) -> Output {
    ascent().args(args).output().expect("run ascent")
}

/// A shipped mission or vehicle file by name, with or without `.toml`
/// (`"ch6-m1"`, `"ch6-m1.toml"`, `"vehicles/generic.toml"`).
pub fn shipped(name: &str) -> PathBuf {
    let file = if name.ends_with(".toml") {
        name.to_string()
    } else {
        format!("{name}.toml")
    };
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("missions")
        .join(file)
}

/// A scratch directory of this test binary and `tag` (removed, not created): unique per
/// test binary (its crate name) and process, so test binaries running side by side never
/// share one.
pub fn tmpdir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "ascent-{}-{tag}-{}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Like [`tmpdir`], and created.
pub fn tmpdir_created(tag: &str) -> PathBuf {
    let d = tmpdir(tag);
    std::fs::create_dir_all(&d).expect("create scratch directory");
    d
}

/// The standard output and error of a run as text.
pub fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}
