//! `ascent plot DIR [DIR2 ...] [-o FILE.svg] [--mission MISSION]`.

use super::say;
use crate::error::{Error, InputError};
use crate::mission::load_mission;
use crate::model::planet::Planet;
use crate::output::plot::{plot_dirs, SheetOptions};
use crate::output::write_atomic;
use clap::Args;
use std::path::PathBuf;

/// Draw the outputs of `ascent plan` (DIR/summary.json, DIR/profile.csv) as one SVG sheet:
/// ground track, altitude, inertial velocity, flight-path angle, angle of attack, pitch,
/// yaw, throttle, axial acceleration and dynamic pressure against time, events as dashed
/// verticals. Several directories are overlaid with a legend.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Run directories written by `ascent plan -o DIR`.
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Output SVG file; DIR/plot.svg by default for one directory, required for several.
    #[arg(short = 'o', long = "out", value_name = "FILE.svg")]
    pub out: Option<PathBuf>,
    /// The mission the runs fly: its vehicle's `max_dynamic_pressure_pa` is drawn as the
    /// q-limit line and its planet's rotation sets the ground-track longitudes (the
    /// default Earth of docs/model.md without it).
    #[arg(long = "mission", value_name = "MISSION")]
    pub mission: Option<PathBuf>,
}

pub fn run(args: &PlotArgs) -> Result<(), Error> {
    let out = match (&args.out, args.dirs.as_slice()) {
        (Some(o), _) => o.clone(),
        (None, [one]) => one.join("plot.svg"),
        (None, _) => {
            return Err(InputError::new(
                "-o",
                "",
                format!(
                    "{} run directories given: name the output with -o FILE.svg",
                    args.dirs.len()
                ),
            )
            .into())
        }
    };
    let opts = match &args.mission {
        Some(path) => {
            let m = load_mission(path, &[])?;
            SheetOptions {
                q_limit_pa: m.vehicle.limits.max_dynamic_pressure_pa,
                rotation_rad_s: m.planet.rotation_rad_s,
            }
        }
        None => SheetOptions {
            q_limit_pa: None,
            rotation_rad_s: Planet::default().rotation_rad_s,
        },
    };
    let svg = plot_dirs(&args.dirs, &opts)?;
    write_atomic(&out, svg.as_bytes())?;
    say!("wrote {}", out.display());
    Ok(())
}
