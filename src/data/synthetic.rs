//! A synthetic dataset with known structure, for tests and the committed fixture
//! (`tests/fixtures/synthetic.csv`, made by `resbench synthetic --samples 600 --seed 1`).
//!
//! Torques: smooth quasi-periodic signals, channel c of leg l
//!
//! ```text
//! τ_c(t) = A_c · (1 + 0.3 sin 2π f_m t) · sin(2π f t + φ_l + ψ_c) + 0.3 A_c sin(4π f t + χ_c)
//! ```
//!
//! with f = 1.3 Hz (a trot), f_m = 0.07 Hz, the diagonal legs in phase and the pairs 180° apart.
//! GRF of leg l, a nonlinear map with memory (two samples back):
//!
//! ```text
//! g_l(t) = 12 · softplus( Σ_j w_lj τ_j(t) + 0.6 Σ_j w_lj τ_j(t − 2) − 0.5 )     (N, ≥ 0)
//! ```
//!
//! where w_lj is 1 for the leg's own knee, 0.5 for its hip2 and 0 otherwise. Amplitudes A_c and
//! phases ψ_c, χ_c are drawn from the seed.

use ndarray::{Array1, Array2};
use rand::RngExt;

use super::channels::{N_JOINTS, N_LEGS, N_TORQUES};
use super::Dataset;
use crate::seed::{rng, Purpose};

/// Sample period of the synthetic data (s).
pub const DT: f64 = 0.05;

/// Build `n` samples from `seed`.
pub fn synthetic_dataset(n: usize, seed: u64) -> Dataset {
    let mut r = rng(seed, Purpose::Sim);
    let amp: Vec<f64> = (0..N_TORQUES).map(|_| r.random_range(0.3..1.5)).collect();
    let psi: Vec<f64> = (0..N_TORQUES).map(|_| r.random_range(-0.5..0.5)).collect();
    let chi: Vec<f64> = (0..N_TORQUES).map(|_| r.random_range(0.0..std::f64::consts::TAU)).collect();
    // FR, HR, FL, HL: FR with HL, FL with HR (trot).
    let leg_phase = [0.0, std::f64::consts::PI, std::f64::consts::PI, 0.0];
    let (f, fm) = (1.3, 0.07);
    let tau = |t: f64, c: usize| {
        let w = std::f64::consts::TAU;
        let l = c / N_JOINTS;
        amp[c] * (1.0 + 0.3 * (w * fm * t).sin()) * (w * f * t + leg_phase[l] + psi[c]).sin()
            + 0.3 * amp[c] * (2.0 * w * f * t + chi[c]).sin()
    };
    let t_s = Array1::from_shape_fn(n, |i| i as f64 * DT);
    let torques = Array2::from_shape_fn((n, N_TORQUES), |(i, c)| tau(t_s[i], c));
    let softplus = |x: f64| if x > 30.0 { x } else { x.exp().ln_1p() };
    let grf = Array2::from_shape_fn((n, N_LEGS), |(i, l)| {
        let drive = |k: usize| {
            let t = k as f64 * DT;
            let (h2, kn) = (N_JOINTS * l + 1, N_JOINTS * l + 2);
            0.5 * tau(t, h2) + tau(t, kn)
        };
        let past = if i >= 2 { drive(i - 2) } else { drive(0) };
        12.0 * softplus(drive(i) + 0.6 * past - 0.5)
    });
    let mut ds = Dataset::new("synthetic", t_s, torques, grf);
    ds.sidecar = Some(serde_json::json!({
        "generator": "resbench synthetic",
        "version": env!("CARGO_PKG_VERSION"),
        "samples": n,
        "seed": seed,
        "sample_period_s": DT,
        "description": "smooth trot-like torques; GRF = 12·softplus(own knee + 0.5·own hip2, plus 0.6× the same 2 samples back, − 0.5)",
    }));
    ds
}
