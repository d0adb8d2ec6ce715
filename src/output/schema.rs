//! JSON Schemas (draft 2020-12) of the summary.json files, generated from the Rust types
//! that write them (schemars), so every field added to a summary type is in its schema.
//! Shipped in `docs/schemas/` (a test regenerates them and fails when they are stale).

use super::flight::FlightSummary;
use super::summary::Summary;

/// Which summary.json.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SummaryKind {
    /// `ascent plan`.
    Plan,
    /// `ascent fly`.
    Fly,
}

impl SummaryKind {
    pub const ALL: [SummaryKind; 2] = [Self::Plan, Self::Fly];

    /// The file name in docs/schemas/.
    pub fn file_name(self) -> &'static str {
        match self {
            Self::Plan => "plan-summary.schema.json",
            Self::Fly => "fly-summary.schema.json",
        }
    }
}

/// The schema as a JSON value.
pub fn summary_schema(kind: SummaryKind) -> serde_json::Value {
    let schema = match kind {
        SummaryKind::Plan => schemars::schema_for!(Summary),
        SummaryKind::Fly => schemars::schema_for!(FlightSummary),
    };
    serde_json::to_value(schema).expect("a schema is JSON")
}

/// The schema as the shipped file's text (pretty, newline-terminated).
pub fn summary_schema_text(kind: SummaryKind) -> String {
    let mut s = serde_json::to_string_pretty(&summary_schema(kind)).expect("a schema is JSON");
    s.push('\n');
    s
}
