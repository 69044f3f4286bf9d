//! Reservoir diagnostics against systems whose answers are known in closed form: a delay line
//! of k taps remembers exactly k lags, NVAR its k strided taps, the identity only lag 0, a linear ESN near the edge of
//! stability approaches the bound MC ≤ N (Jaeger 2001), states unrelated to the input have no
//! memory once the finite-sample bias is corrected; the LSM's input shares account for every
//! event its step loop delivers.

use ndarray::Array2;
use rand::{RngExt, SeedableRng};
use resbench::diagnostics::{self, memory_capacity, Options};
use resbench::reservoir::lsm::{Lsm, LsmParams};
use resbench::reservoir::{build, params::parse_sets, Reservoir};

fn model(kind: &str, sets: &[&str]) -> Box<dyn Reservoir> {
    build(kind, &parse_sets(sets).unwrap(), 1).unwrap()
}

#[test]
fn delay_line_of_k_taps_has_memory_capacity_k() {
    for taps in [1usize, 4, 10] {
        let lags = format!("lags={}", taps - 1);
        let d = diagnostics::diagnose(model("tdl", &[&lags]).as_ref(), &Options::default(), 3).unwrap();
        let mc = &d.memory;
        assert_eq!(mc.rank, taps, "12 identical channels × {taps} taps are {taps} regressors");
        for (k, v) in mc.per_lag.iter().enumerate() {
            if k < taps {
                assert!(*v > 1.0 - 1e-9, "tap {k} of {taps}: MC_k {v}");
            } else {
                assert!(v.abs() < 0.01, "lag {k} beyond {taps} taps: MC_k {v}");
            }
        }
        // 51 − taps null lags, each adjusted R² with sd ≈ √(2·taps)/T: the sum is within 0.05.
        assert!((mc.total - taps as f64).abs() < 0.05, "{taps} taps: MC {}", mc.total);
    }
}

/// NVAR's linear part is a delay line with strides: with delay k and strides s it remembers
/// exactly the lags 0, s, …, (k−1)s; its quadratic monomials are even functions of the
/// symmetric probe, uncorrelated with every u(t − j), so they add no linear memory. Its
/// 12 identical channels make the state matrix highly rank-deficient (a regression test for the
/// kernel-quality SVD, which has to treat the rounding noise left from equal columns as zero).
#[test]
fn nvar_remembers_its_strided_taps() {
    for (delay, strides) in [(2usize, 1usize), (2, 3)] {
        let sets = [format!("delay={delay}"), format!("strides={strides}")];
        let d = diagnostics::diagnose(model("nvar", &[&sets[0], &sets[1]]).as_ref(), &Options::default(), 3).unwrap();
        let taps: Vec<usize> = (0..delay).map(|j| j * strides).collect();
        for (k, v) in d.memory.per_lag.iter().enumerate() {
            if taps.contains(&k) {
                assert!(*v > 1.0 - 1e-6, "delay {delay} strides {strides}: tap {k}: MC_k {v}");
            } else {
                assert!(v.abs() < 0.02, "delay {delay} strides {strides}: lag {k}: MC_k {v}");
            }
        }
        assert!(d.ranks.kernel_quality >= delay, "{:?}", d.ranks);
    }
}

#[test]
fn identity_remembers_lag_zero_only() {
    let d = diagnostics::diagnose(model("identity", &[]).as_ref(), &Options::default(), 5).unwrap();
    assert!(d.memory.per_lag[0] > 1.0 - 1e-9);
    assert!(d.memory.per_lag[1..].iter().all(|v| v.abs() < 0.01), "{:?}", &d.memory.per_lag[1..6]);
    assert!((d.memory.total - 1.0).abs() < 0.05, "MC {}", d.memory.total);
    assert_eq!((d.ranks.kernel_quality, d.ranks.generalisation_rank), (1, 1));
    assert!(d.shares.is_none());
}

#[test]
fn linear_esn_near_unit_spectral_radius_approaches_n() {
    // tanh is linear to 1e-8 at these amplitudes (input scaling 1e-4, no bias).
    let n = 100;
    let esn = model("esn", &["units=100", "sr=0.99", "input_scaling=1e-4", "bias=0", "washout=0", "rc_connectivity=1", "input_connectivity=1"]);
    let opts = Options { samples: 20_000, max_lag: 400, ..Options::default() };
    let d = diagnostics::diagnose(esn.as_ref(), &opts, 7).unwrap();
    assert!(d.memory.total <= n as f64 + 0.5, "MC {} above the bound N = {n}", d.memory.total);
    // The bound is reached only in exact arithmetic: the directions that carry the distant lags
    // have singular values many orders below the largest (an ill-conditioned Krylov basis), so
    // a finite-sample f64 estimate falls short (measured 63.9 here, rank 100); it must still
    // hold most of N, and never exceed it.
    assert_eq!(d.memory.rank, n);
    assert!(d.memory.total > 0.6 * n as f64, "MC {} far below N = {n}", d.memory.total);
    // The default, nonlinear ESN (input scaling 1) forgets much faster.
    let tanh = diagnostics::diagnose(model("esn", &["units=100"]).as_ref(), &Options::default(), 7).unwrap();
    assert!(tanh.memory.total < 0.5 * d.memory.total, "tanh MC {} vs linear {}", tanh.memory.total, d.memory.total);
}

#[test]
fn finite_sample_correction_removes_the_bias_of_unrelated_states() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let (t, p, k) = (4000usize, 100usize, 50usize);
    let n = t + k;
    let u: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
    let x = Array2::from_shape_fn((n, p), |_| rng.random_range(-1.0..1.0));
    let mc = memory_capacity(x.view(), &u, k, k).unwrap();
    // Uncorrected, E[Σ R²] = 51 · p / (T − 1) ≈ 1.28; corrected, E = 0 with sd ≈ √51 · √(2p)/T.
    assert!(mc.total.abs() < 0.1, "MC of unrelated states {}", mc.total);
    let raw: f64 = mc.per_lag.iter().map(|a| 1.0 - (1.0 - a) * (t as f64 - p as f64 - 1.0) / (t as f64 - 1.0)).sum();
    assert!((raw - 51.0 * p as f64 / (t as f64 - 1.0)).abs() < 0.15, "raw Σ R² {raw}");
}

#[test]
fn bad_memory_capacity_inputs_are_named() {
    let x = Array2::<f64>::zeros((100, 3));
    let e = memory_capacity(x.view(), &[0.0; 99], 10, 10).unwrap_err().to_string();
    assert!(e.contains("input"), "{e}");
    let e = memory_capacity(x.view(), &[0.0; 100], 5, 10).unwrap_err().to_string();
    assert!(e.contains("washout"), "{e}");
    let e = diagnostics::diagnose(model("identity", &[]).as_ref(), &Options { samples: 3, ..Options::default() }, 1).unwrap_err().to_string();
    assert!(e.contains("samples"), "{e}");
}

#[test]
fn lsm_input_shares_account_for_every_delivered_event() {
    let lsm = Lsm::new(LsmParams::default(), 2).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let u: Vec<f64> = (0..300).map(|_| rng.random_range(-1.0..1.0)).collect();
    let inputs = diagnostics::encode(&lsm, &u);
    let (sh, counted, stats) = lsm.input_shares_with_count(inputs.view()).unwrap();
    assert_eq!(counted, stats, "recomputed deliveries vs the step loop's count");
    assert_eq!(sh.neurons.len(), 18);
    for row in sh.shares() {
        let s: f64 = row.iter().sum();
        assert!((s - 1.0).abs() < 1e-12 || s == 0.0, "{row:?}");
    }
    // Noise: every liquid neuron gets an independent Poisson train; the delivered count over the
    // run is Poisson with mean n · rate · duration (within 5 sd).
    let p = LsmParams::default();
    let duration_s = (p.t0_ms + p.stim_interval_ms * 300.0) * 1e-3;
    let noise: u64 = sh.events.iter().map(|r| r[3]).sum();
    let mean = 18.0 * p.noise_rate_hz * duration_s;
    assert!((noise as f64 - mean).abs() < 5.0 * mean.sqrt() + 18.0, "noise events {noise}, expected ≈ {mean}");
    // Without noise the noise share is exactly zero.
    let quiet = Lsm::new(LsmParams { noise_rate_hz: 0.0, ..LsmParams::default() }, 2).unwrap();
    let (sh0, c0, s0) = quiet.input_shares_with_count(inputs.view()).unwrap();
    assert_eq!(c0, s0);
    assert!(sh0.amount_mv.iter().all(|r| r[3] == 0.0));
}
