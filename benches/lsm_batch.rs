//! The batch engine (`resbench::snn::batch`, K networks with their neuron state as one structure of
//! arrays) against one network at a time: K = 1, 4,
//! 16 paper LSMs (seeds 1..=K, 14 E + 4 I, 500 patterns = 300,010 steps each), both paths in one
//! run. Throughput is in networks, so the two `thrpt` lines of one K compare directly; their
//! ratio is also printed (a quick timing of one pass each, outside criterion).
//!
//! Run: `cargo bench --bench lsm_batch -- --noplot`.

mod common;

use std::time::Instant;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use ndarray::Array2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use resbench::reservoir::lsm::{Lsm, LsmParams};
use resbench::reservoir::{run_all, Reservoir};

fn inputs(n: usize) -> Array2<f64> {
    let mut r = ChaCha8Rng::seed_from_u64(5);
    Array2::from_shape_fn((n, 12), |_| r.random_range(0.0..50.0))
}

fn bench(c: &mut Criterion) {
    let x = inputs(500);
    let mut g = c.benchmark_group("lsm_batch");
    for k in [1usize, 4, 16] {
        let models: Vec<Lsm> = (1..=k as u64).map(|s| Lsm::new(LsmParams::default(), s).unwrap()).collect();
        let group: Vec<(&dyn Reservoir, _)> = models.iter().map(|m| (m as &dyn Reservoir, x.view())).collect();
        let single = || models.iter().map(|m| m.run(x.view()).unwrap()).collect::<Vec<_>>();
        let batch = || run_all(&group).into_iter().map(|r| r.unwrap()).collect::<Vec<_>>();
        let t = Instant::now();
        let a = single();
        let t_single = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let b = batch();
        let t_batch = t.elapsed().as_secs_f64();
        assert!(a.iter().zip(&b).all(|(a, b)| a.states == b.states && a.ops == b.ops), "batch differs from single runs");
        eprintln!("K = {k}: single {:.1} ms/network, batch {:.1} ms/network, ratio {:.2}", 1e3 * t_single / k as f64, 1e3 * t_batch / k as f64, t_single / t_batch);
        g.throughput(Throughput::Elements(k as u64));
        g.bench_with_input(BenchmarkId::new("single", k), &k, |bch, _| bch.iter(single));
        g.bench_with_input(BenchmarkId::new("batch", k), &k, |bch, _| bch.iter(batch));
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = bench
}
criterion_main!(benches);
