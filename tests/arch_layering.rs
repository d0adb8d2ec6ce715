//! Fitness test of the module layering (docs/architecture.md): every `crate::` path in the
//! library's non-test code must point down the layers, and no two library files may import
//! each other (directly or through a longer cycle).
//!
//! Layers, bottom up (a module may use its own layer and the layers below it, as the table
//! in [`allowed`] says): model, numerics, solver -> mission -> truth -> endo, vacuum -> junction ->
//! fly -> error -> output -> app -> cli (-> main.rs). Test code (files named `*tests*.rs`,
//! `test_models.rs`, folders `tests/`, and `#[cfg(test)] mod tests` blocks) may build its
//! fixtures with any layer and is not checked.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Which top-level modules a top-level module may use (besides itself).
fn allowed(module: &str) -> &'static [&'static str] {
    match module {
        "model" | "solver" => &[],
        "numerics" => &["model"],
        "mission" => &["model", "numerics", "solver"],
        "truth" => &["model", "numerics", "solver", "mission"],
        "endo" | "vacuum" => &["model", "numerics", "solver", "mission", "truth"],
        "junction" => &[
            "model", "numerics", "solver", "mission", "truth", "endo", "vacuum",
        ],
        "fly" => &[
            "model", "numerics", "solver", "mission", "truth", "endo", "vacuum", "junction",
        ],
        "error" => &[
            "model", "numerics", "solver", "mission", "truth", "endo", "vacuum", "junction", "fly",
        ],
        "output" => &[
            "model", "numerics", "solver", "mission", "truth", "endo", "vacuum", "junction", "fly",
            "error",
        ],
        "app" => &[
            "model", "numerics", "solver", "mission", "truth", "endo", "vacuum", "junction", "fly",
            "error", "output",
        ],
        "cli" => &[
            "model", "numerics", "solver", "mission", "truth", "endo", "vacuum", "junction", "fly",
            "error", "output", "app",
        ],
        _ => &[],
    }
}

/// Every module the crate root declares must have a row in [`allowed`] (a new top-level
/// module has to be placed in the layering on purpose).
const LAYERED: &[&str] = &[
    "model", "numerics", "solver", "mission", "truth", "endo", "vacuum", "junction", "fly",
    "error", "output", "app", "cli",
];

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src readable") {
        let path = entry.expect("dir entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// True for files that hold only tests.
fn is_test_file(rel: &Path) -> bool {
    let name = rel.file_name().unwrap().to_string_lossy();
    name.contains("tests")
        || name == "test_models.rs"
        || rel.components().any(|c| c.as_os_str() == "tests")
}

/// The code of a file without comments, string literals and `#[cfg(test)]` items.
fn library_code(text: &str) -> String {
    let mut out = String::new();
    let mut skip_depth: Option<i64> = None;
    let mut depth: i64 = 0;
    let mut pending_cfg_test = false;
    for line in text.lines() {
        let code = strip_comment(line);
        let trimmed = code.trim();
        if skip_depth.is_none() && trimmed.starts_with("#[cfg(test)]") {
            pending_cfg_test = true;
            continue;
        }
        let opens = code.matches('{').count() as i64;
        let closes = code.matches('}').count() as i64;
        if pending_cfg_test && !trimmed.is_empty() {
            pending_cfg_test = false;
            if opens > closes {
                skip_depth = Some(depth);
            }
            depth += opens - closes;
            continue; // the item after #[cfg(test)]: a one-line `mod x;` or a block
        }
        depth += opens - closes;
        if let Some(d) = skip_depth {
            if depth <= d {
                skip_depth = None;
            }
            continue;
        }
        out.push_str(&code);
        out.push('\n');
    }
    out
}

/// A line without its `//` comment and without the contents of string literals.
fn strip_comment(line: &str) -> String {
    let mut out = String::new();
    let mut in_str = false;
    let mut prev = '\0';
    let chars: Vec<char> = line.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if in_str {
            if c == '"' && prev != '\\' {
                in_str = false;
                out.push('"');
            }
        } else if c == '"' {
            in_str = true;
            out.push('"');
        } else if c == '/' && chars.get(i + 1) == Some(&'/') {
            break;
        } else {
            out.push(c);
        }
        prev = if prev == '\\' && c == '\\' { '\0' } else { c };
        i += 1;
    }
    out
}

/// Top-level module of a file (`src/endo/fd.rs` -> `endo`; `src/error.rs` -> `error`).
fn top_module(rel: &Path) -> String {
    let first = rel
        .components()
        .next()
        .unwrap()
        .as_os_str()
        .to_string_lossy()
        .into_owned();
    first.trim_end_matches(".rs").to_string()
}

/// `crate::a::b::...` paths in the code: the list of segments after `crate::`.
fn crate_paths(code: &str) -> Vec<Vec<String>> {
    let mut paths = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        let before = rest[..i].chars().last();
        rest = &rest[i + "crate::".len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$') {
            continue;
        }
        let mut segs = Vec::new();
        let mut s = rest;
        loop {
            let end = s
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(s.len());
            if end == 0 {
                break;
            }
            segs.push(s[..end].to_string());
            s = &s[end..];
            if let Some(t) = s.strip_prefix("::") {
                s = t;
            } else {
                break;
            }
        }
        if !segs.is_empty() {
            paths.push(segs);
        }
    }
    paths
}

/// The library file a path resolves to, as far as files go (`model::aero::table::X` ->
/// `model/aero/table.rs` when it exists, else `model/aero/mod.rs`).
fn target_file(segs: &[String], root: &Path) -> Option<PathBuf> {
    let mut best = None;
    let mut dir = root.to_path_buf();
    for seg in segs {
        let file = dir.join(format!("{seg}.rs"));
        let folder = dir.join(seg);
        if file.is_file() {
            best = Some(file);
            break;
        } else if folder.join("mod.rs").is_file() {
            best = Some(folder.join("mod.rs"));
            dir = folder;
        } else {
            break;
        }
    }
    best
}

struct Scan {
    /// (file, top module used, path) for every edge that breaks the layering.
    violations: Vec<String>,
    /// Library file -> library files it refers to.
    edges: BTreeMap<PathBuf, BTreeSet<PathBuf>>,
}

fn scan_tree(root: &Path) -> Scan {
    let mut files = Vec::new();
    rust_files(root, &mut files);
    let mut violations = Vec::new();
    let mut edges = BTreeMap::new();
    for file in files {
        let rel = file.strip_prefix(root).unwrap().to_path_buf();
        if is_test_file(&rel) || rel == Path::new("main.rs") || rel == Path::new("lib.rs") {
            continue;
        }
        let module = top_module(&rel);
        let text = std::fs::read_to_string(&file).unwrap();
        let code = library_code(&text);
        let mut targets = BTreeSet::new();
        for segs in crate_paths(&code) {
            let used = segs[0].as_str();
            if used != module && LAYERED.contains(&used) && !allowed(&module).contains(&used) {
                violations.push(format!(
                    "src/{}: `{module}` uses crate::{} (a `{used}` item; {module} may use only {:?})",
                    rel.display(),
                    segs.join("::"),
                    allowed(&module)
                ));
            }
            if let Some(t) = target_file(&segs, root) {
                let t = t.strip_prefix(root).unwrap().to_path_buf();
                if t != rel && !is_test_file(&t) {
                    targets.insert(t);
                }
            }
        }
        // `super::x` and `self::x` edges within a folder.
        for (prefix, base) in [
            ("super::", parent_module_dir(&rel)),
            ("self::", own_module_dir(&rel)),
        ] {
            let Some(base) = base else { continue };
            let mut rest = code.as_str();
            while let Some(i) = rest.find(prefix) {
                let before = rest[..i].chars().last();
                rest = &rest[i + prefix.len()..];
                if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                    continue;
                }
                let end = rest
                    .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .unwrap_or(rest.len());
                let seg = &rest[..end];
                if seg.is_empty() || seg == "super" {
                    continue;
                }
                let file = root.join(&base).join(format!("{seg}.rs"));
                let folder = root.join(&base).join(seg).join("mod.rs");
                let t = if file.is_file() {
                    Some(base.join(format!("{seg}.rs")))
                } else if folder.is_file() {
                    Some(base.join(seg).join("mod.rs"))
                } else {
                    Some(base.join("mod.rs")).filter(|p| root.join(p).is_file())
                };
                if let Some(t) = t {
                    if t != rel && !is_test_file(&t) {
                        targets.insert(t);
                    }
                }
            }
        }
        edges.insert(rel, targets);
    }
    Scan { violations, edges }
}

/// The folder `super::` names from a file: the parent of its module.
fn parent_module_dir(rel: &Path) -> Option<PathBuf> {
    let dir = rel.parent()?.to_path_buf();
    if rel.file_name()? == "mod.rs" {
        dir.parent().map(Path::to_path_buf)
    } else {
        Some(dir)
    }
}

/// The folder `self::` names from a file (only a `mod.rs` has children there).
fn own_module_dir(rel: &Path) -> Option<PathBuf> {
    (rel.file_name()? == "mod.rs").then(|| rel.parent().unwrap().to_path_buf())
}

/// File cycles: pairs of library files that reach each other through the edges, ignoring
/// the edges from a `mod.rs` to its own children (the declaration `mod x;` and re-exports
/// are how a folder exposes its files, not a dependency).
fn file_cycles(edges: &BTreeMap<PathBuf, BTreeSet<PathBuf>>) -> Vec<String> {
    let is_child = |from: &Path, to: &Path| {
        from.file_name().is_some_and(|n| n == "mod.rs") && to.starts_with(from.parent().unwrap())
    };
    let reach = |start: &PathBuf| {
        let mut seen = BTreeSet::new();
        let mut stack = vec![start.clone()];
        while let Some(f) = stack.pop() {
            for t in edges.get(&f).into_iter().flatten() {
                if !is_child(&f, t) && seen.insert(t.clone()) {
                    stack.push(t.clone());
                }
            }
        }
        seen
    };
    let mut cycles = Vec::new();
    for f in edges.keys() {
        let from_f = reach(f);
        for t in &from_f {
            if t > f && reach(t).contains(f) {
                cycles.push(format!("src/{} <-> src/{}", f.display(), t.display()));
            }
        }
    }
    cycles
}

#[test]
fn every_top_level_module_is_placed_in_the_layering() {
    let lib = std::fs::read_to_string(src().join("lib.rs")).unwrap();
    for line in lib.lines() {
        if let Some(name) = line
            .trim()
            .strip_prefix("pub mod ")
            .and_then(|s| s.strip_suffix(';'))
        {
            assert!(
                LAYERED.contains(&name),
                "src/lib.rs declares `{name}`, which tests/arch_layering.rs does not place in a layer"
            );
        }
    }
}

#[test]
fn imports_point_down_the_layers() {
    let scan = scan_tree(&src());
    assert!(
        scan.violations.is_empty(),
        "imports that break the layering (docs/architecture.md):\n{}",
        scan.violations.join("\n")
    );
}

#[test]
fn no_library_file_cycles() {
    let scan = scan_tree(&src());
    let cycles = file_cycles(&scan.edges);
    assert!(cycles.is_empty(), "file cycles:\n{}", cycles.join("\n"));
}

/// The checker itself catches each back-edge the layout removed (issue: vacuum/profile.rs
/// -> output, fly/open_loop.rs -> app, endo -> junction, and the file cycles bvp <->
/// problem, fpi <-> its options, mission robustness <-> validate): a scratch tree with
/// those edges fails both tests.
#[test]
fn the_checker_catches_the_old_back_edges() {
    let dir = std::env::temp_dir().join(format!("ascent-arch-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let write = |rel: &str, text: &str| {
        let p = dir.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    };
    write("lib.rs", "pub mod vacuum;\npub mod output;\npub mod fly;\npub mod app;\npub mod endo;\npub mod junction;\npub mod mission;\n");
    write("vacuum/mod.rs", "pub mod profile;\n");
    write(
        "vacuum/profile.rs",
        "use crate::output::profile::ProfileRow;\n",
    );
    write("output/mod.rs", "pub mod profile;\n");
    write("output/profile.rs", "pub struct ProfileRow;\n");
    write("fly/mod.rs", "pub mod open_loop;\n");
    write(
        "fly/open_loop.rs",
        "fn f() { crate::app::endo_profile::sample(); }\n",
    );
    write("app/mod.rs", "pub mod endo_profile;\n");
    write("app/endo_profile.rs", "pub fn sample() {}\n");
    write(
        "endo/mod.rs",
        "pub mod bvp;\npub mod problem;\npub mod fpi;\npub mod fpi_options;\n",
    );
    write("endo/bvp.rs", "use super::problem::Found;\n");
    write("endo/problem.rs", "use crate::endo::bvp::Y;\nuse crate::junction::plan;\n#[cfg(test)]\nmod tests {\n    use crate::app::x;\n}\n");
    write("endo/fpi.rs", "pub use super::fpi_options::FpiOptions;\n");
    write("endo/fpi_options.rs", "use super::fpi::FpiError;\n");
    write("junction/mod.rs", "pub fn plan() {}\n");
    write("mission/mod.rs", "mod robustness;\nmod validate;\n");
    write(
        "mission/robustness.rs",
        "use super::validate::validate_guess;\n",
    );
    write(
        "mission/validate.rs",
        "fn f() { super::robustness::validate_robustness(); } // crate::app in a comment\n",
    );
    let scan = scan_tree(&dir);
    let v = scan.violations.join("\n");
    for needle in [
        "src/vacuum/profile.rs: `vacuum` uses crate::output",
        "src/fly/open_loop.rs: `fly` uses crate::app",
        "src/endo/problem.rs: `endo` uses crate::junction",
    ] {
        assert!(v.contains(needle), "missed {needle}:\n{v}");
    }
    assert_eq!(
        scan.violations.len(),
        3,
        "test code and comments are not checked:\n{v}"
    );
    let cycles = file_cycles(&scan.edges).join("\n");
    for needle in [
        "src/endo/bvp.rs <-> src/endo/problem.rs",
        "src/endo/fpi.rs <-> src/endo/fpi_options.rs",
        "src/mission/robustness.rs <-> src/mission/validate.rs",
    ] {
        assert!(cycles.contains(needle), "missed {needle}:\n{cycles}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
