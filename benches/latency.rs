//! Deployment latency (docs/deployment.md §4, "Estimator files"): one sample through a
//! trained estimator — encode, `Stepper::step`, GRF and contact readouts — for every registered
//! model with its default parameters, trained on `datasets/lilibot_flat.csv`.
//!
//! Run: `cargo bench --bench latency -- --noplot`. Criterion reports the mean per sample; before
//! each model's group the bench times 5000 single samples (the whole dataset, in order, after one
//! warm pass) with `Instant` and prints p50 / p99 / max, since a robot's control loop cares about
//! the tail. Goals (issue list of the deployment work): paper LSM (one 50 ms sample = 500 steps
//! of 0.1 ms) ≤ 60 µs, 100-unit ESN ≤ 2 µs.

mod common;

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};
use resbench::data::csv;
use resbench::deploy::{train, TrainSpec};
use resbench::readout::Ridge;
use resbench::reservoir::{ParamMap, REGISTRY};

fn latency(c: &mut Criterion) {
    let ds = csv::read_dataset(&Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets/lilibot_flat.csv"), 20).unwrap();
    let rows: Vec<Vec<f64>> = ds.torques.rows().into_iter().map(|r| r.to_vec()).collect();
    let params = ParamMap::new();
    for spec in REGISTRY {
        let t = TrainSpec { dataset: &ds, kind: spec.name, params: &params, seed: 1, train_frac: 0.8, ridge: Ridge::default(), rls: None };
        let est = train(&t).unwrap();
        // Percentiles from single-sample timings (a warm pass first: caches, event lists).
        let mut online = est.online(None).unwrap();
        for r in &rows {
            black_box(online.step(r, None).unwrap());
        }
        let mut online = est.online(None).unwrap();
        let mut ns: Vec<u128> = Vec::with_capacity(rows.len());
        for r in &rows {
            let s = Instant::now();
            black_box(online.step(black_box(r), None).unwrap());
            ns.push(s.elapsed().as_nanos());
        }
        ns.sort_unstable();
        let q = |f: f64| ns[((ns.len() - 1) as f64 * f).round() as usize] as f64 / 1e3;
        eprintln!(
            "latency {:<9} state {:>4}: p50 {:>8.2} µs  p99 {:>8.2} µs  max {:>8.2} µs  ({} samples)",
            spec.name,
            est.body.state_dim,
            q(0.5),
            q(0.99),
            q(1.0),
            ns.len()
        );

        let mut g = c.benchmark_group("estimate_sample");
        let mut online = est.online(None).unwrap();
        let mut k = 0usize;
        g.bench_function(spec.name, |b| {
            b.iter(|| {
                k = (k + 1) % rows.len();
                black_box(online.step(black_box(&rows[k]), None).unwrap())
            })
        });
        g.finish();
    }
}

criterion_group! { name = benches; config = common::criterion(); targets = latency }
criterion_main!(benches);
