//! Profiling driver for the LSM engine (not a benchmark; use `benches/lsm_paper.rs` for figures):
//! `cargo run --release --example lsm_run -- N_EXC N_INH PATTERNS REPS` runs the LSM REPS times
//! on random inputs and prints the counts, e.g. under `valgrind --tool=callgrind` or `perf`.

use ndarray::Array2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use resbench::reservoir::lsm::{Lsm, LsmParams};
use resbench::reservoir::Reservoir;

fn main() {
    let a: Vec<usize> = std::env::args().skip(1).map(|s| s.parse().expect("integer argument")).collect();
    let (ne, ni, n, reps) = (a.first().copied().unwrap_or(14), a.get(1).copied().unwrap_or(4), a.get(2).copied().unwrap_or(5000), a.get(3).copied().unwrap_or(1));
    let m = Lsm::new(LsmParams { n_exc: ne, n_inh: ni, ..LsmParams::default() }, 1).expect("valid parameters");
    let mut r = ChaCha8Rng::seed_from_u64(5);
    let x = Array2::from_shape_fn((n, 12), |_| r.random_range(0.0..50.0));
    let t = std::time::Instant::now();
    let mut sum = 0.0;
    for _ in 0..reps {
        let run = m.run(x.view()).expect("run");
        sum += run.states.sum();
        if reps == 1 {
            println!("{:?}", run.ops);
        }
    }
    println!("{ne}+{ni}, {n} patterns: {:.1} ms per run (state sum {sum})", t.elapsed().as_secs_f64() * 1e3 / reps as f64);
}
