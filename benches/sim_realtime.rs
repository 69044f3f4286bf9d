//! Simulated seconds per wall second of the dataset generator (goal ≥ 20× real time).
//! One iteration simulates 10 s after the 3 s warm-up (13 s of physics); the throughput is
//! reported in "elements" = simulated milliseconds, so criterion's elem/s ÷ 1000 is the
//! real-time factor.

mod common;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use resbench::sim::{generate, SimConfig, Terrain};

fn bench(c: &mut Criterion) {
    let cfg = SimConfig::new(Terrain::Flat, 200, 1);
    let sim_ms = (cfg.duration_s() * 1000.0).round() as u64;
    let mut g = c.benchmark_group("sim_realtime");
    g.throughput(Throughput::Elements(sim_ms));
    g.bench_function("flat_13s_simulated", |b| b.iter(|| generate(&cfg, |_| {}).unwrap()));
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = bench
}
criterion_main!(benches);
