//! Reservoir diagnostics: task-independent measures of what a reservoir keeps of its input,
//! computed from [`Reservoir::run`] alone, so every registered or user-added model gets them.
//!
//! * [`memory`]: linear memory capacity MC = Σ_{k=0}^{50} MC_k (Jaeger 2001), each MC_k the
//!   finite-sample-adjusted R² of the best linear reconstruction of u(t − k) from x(t);
//! * [`rank`]: kernel quality KQ and generalisation rank GR (Legenstein & Maass 2007);
//! * for models with synapses, [`Reservoir::input_shares`]: the share of each liquid neuron's
//!   delivered synaptic input from the recurrent excitatory and inhibitory neurons, the
//!   encoders and the noise ([`crate::reservoir::input_shares`]).
//!
//! **Input.** The probe is a scalar u(t) ~ U[−1, 1], i.i.d. per sample. The models take 12
//! torque channels; u(t) drives **all 12 channels at once**, each encoded as the model encodes
//! a torque at u·max|τ| (`centre + half_range · u`: [−1, 1] for the rate models, [0, 50] pA
//! for the spiking ones). All channels rather than one because (i) the input weights are drawn
//! per channel, so a single channel would measure the one encoder (or input column) that channel
//! happens to have — a sparse input (ESN `input_connectivity` 0.1, LSM out-degree) can leave one
//! channel nearly unconnected — whereas the sum over 12 channels is the whole input pathway;
//! (ii) in the GRF task every torque carries the gait, so the reservoir is always driven on all
//! channels at this amplitude. MC counts scalar memory: identical channels add no capacity (the
//! identity's 12 columns are one regressor, rank 1, MC = 1 at lag 0).
//!
//! **Seeds.** The model is built from its own seed; the probe streams come from
//! `seed::rng(seed, Diagnostics)`: same model, options and seed → identical numbers.

pub mod ladder;
pub mod memory;
pub mod rank;
pub mod suite;

mod cache;

use ndarray::Array2;
use rand::RngExt;

use crate::error::{Error, Result};
use crate::reservoir::{InputShares, Reservoir};
use crate::seed::{self, Purpose};

pub use memory::{memory_capacity, MemoryCapacity, MAX_LAG};
pub use rank::{ranks, Ranks, GR_NOISE};

/// What to measure and with how many samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// T, samples after the washout for the memory capacity. Default 4000.
    pub samples: usize,
    /// K, the largest lag. Default 50.
    pub max_lag: usize,
    /// Noise amplitude a of the generalisation streams. Default 0.1.
    pub gr_noise: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options { samples: 4000, max_lag: MAX_LAG, gr_noise: GR_NOISE }
    }
}

impl Options {
    /// Range checks; errors name the option.
    pub fn validate(&self) -> Result<()> {
        crate::validate::count("samples", self.samples, 100, 10_000_000)?;
        crate::validate::count("max_lag", self.max_lag, 0, 10_000)?;
        crate::validate::in_range("gr_noise", self.gr_noise, 0.0, 1.0)
    }
}

/// Every diagnostic of one model.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnosis {
    /// Memory capacity.
    pub memory: MemoryCapacity,
    /// Kernel quality and generalisation rank.
    pub ranks: Ranks,
    /// Input shares (models with synapses), over the memory-capacity run.
    pub shares: Option<InputShares>,
}

/// The encoded inputs (n × input_dim) for the scalar probe `u`: every channel gets u, encoded
/// as `model.encoding()` encodes a torque at u times its training maximum.
pub fn encode(model: &dyn Reservoir, u: &[f64]) -> Array2<f64> {
    let crate::data::encoding::Encoding::Symmetric { centre, half_range } = model.encoding();
    Array2::from_shape_fn((u.len(), model.input_dim()), |(t, _)| centre + half_range * u[t])
}

/// i.i.d. U[−1, 1] samples.
pub fn uniform(n: usize, rng: &mut impl rand::Rng) -> Vec<f64> {
    (0..n).map(|_| rng.random_range(-1.0..1.0)).collect()
}

/// All diagnostics of `model` (probe seed `seed`).
pub fn diagnose(model: &dyn Reservoir, opts: &Options, seed: u64) -> Result<Diagnosis> {
    opts.validate()?;
    if model.input_dim() == 0 || model.state_dim() == 0 {
        return Err(Error::param("model", model.name(), "a model with inputs and states"));
    }
    let mut rng = seed::rng(seed, Purpose::Diagnostics);
    let washout = model.washout().max(opts.max_lag);
    let u = uniform(washout + opts.samples, &mut rng);
    let inputs = encode(model, &u);
    let run = model.run(inputs.view())?;
    let memory = memory_capacity(run.states.view(), &u, washout, opts.max_lag)?;
    let streams = model.state_dim().min(rank::MAX_STREAMS - 1) + 1;
    let ranks = ranks(model, streams, washout, opts.gr_noise, &mut rng)?;
    let shares = model.input_shares(inputs.view())?;
    Ok(Diagnosis { memory, ranks, shares })
}
