//! The Izhikevich step against its arithmetic floor (issue 28 item 4), in ns per neuron-step, at
//! every SIMD level this CPU runs (docs/performance.md "Benches"):
//!
//! * `pass/LEVEL/N`: the neuron pass alone ([`izhikevich::step_all_on`]), N = 32, 256, 2048
//!   neurons, 1,000 steps of 0.1 ms with a constant input current per neuron drawn from 0–20 pA
//!   (tonic firing of a part of the population, resets included; no spike deliveries);
//! * `full/LEVEL/N`: the whole engine step of an LSM of N neurons (12 encoders + 80 % E + 20 % I
//!   liquid, the paper's wiring and tsodyks synapses), driven by 20 patterns of 60 ms (12,000
//!   steps): the same pass plus the generators, the spike rings and the synapses.
//!
//! Criterion reports elements per second with one element = one neuron-step, so the time per
//! element is the ns per neuron-step; the ratio full / pass at one N and level is the share of
//! the step that is not the neuron update.
//!
//! Run: `cargo bench --bench neuron_step -- --noplot`.

mod common;

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use ndarray::Array2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use resbench::reservoir::lsm::{Lsm, LsmParams};
use resbench::reservoir::Reservoir;
use resbench::simd::Simd;
use resbench::snn::izhikevich::{self, IzhParams};

const SIZES: [usize; 3] = [32, 256, 2048];
const STEPS: usize = 1000;

fn pass(c: &mut Criterion) {
    let mut g = c.benchmark_group("pass");
    let p = IzhParams::default();
    for simd in Simd::available() {
        for n in SIZES {
            let mut r = ChaCha8Rng::seed_from_u64(3);
            let cur: Vec<f64> = (0..n).map(|_| r.random_range(0.0..20.0)).collect();
            let mut v = vec![p.v_init; n];
            let mut u = vec![-13.0; n];
            let s = vec![0.0; n];
            let mut fired = vec![0u8; n];
            g.throughput(Throughput::Elements((n * STEPS) as u64));
            g.bench_with_input(BenchmarkId::new(simd.name(), n), &n, |b, _| {
                b.iter(|| {
                    let mut any = false;
                    for _ in 0..STEPS {
                        any |= izhikevich::step_all_on(simd, &p, 0.1, &mut v, &mut u, black_box(&cur), black_box(&s), &mut fired);
                    }
                    any
                })
            });
        }
    }
    g.finish();
}

fn full(c: &mut Criterion) {
    let mut g = c.benchmark_group("full");
    let mut r = ChaCha8Rng::seed_from_u64(5);
    let x = Array2::from_shape_fn((20, 12), |_| r.random_range(0.0..50.0));
    for simd in Simd::available() {
        for n in SIZES {
            let liquid = n - 12;
            let n_inh = liquid / 5;
            let p = LsmParams { n_exc: liquid - n_inh, n_inh, ..LsmParams::default() };
            let m = Lsm::new(p, 1).unwrap().with_simd(simd);
            let steps = m.run(x.view()).unwrap().ops.neuron_updates / m.neurons() as u64;
            g.throughput(Throughput::Elements(steps * n as u64));
            g.bench_with_input(BenchmarkId::new(simd.name(), n), &n, |b, _| b.iter(|| m.run(black_box(x.view())).unwrap()));
        }
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = pass, full
}
criterion_main!(benches);
