//! Measures the step-to-step flicker of the per-step foot contact force and what the foot
//! force sensor's low-pass makes of it (docs/robot.md §3, "The foot force sensor's bandwidth").
//!
//! The generator is run with a 1 ms sample period (one sample per physics step) and `instant`
//! GRF sampling, so each sample is the sensor's output after one step; cutoff 0 is the raw
//! contact force. Standing still (flat ground, the gait never starts) and trotting (flat,
//! default gait), for the sensor cutoffs given on the command line (default 0 150 50 15 Hz):
//!
//! - σ(ΔF): standard deviation of the step-to-step difference F_n − F_{n−1}, per foot, N;
//! - |F − F̄₅₀|: largest deviation of a single step from its 50 ms window's mean of the raw force;
//! - ΣF range: smallest and largest four-foot sum of single steps;
//! - spectrum (trotting, foot FR): share of the signal's power above 100 Hz, and the mean
//!   amplitude of the DFT bins within 10 Hz of the 500 Hz Nyquist frequency.
//!
//! `cargo run --release --example grf_flicker [cutoff_hz …]`

use resbench::sim::{generate, Sampling, SamplingSpec, SimConfig, Terrain};

const WINDOW: usize = 50;

fn per_step(stand: bool, cutoff_hz: f64, steps: usize) -> Vec<[f64; 4]> {
    let mut cfg = SimConfig::new(Terrain::Flat, steps, 1);
    if stand {
        cfg.params.target_speed_m_s = 0.0;
        cfg.params.swing_height_m = 0.0;
    }
    cfg.params.sample_period_s = cfg.params.dt_s;
    cfg.params.grf_sensor_cutoff_hz = cutoff_hz;
    cfg.sampling = SamplingSpec { torque: Sampling::Mean, grf: Sampling::Instant };
    let ds = generate(&cfg, |_| {}).unwrap_or_else(|e| fail(&e.to_string()));
    (0..ds.len()).map(|i| core::array::from_fn(|l| ds.grf[[i, l]])).collect()
}

fn std(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}

/// Step-to-step difference std per foot, and the ΣF range.
fn flicker(f: &[[f64; 4]]) -> ([f64; 4], [f64; 2]) {
    let d = core::array::from_fn(|l| std(&f.windows(2).map(|w| w[1][l] - w[0][l]).collect::<Vec<_>>()));
    let sums: Vec<f64> = f.iter().map(|r| r.iter().sum()).collect();
    (d, [sums.iter().cloned().fold(f64::MAX, f64::min), sums.iter().cloned().fold(f64::MIN, f64::max)])
}

/// Largest |F_n − (window mean of the raw force)| over whole 50-step windows, all feet.
fn from_window_mean(f: &[[f64; 4]], raw: &[[f64; 4]]) -> f64 {
    let mut worst = 0.0f64;
    for (w, r) in f.chunks_exact(WINDOW).zip(raw.chunks_exact(WINDOW)) {
        for l in 0..4 {
            let m = r.iter().map(|x| x[l]).sum::<f64>() / WINDOW as f64;
            worst = w.iter().fold(worst, |a, x| a.max((x[l] - m).abs()));
        }
    }
    worst
}

/// Share of the (mean-removed) power above `f_hz` and the mean DFT amplitude within 10 Hz of
/// 500 Hz, of the signal sampled every 1 ms.
fn spectrum(x: &[f64], f_hz: f64) -> (f64, f64) {
    let n = x.len();
    let m = x.iter().sum::<f64>() / n as f64;
    let (mut high, mut total, mut nyq, mut nyq_bins) = (0.0, 0.0, 0.0, 0usize);
    for k in 1..=n / 2 {
        let w = std::f64::consts::TAU * k as f64 / n as f64;
        let (mut re, mut im) = (0.0, 0.0);
        for (i, v) in x.iter().enumerate() {
            let a = w * i as f64;
            re += (v - m) * a.cos();
            im -= (v - m) * a.sin();
        }
        let p = re * re + im * im;
        let f = k as f64 * 1000.0 / n as f64;
        total += p;
        if f > f_hz {
            high += p;
        }
        if f >= 490.0 {
            nyq += 2.0 * p.sqrt() / n as f64;
            nyq_bins += 1;
        }
    }
    (high / total, nyq / nyq_bins.max(1) as f64)
}

fn main() {
    let mut cutoffs = vec![];
    for s in std::env::args().skip(1) {
        let mut cfg = SimConfig::new(Terrain::Flat, 1, 1);
        match s.parse::<f64>() {
            Ok(fc) => cfg.params.grf_sensor_cutoff_hz = fc,
            Err(_) => fail(&format!("cutoff_hz: expected a frequency in Hz, got {s:?}")),
        }
        // the same check the generator makes, before minutes of simulation
        if let Err(e) = cfg.validate() {
            fail(&e.to_string());
        }
        cutoffs.push(cfg.params.grf_sensor_cutoff_hz);
    }
    if cutoffs.is_empty() {
        cutoffs = vec![0.0, 150.0, 50.0, 15.0];
    }
    let (stand_steps, walk_steps) = (2000, 8000);
    let raw_stand = per_step(true, 0.0, stand_steps);
    let raw_walk = per_step(false, 0.0, walk_steps);
    println!("standing 2 s and trotting 8 s on flat ground after the 3 s warm-up, 1 ms steps");
    let mean: Vec<f64> = (0..4).map(|l| raw_stand.iter().map(|r| r[l]).sum::<f64>() / stand_steps as f64).collect();
    println!("standing mean force per foot (raw) FR HR FL HL: {:.2} {:.2} {:.2} {:.2} N", mean[0], mean[1], mean[2], mean[3]);
    println!("cutoff_hz | stand σ(ΔF) FR HR FL HL [N] | stand max |F−F̄50| [N] | stand ΣF range [N] | walk σ(ΔF) FR [N] | walk max |F−F̄50| [N] | walk power >100 Hz | walk |X| near 500 Hz [N]");
    for &fc in &cutoffs {
        let (s, w) = if fc == 0.0 { (raw_stand.clone(), raw_walk.clone()) } else { (per_step(true, fc, stand_steps), per_step(false, fc, walk_steps)) };
        let (ds, range) = flicker(&s);
        let (dw, _) = flicker(&w);
        let fr: Vec<f64> = w.iter().map(|r| r[0]).collect();
        let (high, nyq) = spectrum(&fr, 100.0);
        println!(
            "{fc:>9} | {:.3} {:.3} {:.3} {:.3} | {:.3} | {:.2}–{:.2} | {:.3} | {:.3} | {:.4} | {:.4}",
            ds[0],
            ds[1],
            ds[2],
            ds[3],
            from_window_mean(&s, &raw_stand),
            range[0],
            range[1],
            dw[0],
            from_window_mean(&w, &raw_walk),
            high,
            nyq
        );
    }
}

fn fail(msg: &str) -> ! {
    eprintln!("error: {msg}");
    std::process::exit(2)
}
