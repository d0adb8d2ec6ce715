//! JSON Schemas (draft 2020-12) of the JSON files `ascent` writes, generated from the Rust
//! types that write them (schemars), so every field added to an output type is in its
//! schema. Shipped in `docs/schemas/` (a test regenerates them and fails when they are
//! stale); `ascent schema KIND` prints one.

use super::montecarlo::campaign::{CampaignSummary, Manifest};
use crate::output::campaign_row::RunRow;
use crate::output::flight::FlightSummary;
use crate::output::summary::Summary;

/// Which JSON output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputKind {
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

impl OutputKind {
    pub const ALL: [OutputKind; 5] = [
        Self::Plan,
        Self::Fly,
        Self::Campaign,
        Self::CampaignRow,
        Self::CampaignManifest,
    ];

    /// The file name in docs/schemas/.
    pub fn file_name(self) -> &'static str {
        match self {
            Self::Plan => "plan-summary.schema.json",
            Self::Fly => "fly-summary.schema.json",
            Self::Campaign => "campaign-summary.schema.json",
            Self::CampaignRow => "campaign-row.schema.json",
            Self::CampaignManifest => "campaign-manifest.schema.json",
        }
    }
}

/// The schema as a JSON value.
pub fn output_schema(kind: OutputKind) -> serde_json::Value {
    let schema = match kind {
        OutputKind::Plan => schemars::schema_for!(Summary),
        OutputKind::Fly => schemars::schema_for!(FlightSummary),
        OutputKind::Campaign => schemars::schema_for!(CampaignSummary),
        OutputKind::CampaignRow => schemars::schema_for!(RunRow),
        OutputKind::CampaignManifest => schemars::schema_for!(Manifest),
    };
    serde_json::to_value(schema).expect("a schema is JSON")
}

/// The schema as the shipped file's text (pretty, newline-terminated).
pub fn output_schema_text(kind: OutputKind) -> String {
    let mut s = serde_json::to_string_pretty(&output_schema(kind)).expect("a schema is JSON");
    s.push('\n');
    s
}
