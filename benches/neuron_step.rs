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
//! * `pass_iaf/LEVEL/N`: the `iaf_psc_exp` pass alone ([`iaf_psc_exp::update_on`], Maass's
//!   neuron: τ_m 30 ms, C_m 30 nF, θ 15 mV, reset 13.5 mV, 3 ms refractory), the same sizes and
//!   steps, a constant current per neuron from 0–20 nA (V∞ = 0–20 mV: tonic firing above 15 nA);
//!   its full step is Maass's column in `benches/lif_maass.rs`.
//!
//! Criterion reports elements per second with one element = one neuron-step, so the time per
//! element is the ns per neuron-step; the ratio full / pass at one N and level is the share of
//! the step that is not the neuron update.
//!
//! Run: `cargo bench --bench neuron_step -- --noplot`.

mod common;

use std::hint::black_box;

use criterion::measurement::WallTime;
use criterion::{criterion_group, criterion_main, BenchmarkGroup, BenchmarkId, Criterion, Throughput};
use ndarray::Array2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use resbench::reservoir::lsm::{Lsm, LsmParams};
use resbench::reservoir::Reservoir;
use resbench::simd::Simd;
use resbench::snn::iaf_psc_exp::{self, Consts, IafArrays, IafPscExp};
use resbench::snn::izhikevich::{self, IzhParams};

const SIZES: [usize; 3] = [32, 256, 2048];
const STEPS: usize = 1000;

/// One pass bench: `STEPS` calls of `step` on `n` neurons at `simd`.
fn bench_pass(g: &mut BenchmarkGroup<'_, WallTime>, simd: Simd, n: usize, mut step: impl FnMut() -> bool) {
    g.throughput(Throughput::Elements((n * STEPS) as u64));
    g.bench_with_input(BenchmarkId::new(simd.name(), n), &n, |b, _| b.iter(|| (0..STEPS).fold(false, |any, _| any | step())));
}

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
            bench_pass(&mut g, simd, n, || izhikevich::step_all_on(simd, &p, 0.1, &mut v, &mut u, black_box(&cur), black_box(&s), &mut fired));
        }
    }
    g.finish();
}

fn pass_iaf(c: &mut Criterion) {
    let mut g = c.benchmark_group("pass_iaf");
    let m = IafPscExp::new(30.0, 30_000.0, 3.0, 6.0, 0.1).expect("Maass's neuron");
    for simd in Simd::available() {
        for n in SIZES {
            let mut r = ChaCha8Rng::seed_from_u64(3);
            let cur: Vec<f64> = (0..n).map(|_| r.random_range(0.0..20_000.0)).collect();
            let consts = vec![Consts { theta: 15.0, reset: 13.5, ref_steps: 30, i_e: 0.0 }; n];
            let mut a = IafArrays::new(&consts, &vec![13.5; n]);
            let s = vec![0.0; 2 * n];
            let mut fired = vec![0u8; n];
            bench_pass(&mut g, simd, n, || iaf_psc_exp::update_on(simd, &m, &mut a, black_box(&cur), black_box(&s), &mut fired));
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
            let ops = m.run(x.view()).unwrap().ops;
            let steps = ops.neuron_updates / m.neurons() as u64;
            if simd == Simd::available()[0] {
                eprintln!("full/{n}: {steps} steps, {:.4} synaptic events per neuron-step", ops.synaptic_events as f64 / ops.neuron_updates as f64);
            }
            g.throughput(Throughput::Elements(steps * n as u64));
            g.bench_with_input(BenchmarkId::new(simd.name(), n), &n, |b, _| b.iter(|| m.run(black_box(x.view())).unwrap()));
        }
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = pass, pass_iaf, full
}
criterion_main!(benches);
