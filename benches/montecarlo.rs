//! Campaign throughput (issue 16): one dispersed closed-loop run of `ascent montecarlo`
//! (draw, fly, classify; `run::montecarlo::run::fly_run`) on one core, for a vacuum
//! mission (examples/slurm/ch6-m1-dispersed.toml: Mission 1 from its start state with
//! thrust, mass-flow and start-state dispersions) and a lift-off mission
//! (missions/ch6-m6-dispersed.toml: Mission 6, FD, the README campaign's dispersions).
//! Each iteration flies the next run index, so the iterations are different draws.
//! Flights per second per core = 1 / the time per iteration. Run with
//! `cargo bench --bench montecarlo`; README quotes the medians.

use ascent::app::montecarlo::run::fly_run;
use ascent::mission::load_mission;
use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use std::path::PathBuf;

fn bench(c: &mut Criterion) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut g = c.benchmark_group("montecarlo");
    g.sample_size(10);
    g.sampling_mode(SamplingMode::Flat);
    for (name, file) in [
        (
            "run_vacuum_ch6_m1_dispersed",
            "examples/slurm/ch6-m1-dispersed.toml",
        ),
        (
            "run_liftoff_ch6_m6_dispersed_fd",
            "missions/ch6-m6-dispersed.toml",
        ),
    ] {
        let m = load_mission(&root.join(file), &[]).expect("shipped mission loads");
        let mut run = 0u64;
        g.bench_function(name, |b| {
            b.iter(|| {
                run += 1;
                fly_run(&m, 1, run, None)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
