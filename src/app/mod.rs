//! The jobs behind the subcommands, as library functions (the CLI only parses and maps
//! errors to exit codes).

pub mod anchor;
pub mod drops;
pub mod export;
pub mod fly;
pub mod isolate;
pub mod montecarlo;
pub mod plan;
pub mod progress;
pub mod robustness;
pub mod robustness_row;
pub mod robustness_table;
pub mod schema;
pub mod steering_flight;
pub mod sweep;
pub mod truth_check;
