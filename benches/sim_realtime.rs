//! Simulated seconds per wall second of the dataset generator (goal ≥ 20× real time).
//! One iteration simulates 10 s after the 3 s warm-up (13 s of physics); the throughput is
//! reported in "elements" = simulated milliseconds, so criterion's elem/s ÷ 1000 is the
//! real-time factor. Two cases: the paper-like trot on flat ground, and the realistic
//! conditions on rough ground (heightfield, command schedule, friction patches, bus-instant reads).

mod common;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use resbench::sim::ground::FrictionPatches;
use resbench::sim::{generate, CommandParams, Sampling, SamplingSpec, SimConfig, Terrain};

fn bench(c: &mut Criterion) {
    let flat = SimConfig::new(Terrain::Flat, 200, 1);
    let mut rough = SimConfig::new(Terrain::ROUGH, 200, 1);
    rough.conditions.commands = Some(CommandParams::default());
    rough.conditions.friction_patches = Some(FrictionPatches::default());
    rough.sampling = SamplingSpec::both(Sampling::Instant);
    let mut g = c.benchmark_group("sim_realtime");
    for (name, cfg) in [("flat_13s_simulated", &flat), ("rough_commands_13s_simulated", &rough)] {
        g.throughput(Throughput::Elements((cfg.duration_s() * 1000.0).round() as u64));
        g.bench_function(name, |b| b.iter(|| generate(cfg, |_| {}).unwrap()));
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = bench
}
criterion_main!(benches);
