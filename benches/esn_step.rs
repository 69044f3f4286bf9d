//! ESN step cost (docs/models.md §3): 100 units, 12 inputs, 5000 steps; the machine's dense
//! matrix–vector throughput at that size (this crate's kernel, ndarray's `dot`); tanh alone; a
//! sweep over 50 – 1 600 units with dense and sparse (SELL-8) W; the `tdl` baseline.
//!
//! Run: `cargo bench --bench esn_step -- --noplot`.
//! Per-step time = reported time / steps; the `thrpt` of the mat-vec group is in FLOP/s
//! (2 · rows · cols per mat-vec).

mod common;

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use ndarray::{Array1, Array2};
use rand::{RngExt, SeedableRng};
use resbench::reservoir::esn::{weights, Esn, EsnParams, Kernel, Matrix, Storage};
use resbench::reservoir::tdl::{Tdl, TdlParams};
use resbench::reservoir::Reservoir;


fn uniform(n: usize, d: usize, seed: u64) -> Array2<f64> {
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    Array2::from_shape_fn((n, d), |_| r.random_range(-1.0..1.0))
}

/// One model, both storages, from the same weights.
fn esn_pair(units: usize, conn: f64, seed: u64) -> (Esn, Esn) {
    let p = EsnParams { units, rc_connectivity: conn, ..Default::default() };
    let w = weights::recurrent(&p, seed).unwrap();
    let w_in = weights::input(&p, 12, seed);
    let mk = |s| Esn::from_matrices(w.view(), w_in.view(), p.lr, p.washout, false, s).unwrap();
    (mk(Storage::Dense), mk(Storage::Sparse))
}

fn esn_100(c: &mut Criterion) {
    let steps = 5000;
    let u = uniform(steps, 12, 1);
    let mut g = c.benchmark_group("esn_step_100u_12in");
    g.throughput(Throughput::Elements(steps as u64));
    g.warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4));
    let default = Esn::new(&EsnParams::default(), 12, 1).unwrap();
    g.bench_function("default_auto_5000", |b| b.iter(|| default.run(black_box(u.view())).unwrap()));
    let (d, s) = esn_pair(100, 0.1, 1);
    g.bench_function("conn0.1_dense_5000", |b| b.iter(|| d.run(black_box(u.view())).unwrap()));
    g.bench_function("conn0.1_sparse_5000", |b| b.iter(|| s.run(black_box(u.view())).unwrap()));
    let (full, _) = esn_pair(100, 1.0, 1);
    g.bench_function("conn1.0_dense_5000", |b| b.iter(|| full.run(black_box(u.view())).unwrap()));
    g.finish();
}

fn matvec_100(c: &mut Criterion) {
    let n = 100;
    let a = uniform(n, n, 2);
    let x: Vec<f64> = uniform(1, n, 3).into_raw_vec_and_offset().0;
    let mut y = vec![0.0; n];
    let mut g = c.benchmark_group("matvec_100x100");
    g.throughput(Throughput::Elements(2 * (n * n) as u64));
    g.warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    let k = Kernel::chosen().unwrap();
    let dense = Matrix::from_dense(a.view(), Storage::Dense);
    g.bench_function(format!("resbench_dense_{k:?}"), |b| {
        b.iter(|| {
            y.fill(0.0);
            dense.mul_add_to(black_box(&x), &mut y, k);
            black_box(&y);
        })
    });
    let mut sp = a.clone();
    sp.indexed_iter_mut().for_each(|((i, j), v)| if (i * 37 + j * 11) % 10 != 0 { *v = 0.0 });
    let sparse = Matrix::from_dense(sp.view(), Storage::Sparse);
    g.bench_function(format!("resbench_sparse_density0.1_{k:?}"), |b| {
        b.iter(|| {
            y.fill(0.0);
            sparse.mul_add_to(black_box(&x), &mut y, k);
            black_box(&y);
        })
    });
    let xa = Array1::from(x.clone());
    g.bench_function("ndarray_dot", |b| b.iter(|| black_box(a.dot(black_box(&xa)))));
    g.finish();

    let mut g = c.benchmark_group("tanh_100");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("f64_tanh", |b| {
        b.iter(|| {
            for (o, &v) in y.iter_mut().zip(black_box(&x)) {
                *o = v.tanh();
            }
            black_box(&y);
        })
    });
    let mut out = vec![0.0; n];
    g.bench_function(format!("resbench_tanh_leak_{k:?}"), |b| {
        b.iter(|| {
            resbench::reservoir::esn::tanh::leak(k, black_box(&x), &y, &mut out, 0.0, 1.0);
            black_box(&out);
        })
    });
    g.finish();
}

fn sweep(c: &mut Criterion) {
    let steps = 500;
    let u = uniform(steps, 12, 4);
    let mut g = c.benchmark_group("esn_sweep_conn0.1_500steps");
    g.sample_size(10).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    g.throughput(Throughput::Elements(steps as u64));
    for units in [50, 100, 200, 400, 800, 1600] {
        let (d, s) = esn_pair(units, 0.1, 5);
        g.bench_with_input(BenchmarkId::new("dense", units), &units, |b, _| b.iter(|| d.run(u.view()).unwrap()));
        g.bench_with_input(BenchmarkId::new("sparse", units), &units, |b, _| b.iter(|| s.run(u.view()).unwrap()));
    }
    g.finish();
}

/// One streamed sample of the default ESN (stepper, no readout): the per-sample cost on a robot.
fn stream_one(c: &mut Criterion) {
    let esn = Esn::new(&EsnParams::default(), 12, 1).unwrap();
    let u = uniform(1000, 12, 7);
    let mut st = esn.start().unwrap();
    let mut out = vec![0.0; esn.state_dim()];
    let mut t = 0;
    let mut g = c.benchmark_group("esn_stream");
    g.bench_function("default_one_sample", |b| {
        b.iter(|| {
            st.step(black_box(u.row(t % 1000).as_slice().unwrap()), &mut out).unwrap();
            t += 1;
            black_box(&out);
        })
    });
    g.finish();
}

fn tdl(c: &mut Criterion) {
    let steps = 5000;
    let u = uniform(steps, 12, 6);
    let t = Tdl::new(&TdlParams::default(), 12).unwrap();
    let mut g = c.benchmark_group("tdl");
    g.throughput(Throughput::Elements(steps as u64));
    g.bench_function("lags5_12in_5000", |b| b.iter(|| t.run(black_box(u.view())).unwrap()));
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = esn_100, matvec_100, sweep, stream_one, tdl
}
criterion_main!(benches);
