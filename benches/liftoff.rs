//! Benchmarks of whole plans from lift-off (atmospheric solver + AMS + junction, Sec. 5.1)
//! from the default cold start: `cargo bench --bench liftoff`. README quotes the medians.

use ascent::app::plan::plan;
use ascent::mission::load_mission;
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::PathBuf;

fn mission(name: &str, set: &[&str]) -> ascent::mission::Mission {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("missions")
        .join(name);
    load_mission(&p, &set.iter().map(|s| s.to_string()).collect::<Vec<_>>())
        .expect("shipped mission loads")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("liftoff");
    g.sample_size(10);
    // Mission 3 at 185.2 km as shipped (q-limit on, heads-up frame, 10 s vertical rise)
    // with the FD solver, from the cold start.
    let m3 = mission("ch6-m3.toml", &["endo.solver=fd"]);
    g.bench_function("plan_ch6_m3_fd", |b| {
        b.iter(|| plan(&m3).expect("converges"))
    });
    let fd = mission("ch6-m4.toml", &["endo.solver=fd", "endo.q_limit=false"]);
    g.bench_function("plan_ch6_m4_fd_open_loop", |b| {
        b.iter(|| plan(&fd).expect("converges"))
    });
    // The full FPI plan of Mission 3 at 185.2 km from the default cold start, with the
    // mission's q-limit (on).
    let fpi = mission("ch6-m3.toml", &["endo.solver=fpi"]);
    g.bench_function("plan_ch6_m3_fpi", |b| {
        b.iter(|| plan(&fpi).expect("converges"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
