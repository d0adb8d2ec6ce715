//! `ascent plot`: one SVG sheet of the profiles of Figs. 6.1-6.6 (ground track, altitude
//! and inertial velocity, flight-path angle and angle of attack, pitch and yaw, throttle
//! and axial acceleration, dynamic pressure with its limit) from the outputs of
//! `ascent plan`, several runs overlaid with a legend as in Figs. 7.4-7.9; and the plot
//! of `ascent sweep --plot`.
//!
//! - [`run`]: reading a run directory (summary.json, profile.csv)
//! - [`layout`]: the panels and how each quantity is taken from a run
//! - [`render`]: drawing the sheet (plotters, SVG backend)
//! - [`sweep`]: drawing a sweep

pub mod layout;
pub mod render;
pub mod run;
pub mod sweep;

use crate::error::Error;
use std::path::{Path, PathBuf};

pub use render::{render_sheet, SheetOptions};
pub use run::{read_run, Run};
pub use sweep::render_sweep;

/// Legend labels for run directories: the last path component, or the whole path as
/// given when two runs would share a label.
pub fn labels(dirs: &[PathBuf]) -> Vec<String> {
    let short: Vec<String> = dirs
        .iter()
        .map(|d| {
            d.file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| d.display().to_string())
        })
        .collect();
    let unique = (1..short.len()).all(|i| !short[..i].contains(&short[i]));
    if unique {
        short
    } else {
        dirs.iter().map(|d| d.display().to_string()).collect()
    }
}

/// Read every run directory and render the sheet.
pub fn plot_dirs(dirs: &[PathBuf], opts: &SheetOptions) -> Result<String, Error> {
    let runs = dirs
        .iter()
        .zip(labels(dirs))
        .map(|(d, l)| read_run(Path::new(d), &l))
        .collect::<Result<Vec<_>, _>>()?;
    render_sheet(&runs, opts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_short_unless_ambiguous() {
        let p = |s: &str| PathBuf::from(s);
        assert_eq!(labels(&[p("out/a"), p("out/b")]), vec!["a", "b"]);
        assert_eq!(labels(&[p("x/run"), p("y/run")]), vec!["x/run", "y/run"]);
    }
}
