//! Convergence of the dataset generator's integrator settings (docs/robot.md §1).
//!
//! The walk is chaotic at the contacts: two runs with different step settings part ways within
//! a second, so sample-by-sample differences measure that divergence, not the integrator's
//! error. What must converge are the walk's statistics. This example compares the gait-phase
//! profiles (mean torque of each joint and mean GRF of each leg in 20 bins of the gait phase)
//! of each setting with those of a fine reference (dt 0.5 ms, 8 sub-steps, 4 PGS iterations),
//! next to the reference's own standard error per bin: a converged setting differs by about
//! √2 × that standard error (two independent estimates of the same profile), an unconverged one
//! by more. It also prints each setting's speed (simulated s per wall s, this machine, this run).
//!
//! ```text
//! cargo run --release --example sim_convergence -- [SAMPLES (default 600)] [flat|rough]
//! ```

use std::time::Instant;

use resbench::data::Dataset;
use resbench::sim::ground::FrictionPatches;
use resbench::sim::{generate, CommandParams, Sampling, SamplingSpec, SimConfig, Terrain};

const BINS: usize = 20;

/// (dt in s, sub-steps, PGS iterations) compared with the reference; the first is the default.
const SETTINGS: [(f64, usize, usize); 7] =
    [(0.001, 4, 2), (0.001, 8, 2), (0.001, 3, 2), (0.001, 3, 3), (0.001, 2, 2), (0.001, 2, 4), (0.002, 8, 2)];
const REFERENCE: (f64, usize, usize) = (0.0005, 8, 4);

fn config(rough: bool, samples: usize, (dt, substeps, pgs): (f64, usize, usize)) -> SimConfig {
    let mut c = SimConfig::new(if rough { Terrain::ROUGH } else { Terrain::Flat }, samples, 1);
    c.params.dt_s = dt;
    c.params.substeps = substeps;
    c.params.pgs_iterations = pgs;
    if rough {
        c.conditions.commands = Some(CommandParams::default());
        c.conditions.friction_patches = Some(FrictionPatches::default());
        c.sampling = SamplingSpec::both(Sampling::Instant);
    }
    c
}

/// Phase profiles: per bin, the 12 mean torques then the 4 mean GRFs; and the rms standard
/// error of a bin mean over the torque and the GRF channels.
struct Profiles {
    mean: Vec<[f64; 16]>,
    se_torque: f64,
    se_grf: f64,
}

fn profiles(ds: &Dataset) -> Result<Profiles, String> {
    let phase = &ds.extra.iter().find(|(n, _)| n.contains("phase")).ok_or("the generated dataset has no gait-phase column")?.1;
    let mut sum = vec![[0.0; 16]; BINS];
    let mut sq = vec![[0.0; 16]; BINS];
    let mut n = [0usize; BINS];
    for i in 0..ds.torques.nrows() {
        let b = ((phase[i] * BINS as f64) as usize).min(BINS - 1);
        n[b] += 1;
        for c in 0..16 {
            let v = if c < 12 { ds.torques[[i, c]] } else { ds.grf[[i, c - 12]] };
            sum[b][c] += v;
            sq[b][c] += v * v;
        }
    }
    if n.iter().any(|&k| k < 2) {
        return Err(format!("too few samples for {BINS} phase bins (at least 2 per bin); use more samples"));
    }
    let (mut var_t, mut var_g) = (0.0, 0.0);
    let mut mean = vec![[0.0; 16]; BINS];
    for b in 0..BINS {
        let k = n[b] as f64;
        for c in 0..16 {
            mean[b][c] = sum[b][c] / k;
            let se2 = (sq[b][c] / k - mean[b][c] * mean[b][c]) / k;
            if c < 12 { var_t += se2 } else { var_g += se2 }
        }
    }
    Ok(Profiles { mean, se_torque: (var_t / (12 * BINS) as f64).sqrt(), se_grf: (var_g / (4 * BINS) as f64).sqrt() })
}

/// Rms difference of two profiles over the torque and the GRF channels.
fn difference(a: &Profiles, b: &Profiles) -> (f64, f64) {
    let (mut t, mut g) = (0.0, 0.0);
    for (x, y) in a.mean.iter().zip(&b.mean) {
        for c in 0..16 {
            let d = (x[c] - y[c]).powi(2);
            if c < 12 { t += d } else { g += d }
        }
    }
    ((t / (12 * BINS) as f64).sqrt(), (g / (4 * BINS) as f64).sqrt())
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let samples = match args.first() {
        Some(s) => s.parse::<usize>().map_err(|_| format!("SAMPLES: expected a whole number of samples, got {s:?}"))?,
        None => 600,
    };
    let rough = match args.get(1).map(String::as_str) {
        None | Some("flat") => false,
        Some("rough") => true,
        Some(other) => return Err(format!("terrain: expected flat or rough, got {other:?}")),
    };
    let simulated = |c: &SimConfig| c.duration_s();
    let reference_cfg = config(rough, samples, REFERENCE);
    let reference = generate(&reference_cfg, |_| {}).map_err(|e| e.to_string())?;
    let r = profiles(&reference)?;
    let (et, eg) = (std::f64::consts::SQRT_2 * r.se_torque, std::f64::consts::SQRT_2 * r.se_grf);
    println!("{} ground, {samples} samples; reference dt {} ms, {} sub-steps, {} PGS iterations", if rough { "rough" } else { "flat" }, REFERENCE.0 * 1e3, REFERENCE.1, REFERENCE.2);
    println!("converged ≈ √2·SE of the reference: torque {et:.4} N·m, GRF {eg:.3} N");
    println!("{:>7} {:>9} {:>4} {:>12} {:>14} {:>11}", "dt_ms", "substeps", "pgs", "torque_N·m", "grf_N", "real_time_x");
    for s in SETTINGS {
        let cfg = config(rough, samples, s);
        let t0 = Instant::now();
        let ds = generate(&cfg, |_| {}).map_err(|e| e.to_string())?;
        let speed = simulated(&cfg) / t0.elapsed().as_secs_f64();
        let (dt, dg) = difference(&profiles(&ds)?, &r);
        println!("{:>7.1} {:>9} {:>4} {:>12.4} {:>14.3} {:>11.1}", s.0 * 1e3, s.1, s.2, dt, dg, speed);
    }
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}
