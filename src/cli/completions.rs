//! `ascent completions SHELL`, `ascent man [-o DIR]` and `ascent schema plan|fly`: shell
//! completions and manual pages generated from the clap definitions (clap_complete,
//! clap_mangen), and the JSON Schemas of the summaries.

use super::Cli;
use crate::app::schema::{output_schema_text, OutputKind};
use crate::error::Error;
use crate::output::write_atomic;
use clap::{Args, CommandFactory, ValueEnum};
use std::path::PathBuf;

/// Print a completion script for SHELL to standard output, e.g.
/// `ascent completions bash > ~/.local/share/bash-completion/completions/ascent`.
#[derive(Debug, Args)]
pub struct CompletionsArgs {
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

pub fn run_completions(args: &CompletionsArgs) -> Result<(), Error> {
    let mut cmd = Cli::command();
    clap_complete::generate(args.shell, &mut cmd, "ascent", &mut std::io::stdout());
    Ok(())
}

/// Print the manual page ascent(1) (roff) to standard output, or with `-o DIR` write
/// DIR/ascent.1 and one DIR/ascent-SUBCOMMAND.1 per subcommand.
#[derive(Debug, Args)]
pub struct ManArgs {
    #[arg(short = 'o', long = "out", value_name = "DIR")]
    pub out: Option<PathBuf>,
}

fn render(cmd: clap::Command) -> Result<Vec<u8>, Error> {
    let mut buf = Vec::new();
    clap_mangen::Man::new(cmd)
        .render(&mut buf)
        .map_err(|e| Error::Other(format!("cannot render the man page: {e}")))?;
    Ok(buf)
}

pub fn run_man(args: &ManArgs) -> Result<(), Error> {
    let cmd = Cli::command();
    match &args.out {
        None => {
            use std::io::Write;
            std::io::stdout()
                .write_all(&render(cmd)?)
                .map_err(|source| Error::Io {
                    path: "standard output".into(),
                    source,
                })
        }
        Some(dir) => {
            write_atomic(&dir.join("ascent.1"), &render(cmd.clone())?)?;
            for sub in cmd.get_subcommands() {
                let name = format!("ascent-{}", sub.get_name());
                let page = sub.clone().name(name.clone());
                write_atomic(&dir.join(format!("{name}.1")), &render(page)?)?;
            }
            Ok(())
        }
    }
}

/// Which JSON output's schema.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SchemaKind {
    /// summary.json of `ascent plan`.
    Plan,
    /// summary.json of `ascent fly`.
    Fly,
    /// summary.json of `ascent montecarlo` and `ascent merge`.
    Campaign,
    /// One line of a campaign's rows.jsonl.
    CampaignRow,
    /// A campaign's campaign.json.
    CampaignManifest,
}

/// Print the JSON Schema of a JSON file `ascent` writes (as docs/schemas/ ships it).
#[derive(Debug, Args)]
pub struct SchemaArgs {
    #[arg(value_enum)]
    pub kind: SchemaKind,
}

pub fn run_schema(args: &SchemaArgs) -> Result<(), Error> {
    print!(
        "{}",
        output_schema_text(match args.kind {
            SchemaKind::Plan => OutputKind::Plan,
            SchemaKind::Fly => OutputKind::Fly,
            SchemaKind::Campaign => OutputKind::Campaign,
            SchemaKind::CampaignRow => OutputKind::CampaignRow,
            SchemaKind::CampaignManifest => OutputKind::CampaignManifest,
        })
    );
    Ok(())
}
