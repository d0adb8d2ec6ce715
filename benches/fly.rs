//! Benchmarks of closed-loop flights (`ascent fly`): Mission 1 from its vacuum start
//! state (AMS every second, 602 re-plans, truth integration at 1e-10), and Missions 6, 7, 8
//! from lift-off (Table 7.1) with the mission defaults: q-limit on, first stage re-planned
//! every second (FD or FPI + AMS + junction on [t, tau_1]), then AMS every second. Run with
//! `cargo bench --bench fly`; README quotes the medians.

use ascent::app::fly::fly;
use ascent::mission::load_mission;
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::PathBuf;

fn mission(name: &str, set: &[&str]) -> ascent::mission::Mission {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("missions/{name}.toml"));
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    load_mission(&p, &set).expect("shipped mission loads")
}

fn bench(c: &mut Criterion) {
    let m1 = mission("ch6-m1", &[]);
    c.bench_function("fly_ch6_m1_vacuum_closed_loop", |b| {
        b.iter(|| fly(&m1).expect("flies"))
    });
    let mut g = c.benchmark_group("liftoff");
    g.sample_size(10);
    for solver in ["fd", "fpi"] {
        for name in ["ch6-m6", "ch6-m7", "ch6-m8"] {
            let m = mission(name, &[&format!("endo.solver={solver}")]);
            g.bench_function(
                format!("fly_{}_{solver}_closed_loop", name.replace('-', "_")),
                |b| b.iter(|| fly(&m).expect("flies")),
            );
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
