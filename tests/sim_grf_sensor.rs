//! The foot force sensor's bandwidth on the simulated robot at rest (docs/robot.md §3, "The
//! foot force sensor's bandwidth"): the solver's step-to-step flicker of the contact force is
//! filtered out of the sensor's output, the instant samples are unbiased, and the cycle mean of
//! the output differs from the raw force's by the filter's closed-form boundary term.
//! Run with `cargo test --release --test sim_grf_sensor`.

use resbench::data::Dataset;
use resbench::sim::sensors::GrfSensor;
use resbench::sim::{generate_with_diagnostics, Sampling, SamplingSpec, SimConfig, Terrain};

/// Samples recorded standing (4 s at 50 ms, after the 3 s warm-up).
const SAMPLES: usize = 80;

/// The robot standing on flat ground (the gait never starts), sensor cutoff `cutoff_hz`, GRF
/// sampled `grf` every `per_step` physics steps (1 = every step). Returns the run and m·g.
fn standing(cutoff_hz: Option<f64>, per_step: bool, grf: Sampling) -> (SimConfig, Dataset, f64) {
    let mut cfg = SimConfig::new(Terrain::Flat, SAMPLES, 1);
    cfg.params.target_speed_m_s = 0.0;
    cfg.params.swing_height_m = 0.0;
    if let Some(f) = cutoff_hz {
        cfg.params.grf_sensor_cutoff_hz = f;
    }
    if per_step {
        cfg.samples = SAMPLES * cfg.params.steps_per_sample();
        cfg.params.sample_period_s = cfg.params.dt_s;
    }
    cfg.sampling = SamplingSpec { torque: Sampling::Mean, grf };
    let (ds, d) = generate_with_diagnostics(&cfg, |_| {}).unwrap();
    (cfg, ds, d.mass_kg * d.gravity)
}

fn column(ds: &Dataset, l: usize) -> Vec<f64> {
    ds.grf.column(l).to_vec()
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Standard deviation of the step-to-step differences.
fn flicker(v: &[f64]) -> f64 {
    let d: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
    let m = mean(&d);
    (d.iter().map(|x| (x - m).powi(2)).sum::<f64>() / d.len() as f64).sqrt()
}

#[test]
fn at_rest_the_sensor_removes_the_flicker_and_keeps_the_window_mean() {
    let (_, raw_steps, weight) = standing(Some(0.0), true, Sampling::Instant);
    let (_, sensor_steps, _) = standing(None, true, Sampling::Instant);
    let (cfg, instant, _) = standing(None, false, Sampling::Instant);
    let (_, sensor_mean, _) = standing(None, false, Sampling::Mean);
    let (_, raw_mean, _) = standing(Some(0.0), false, Sampling::Mean);
    let alpha = GrfSensor::alpha(cfg.params.grf_sensor_cutoff_hz, cfg.params.dt_s);
    let spp = cfg.params.steps_per_sample();

    // 1. Flicker. The raw per-step force of a standing foot flickers (the premise: one foot's
    //    step-to-step differences exceed 20 % of its load). The first-order filter divides the
    //    step-to-step difference of uncorrelated per-step errors by √(2−α)/α (15× at 15 Hz,
    //    1 ms); the bound allows 1.5× that ratio, and the output's flicker stays below 5 % of
    //    each foot's load.
    let raw: Vec<f64> = (0..4).map(|l| flicker(&column(&raw_steps, l))).collect();
    let filtered: Vec<f64> = (0..4).map(|l| flicker(&column(&sensor_steps, l))).collect();
    let load: Vec<f64> = (0..4).map(|l| mean(&column(&raw_steps, l))).collect();
    let worst = |v: &[f64]| v.iter().cloned().fold(0.0, f64::max);
    assert!((0..4).any(|l| raw[l] > 0.2 * load[l]), "premise: the raw force flickers, σ(ΔF) {raw:?} N for loads {load:?} N");
    let ratio = alpha / (2.0 - alpha).sqrt();
    assert!(worst(&filtered) < 1.5 * ratio * worst(&raw), "σ(ΔF) raw {raw:?} → sensor {filtered:?} N (white-noise ratio {ratio})");
    for l in 0..4 {
        assert!(filtered[l] < 0.05 * load[l], "foot {l}: sensor σ(ΔF) {} N for a load of {} N", filtered[l], load[l]);
    }

    // 2. The instant samples (the sensor's output at each sample time) are unbiased: the sensor's
    //    DC gain is 1, so their mean differs from the mean of the raw force's window means by the
    //    sampling error of 80 samples only, within 3·s/√80 (s: the rms sample-to-window-mean
    //    difference). And every sample's four-foot sum is within 5 % of m·g, which the raw
    //    force's single steps are not (premise).
    for l in 0..4 {
        let (a, b) = (column(&instant, l), column(&raw_mean, l));
        let s = (a.iter().zip(&b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / SAMPLES as f64).sqrt();
        let bias = mean(&a) - mean(&b);
        assert!(bias.abs() < 3.0 * s / (SAMPLES as f64).sqrt(), "foot {l}: instant mean − window mean = {bias} N (s = {s} N)");
    }
    let sum = |ds: &Dataset, k: usize| ds.grf.row(k).sum();
    for k in 0..SAMPLES {
        assert!((sum(&instant, k) / weight - 1.0).abs() < 0.05, "sample {k}: instant ΣF {} N vs m·g {weight} N", sum(&instant, k));
    }
    let raw_sums: Vec<f64> = (0..raw_steps.len()).map(|k| sum(&raw_steps, k)).collect();
    assert!(raw_sums.iter().any(|s| (s / weight - 1.0).abs() > 0.05), "premise: single raw steps do not balance m·g");

    // 3. `mean` averages the sensor's output over the cycle: per window, Σy/N = ΣF/N − (1−α)/α ·
    //    (y_N − y_0)/N with y_0, y_N the outputs at the window's ends (the instant samples).
    //    All the forces are positive at rest, so no clipping is involved.
    assert!(raw_steps.grf.iter().all(|v| *v > 0.0), "every foot is loaded");
    for k in 1..SAMPLES {
        for l in 0..4 {
            let predicted = raw_mean.grf[[k, l]] - (1.0 - alpha) / alpha * (instant.grf[[k, l]] - instant.grf[[k - 1, l]]) / spp as f64;
            assert!((sensor_mean.grf[[k, l]] - predicted).abs() < 1e-9, "sample {k} foot {l}: mean {} vs closed form {predicted}", sensor_mean.grf[[k, l]]);
            // the per-step output at the sample time is the instant sample
            assert_eq!(sensor_steps.grf[[(k + 1) * spp - 1, l]], instant.grf[[k, l]]);
        }
    }
}
