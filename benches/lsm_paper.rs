//! The paper's LSM over 5000 patterns (300 s biological, 3,000,010 steps; NEST 3.10 ≈ 6.2 s
//! CPU, goal ≤ 0.15 s), and larger liquids (1,000 and 10,000 neurons, fewer patterns) for the
//! per-step cost. Run: `cargo bench --bench lsm_paper -- --noplot`.
//!
//! Cost model (measured on the shared 2-core machine, load ≈ 2.5, branch `perf`): paper network
//! ≈ 87 ns per step (30 neurons padded to 32 = four AVX-512 vectors, 0.89 spike deliveries per
//! step; the floor is the neuron update's ≈ 13-operation dependency chain per step); 1,012
//! neurons ≈ 3.2 µs per step (59 deliveries); 10,012 neurons ≈ 44 µs per step (602 deliveries).
//! Past a few hundred neurons the cost grows with the spike deliveries (tsodyks: three libm
//! exp/expm1 per synapse and spike, shared by consecutive synapses of one class) and the noise
//! heap (O(log trains) per event, 10 % at 10k); the vectorised neuron pass (≈ 3 instructions per
//! neuron and step) is a minor part. perf: simulate ≈ 71 %, libm exp ≈ 13 %, heap ≈ 7–10 %.

mod common;

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use ndarray::Array2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use resbench::reservoir::lsm::{Lsm, LsmParams};
use resbench::reservoir::Reservoir;

fn inputs(n: usize) -> Array2<f64> {
    let mut r = ChaCha8Rng::seed_from_u64(5);
    Array2::from_shape_fn((n, 12), |_| r.random_range(0.0..50.0))
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("lsm_paper");
    g.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4));
    let cases = [(14usize, 4usize, 5000usize), (800, 200, 200), (8000, 2000, 20)];
    for (ne, ni, n) in cases {
        let p = LsmParams { n_exc: ne, n_inh: ni, ..LsmParams::default() };
        let m = Lsm::new(p, 1).unwrap();
        let x = inputs(n);
        let r = m.run(x.view()).unwrap();
        let steps = r.ops.neuron_updates / m.neurons() as u64;
        eprintln!(
            "{}+{} liquid, {} patterns: {} steps, {} neurons, {} synaptic events ({:.2} per step)",
            ne, ni, n, steps, m.neurons(), r.ops.synaptic_events, r.ops.synaptic_events as f64 / steps as f64
        );
        g.bench_function(format!("liquid_{}_patterns_{}", ne + ni, n), |b| b.iter(|| m.run(x.view()).unwrap()));
    }
    g.finish();

    // One streamed 60 ms sample of the paper LSM (600 steps of 0.1 ms: 50 ms stimulus + gap).
    let m = Lsm::new(LsmParams::default(), 1).unwrap();
    let x = inputs(1000);
    let mut st = m.start().unwrap();
    let mut out = vec![0.0; m.state_dim()];
    let mut t = 0;
    let mut g = c.benchmark_group("lsm_stream");
    g.bench_function("paper_one_sample", |b| {
        b.iter(|| {
            st.step(x.row(t % 1000).as_slice().unwrap(), &mut out).unwrap();
            t += 1;
            std::hint::black_box(&out);
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = bench
}
criterion_main!(benches);
