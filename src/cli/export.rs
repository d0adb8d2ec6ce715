//! `ascent export DIR [--format oem|opm] [--encoding kvn|xml] [--frame gcrf|eme2000|ecef] [--epoch UTC] [-o FILE]`.

use crate::app::export::{export, Encoding, ExportOptions, MessageKind};
use crate::error::{Error, InputError};
use crate::model::frames::epoch::LiftoffEpoch;
use crate::model::frames::standard::StandardFrame;
use crate::output::write_atomic;
use clap::{Args, ValueEnum};
use std::path::PathBuf;

/// The message format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// CCSDS Orbit Ephemeris Message: every profile row, one segment per arc.
    Oem,
    /// CCSDS Orbit Parameter Message: the state at the last row (insertion).
    Opm,
}

/// How the message is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EncodingArg {
    /// Keyword = value notation (CCSDS 502.0-B-2).
    #[value(alias = "KVN")]
    Kvn,
    /// XML (CCSDS 505.0-B-2, NDM/XML 2.0, unqualified element names).
    #[value(alias = "XML")]
    Xml,
}

/// The frame of the states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Frame {
    /// Geocentric celestial reference frame (REF_FRAME = GCRF).
    #[value(alias = "GCRF")]
    Gcrf,
    /// Mean equator and equinox of J2000.0 (REF_FRAME = EME2000).
    #[value(alias = "EME2000")]
    Eme2000,
    /// Earth-fixed: the model's rotating Earth (REF_FRAME = ITRF2000, no polar motion).
    #[value(alias = "ECEF")]
    Ecef,
}

/// Write a `plan` or `fly` output directory (DIR/summary.json, DIR/profile.csv) as a CCSDS
/// message in a frame other tools know (docs/output-format.md, "export"). Needs the
/// lift-off epoch: the mission's `epoch_utc` (recorded in summary.json) or `--epoch`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// Output directory of `ascent plan` or `ascent fly`.
    pub dir: PathBuf,
    #[arg(long = "format", value_enum, default_value = "oem")]
    pub format: Format,
    #[arg(long = "encoding", value_enum, default_value = "kvn")]
    pub encoding: EncodingArg,
    #[arg(long = "frame", value_enum, default_value = "gcrf")]
    pub frame: Frame,
    /// Lift-off epoch (UTC, ISO 8601, e.g. 2026-06-01T12:00:00Z); replaces the summary's.
    #[arg(long = "epoch", value_name = "UTC")]
    pub epoch: Option<String>,
    /// UT1 - UTC (s) with --epoch (0 by default).
    #[arg(long = "ut1-minus-utc", value_name = "S", allow_hyphen_values = true)]
    pub ut1_minus_utc_s: Option<f64>,
    /// OBJECT_NAME (the mission name by default).
    #[arg(long = "object-name")]
    pub object_name: Option<String>,
    /// OBJECT_ID (the object name by default).
    #[arg(long = "object-id")]
    pub object_id: Option<String>,
    /// Output file; standard output by default.
    #[arg(short = 'o', long = "out", value_name = "FILE")]
    pub out: Option<PathBuf>,
}

pub fn run(args: &ExportArgs) -> Result<(), Error> {
    let epoch = match (&args.epoch, args.ut1_minus_utc_s) {
        (Some(e), dut1) => Some(
            LiftoffEpoch::parse(e, dut1.unwrap_or(0.0))
                .map_err(|m| InputError::new("--epoch", "", m))?,
        ),
        (None, Some(_)) => {
            return Err(InputError::new(
                "--ut1-minus-utc",
                "",
                "only with --epoch (the summary's epoch carries its own UT1 - UTC)",
            )
            .into())
        }
        (None, None) => None,
    };
    let opts = ExportOptions {
        kind: match args.format {
            Format::Oem => MessageKind::Oem,
            Format::Opm => MessageKind::Opm,
        },
        encoding: match args.encoding {
            EncodingArg::Kvn => Encoding::Kvn,
            EncodingArg::Xml => Encoding::Xml,
        },
        frame: match args.frame {
            Frame::Gcrf => StandardFrame::Gcrf,
            Frame::Eme2000 => StandardFrame::Eme2000,
            Frame::Ecef => StandardFrame::Ecef,
        },
        epoch,
        object_name: args.object_name.clone(),
        object_id: args.object_id.clone(),
    };
    let text = export(&args.dir, &opts)?;
    match &args.out {
        Some(path) => write_atomic(path, text.as_bytes()),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}
