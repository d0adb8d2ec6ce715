//! Output files of `plan`, `sweep` and `fly` (contract: docs/output-format.md). Every file is
//! written to a temporary sibling and renamed into place, so a reader never sees a
//! half-written file.

pub mod campaign_row;
pub mod dir;
pub mod flight;
pub mod ndm_xml;
pub mod oem;
pub mod outcome;
pub mod plot;
pub mod profile;
pub mod summary;
pub mod sweep;
pub mod tolerance;

use crate::error::Error;
use std::path::Path;

/// Write `bytes` to `path` atomically (temporary file in the same directory, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let io = |source: std::io::Error| Error::Io {
        path: path.display().to_string(),
        source,
    };
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(io)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}
