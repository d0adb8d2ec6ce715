//! Benchmarks of the vacuum solver (AMS): one cold solve of Mission 1 (Table 6.2, first
//! row) and the whole Table 6.2 sweep (five altitudes, in sequence). Run with
//! `cargo bench --bench ams`; README quotes the medians.

use ascent::mission::load_mission;
use ascent::vacuum::plan::solve_cold;
use ascent::vacuum::VacuumInput;
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::PathBuf;

fn mission(alt_km: f64) -> ascent::mission::Mission {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("missions/ch6-m1.toml");
    load_mission(&p, &[format!("target.insertion_altitude_km={alt_km}")])
        .expect("shipped mission loads")
}

fn bench(c: &mut Criterion) {
    let m = mission(152.383325);
    let start = ascent::app::plan::vacuum_start(&m).expect("vacuum mission");
    let input = VacuumInput::from_mission(&m);
    c.bench_function("ams_solve_ch6_m1_152km", |b| {
        b.iter(|| solve_cold(&input, &start).expect("converges"))
    });
    let sweep: Vec<_> = [152.383325, 251.883325, 351.383325, 450.883325, 550.383325]
        .iter()
        .map(|&a| VacuumInput::from_mission(&mission(a)))
        .collect();
    c.bench_function("ams_table_6_2_sweep", |b| {
        b.iter(|| {
            for m in &sweep {
                solve_cold(m, &start).expect("converges");
            }
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
