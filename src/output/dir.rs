//! An output directory as one unit (`plan -o DIR`, `fly -o DIR`): after a run DIR holds
//! exactly that run's files, or, when the run fails, exactly what it held before. Files
//! that are not ours are never touched.
//!
//! [`check_destination`] runs before anything is solved, so a destination that cannot
//! be written is bad input found at once. [`write_unit`] writes every file to a hidden
//! temporary sibling in DIR, then moves the files of ours that are there (this run's
//! names and the stale ones of an earlier run, [`OUR_FILES`]) aside, renames the new
//! files into place and deletes what it moved aside; a failure at any step undoes the
//! steps before it.

use crate::error::{Error, InputError};
use std::path::{Path, PathBuf};

/// Every file `ascent` writes into an output directory (`plan`, `fly`, `plot`). A run of
/// `plan` or `fly` removes the ones of an earlier run it does not write itself.
pub const OUR_FILES: &[&str] = &["summary.json", "profile.csv", "cycles.csv", "plot.svg"];

fn io(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.display().to_string(),
        source,
    }
}

fn bad(message: String) -> Error {
    InputError::new("-o", "", message).into()
}

/// The default output directory of a mission: `out/<mission name>`, the name reduced to
/// letters, digits, `.`, `-` and `_` so that it is one path component.
pub fn default_dir(mission_name: &str) -> PathBuf {
    let mut name: String = mission_name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if name.is_empty() || name.chars().all(|c| c == '.') {
        name = "mission".into();
    }
    Path::new("out").join(name)
}

/// Whether a file can be created in the existing directory `dir` (a probe file is
/// created and removed).
fn probe(dir: &Path) -> Result<(), std::io::Error> {
    let p = dir.join(format!(".ascent-probe.{}", std::process::id()));
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&p)?;
    std::fs::remove_file(&p)
}

/// Check, before solving, that `dir` can take the files `names` (and that the stale
/// files of ours in it can be replaced): `dir` is a writable directory or can be created
/// in a writable one, and none of our names in it is a directory or another non-file.
pub fn check_destination(dir: &Path, names: &[&str]) -> Result<(), Error> {
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => {
            for name in names.iter().chain(OUR_FILES) {
                let p = dir.join(name);
                if let Ok(m) = std::fs::symlink_metadata(&p) {
                    if !m.is_file() && !m.file_type().is_symlink() {
                        return Err(bad(
                            format!(
                                "{} is not a regular file (a directory?); ascent writes its {name} there",
                                p.display()
                            ),
                        ));
                    }
                }
            }
            probe(dir).map_err(|e| bad(format!("cannot write into {}: {e}", dir.display())))
        }
        Ok(_) => Err(bad(format!(
            "{} exists and is not a directory; expected an output directory",
            dir.display()
        ))),
        Err(_) => {
            // Missing: the nearest existing ancestor must be a writable directory.
            let mut up = dir.parent();
            while let Some(a) = up {
                let a = if a.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    a
                };
                match std::fs::metadata(a) {
                    Ok(m) if m.is_dir() => {
                        return probe(a)
                            .map_err(|e| bad(format!("cannot create {}: {e}", dir.display())))
                    }
                    Ok(_) => {
                        return Err(bad(format!(
                            "cannot create {}: {} is not a directory",
                            dir.display(),
                            a.display()
                        )))
                    }
                    Err(_) => up = a.parent(),
                }
            }
            Err(bad(format!("cannot create {}", dir.display())))
        }
    }
}

/// Write `files` (name, bytes) into `dir` as one unit, removing the files of
/// [`OUR_FILES`] that an earlier run left and this one does not write.
pub fn write_unit(dir: &Path, files: &[(&str, Vec<u8>)]) -> Result<(), Error> {
    let created = !dir.exists();
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let pid = std::process::id();
    let tmp = |name: &str| dir.join(format!(".{name}.{pid}.tmp"));
    let old = |name: &str| dir.join(format!(".{name}.{pid}.old"));
    let undo_dir = || {
        if created {
            let _ = std::fs::remove_dir(dir);
        }
    };

    // 1. Every new file beside its destination.
    for (k, (name, bytes)) in files.iter().enumerate() {
        if let Err(e) = std::fs::write(tmp(name), bytes) {
            for (n, _) in &files[..=k] {
                let _ = std::fs::remove_file(tmp(n));
            }
            undo_dir();
            return Err(io(&dir.join(name), e));
        }
    }
    let remove_tmps = || {
        for (n, _) in files {
            let _ = std::fs::remove_file(tmp(n));
        }
    };

    // 2. Our files already there (replaced or stale) moved aside.
    let mut moved: Vec<&str> = Vec::new();
    let restore = |moved: &[&str]| {
        for n in moved.iter().rev() {
            let _ = std::fs::rename(old(n), dir.join(n));
        }
    };
    for name in OUR_FILES {
        let p = dir.join(name);
        if let Ok(m) = std::fs::symlink_metadata(&p) {
            let moved_aside = if m.is_dir() {
                Err(std::io::Error::other("a directory is in the way"))
            } else {
                std::fs::rename(&p, old(name))
            };
            if let Err(e) = moved_aside {
                restore(&moved);
                remove_tmps();
                return Err(io(&p, e));
            }
            moved.push(name);
        }
    }

    // 3. The new files into place.
    for (k, (name, _)) in files.iter().enumerate() {
        if let Err(e) = std::fs::rename(tmp(name), dir.join(name)) {
            for (n, _) in &files[..k] {
                let _ = std::fs::remove_file(dir.join(n));
            }
            restore(&moved);
            remove_tmps();
            return Err(io(&dir.join(name), e));
        }
    }

    // 4. What was moved aside is gone for good.
    for n in &moved {
        let _ = std::fs::remove_file(old(n));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("ascent-dir-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn stale_files_of_ours_go_and_others_stay() {
        let d = scratch("stale");
        for n in ["cycles.csv", "plot.svg", "summary.json", "notes.txt"] {
            std::fs::write(d.join(n), "old").unwrap();
        }
        write_unit(
            &d,
            &[
                ("summary.json", b"new".to_vec()),
                ("profile.csv", b"p".to_vec()),
            ],
        )
        .unwrap();
        assert_eq!(names(&d), ["notes.txt", "profile.csv", "summary.json"]);
        assert_eq!(
            std::fs::read_to_string(d.join("summary.json")).unwrap(),
            "new"
        );
        assert_eq!(std::fs::read_to_string(d.join("notes.txt")).unwrap(), "old");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_failed_write_leaves_the_directory_as_it_was() {
        let d = scratch("fail");
        std::fs::write(d.join("cycles.csv"), "old").unwrap();
        // A directory in the way of the second file: its rename fails.
        std::fs::create_dir(d.join("summary.json")).unwrap();
        std::fs::write(d.join("summary.json").join("x"), "x").unwrap();
        let e = write_unit(
            &d,
            &[
                ("profile.csv", b"p".to_vec()),
                ("summary.json", b"s".to_vec()),
            ],
        );
        assert!(e.is_err());
        assert_eq!(names(&d), ["cycles.csv", "summary.json"]);
        assert_eq!(
            std::fs::read_to_string(d.join("cycles.csv")).unwrap(),
            "old"
        );
        assert!(check_destination(&d, &["summary.json"]).is_err());
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn destinations_are_checked() {
        let d = scratch("check");
        std::fs::write(d.join("afile"), "x").unwrap();
        let e = check_destination(&d.join("afile"), &["summary.json"]).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("not a directory"), "{e}");
        assert!(check_destination(&d.join("afile/sub"), &["summary.json"]).is_err());
        assert!(check_destination(&d.join("new/deeper"), &["summary.json"]).is_ok());
        assert!(!d.join("new").exists(), "the check creates nothing");
        assert!(check_destination(&d, &["summary.json"]).is_ok());
        assert_eq!(names(&d), ["afile"]);
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn default_dirs_are_one_component() {
        assert_eq!(default_dir("ch6-m1"), Path::new("out/ch6-m1"));
        assert_eq!(default_dir("a/b c"), Path::new("out/a_b_c"));
        assert_eq!(default_dir(".."), Path::new("out/mission"));
    }
}
