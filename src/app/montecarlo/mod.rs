//! `ascent montecarlo`: dispersion campaigns of closed-loop flights, and `ascent merge`.
//!
//! Each run i draws its truth from the mission's `[dispersions]` with random numbers that
//! depend only on (seed, i) ([`rng`]: ChaCha8 seeded from the seed, stream i), flies
//! `fly`'s closed loop against it with the guidance on the nominal mission
//! ([`crate::fly::fly_truth`]) and records one row ([`row`]). A campaign is sharded by run
//! index (run i belongs to shard i mod N), so shards merge to exactly the rows of the
//! unsplit campaign ([`merge`]). Statistics: [`stats`]; files: docs/campaigns.md.

pub mod campaign;
pub mod draw;
pub mod merge;
pub mod rng;
pub mod run;
pub mod sample;
pub mod shard;
pub mod stats;
