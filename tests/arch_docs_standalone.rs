//! The repository's docs stand on their own: no file a user clones points outside the
//! repository for the model, the reference optima or the dissertation's text (issue: a user
//! who clones the project has none of them). The model is `docs/model.md`, the optima
//! `docs/reference-optima.md`, the dissertation is cited by title, section and equation.

use std::path::{Path, PathBuf};

/// Names of files that live only outside the repository (spelled in pieces so that this
/// file does not match itself).
fn outside_names() -> Vec<String> {
    vec![
        ["MODEL", ".md"].concat(),
        ["REFERENCE-", "OPTIMA.md"].concat(),
        ["../", "shared"].concat(),
        ["shared/", "dissertation"].concat(),
    ]
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else if p
            .extension()
            .is_some_and(|x| ["md", "rs", "toml", "csv", "sh", "py"].contains(&x.to_str().unwrap()))
        {
            out.push(p);
        }
    }
}

#[test]
fn no_reference_outside_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut all = vec![root.join("README.md")];
    for d in ["docs", "src", "tests", "benches", "missions", "examples"] {
        if root.join(d).is_dir() {
            files(&root.join(d), &mut all);
        }
    }
    let names = outside_names();
    let mut hits = Vec::new();
    for f in &all {
        let text = std::fs::read_to_string(f).unwrap_or_default();
        for (i, line) in text.lines().enumerate() {
            if names.iter().any(|n| line.contains(n.as_str())) {
                hits.push(format!(
                    "{}:{}: {line}",
                    f.strip_prefix(root).unwrap().display(),
                    i + 1
                ));
            }
        }
    }
    assert!(
        hits.is_empty(),
        "references outside the repository:\n{}",
        hits.join("\n")
    );
    for doc in [
        "docs/model.md",
        "docs/reference-optima.md",
        "docs/architecture.md",
    ] {
        assert!(root.join(doc).is_file(), "{doc} missing");
    }
}
