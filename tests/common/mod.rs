//! An out-of-tree spiking reservoir for the tests: `lif`, a population of leaky
//! integrate-and-fire neurons defined here, outside the crate, and registered through
//! `Kinds::add_spec` with its own frontier search space. It proves that the harness, the frontier
//! and the report learn everything they need (spiking, liquid neurons, search space, spike trace)
//! from the model itself.
//!
//! Sample k spans (50k, 50k + 50] ms in 5 substeps of 10 ms. Neuron i integrates
//! v ← leak·v + 0.1·(bias + Σ_c W[i][c]·u_c(k)), spikes when v ≥ 1 at the middle of the substep
//! (t = 50k + 10j + 5 ms) and resets to 0. W[i][c] ~ U[−gain, gain] from the seed. The state at
//! readout r_k = 50(k + 1) ms is the window sum Σ_{r−W < t < r} exp(−(r − t)/τ) over the
//! neuron's spikes, τ = 20 ms, W = 50 ms, i.e. exactly the spikes of sample k.

#![allow(dead_code)]

pub mod inputs;

use std::ops::Range;

use ndarray::{Array2, ArrayView2};
use rand::{RngExt, SeedableRng};
use resbench::data::encoding::Encoding;
use resbench::reservoir::space::{Sampler, SearchSpace};
use resbench::reservoir::{check_inputs, params, Kinds, ModelSpec, Ops, ParamMap, Reservoir, Run, SpikeTrace};

pub const TAU_MS: f64 = 20.0;
pub const WINDOW_MS: f64 = 50.0;
const SUB: usize = 5;
const SUB_MS: f64 = 10.0;
const BIAS: f64 = 0.5;

#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
struct LifParams {
    /// Neurons (≥ 2).
    neurons: usize,
    /// Input weights are drawn from U[−gain, gain] (> 0).
    gain: f64,
    /// Membrane leak per substep, in (0, 1).
    leak: f64,
}

impl Default for LifParams {
    fn default() -> Self {
        LifParams { neurons: 10, gain: 2.0, leak: 0.8 }
    }
}

pub struct Lif {
    w: Vec<Vec<f64>>,
    leak: f64,
    inputs: usize,
}

impl Lif {
    /// Spike times (ms) per neuron over the whole run, and the number of substeps simulated.
    fn simulate(&self, u: ArrayView2<f64>) -> Vec<Vec<f64>> {
        let n = self.w.len();
        let mut v = vec![0.0; n];
        let mut spikes = vec![vec![]; n];
        for (k, row) in u.rows().into_iter().enumerate() {
            for (i, wi) in self.w.iter().enumerate() {
                let drive = BIAS + wi.iter().zip(row.iter()).map(|(w, x)| w * x).sum::<f64>();
                for j in 0..SUB {
                    v[i] = self.leak * v[i] + 0.1 * drive;
                    if v[i] >= 1.0 {
                        spikes[i].push(50.0 * k as f64 + SUB_MS * j as f64 + 5.0);
                        v[i] = 0.0;
                    }
                }
            }
        }
        spikes
    }

    fn n_exc(&self) -> usize {
        self.w.len() - self.w.len() / 4
    }
}

fn readout(k: usize) -> f64 {
    50.0 * (k + 1) as f64
}

impl Reservoir for Lif {
    fn name(&self) -> &str {
        "lif"
    }
    fn input_dim(&self) -> usize {
        self.inputs
    }
    fn state_dim(&self) -> usize {
        self.w.len()
    }
    fn neurons(&self) -> usize {
        self.w.len()
    }
    fn fixed_params(&self) -> usize {
        self.w.len() * self.inputs
    }
    fn encoding(&self) -> Encoding {
        Encoding::UNIT
    }
    fn spiking(&self) -> bool {
        true
    }
    fn run(&self, u: ArrayView2<f64>) -> resbench::Result<Run> {
        check_inputs(self, u)?;
        let spikes = self.simulate(u);
        let mut states = Array2::<f64>::zeros((u.nrows(), self.w.len()));
        for (i, s) in spikes.iter().enumerate() {
            for &t in s {
                let k = (t / 50.0).floor() as usize;
                states[[k, i]] += (-(readout(k) - t) / TAU_MS).exp();
            }
        }
        let events: usize = spikes.iter().map(Vec::len).sum();
        let ops = Ops { synaptic_events: events as u64, neuron_updates: (self.w.len() * SUB * u.nrows()) as u64, multiply_adds: 0 };
        Ok(Run { states, ops })
    }
    fn record_spikes(&self, u: ArrayView2<f64>, keep: Range<usize>) -> resbench::Result<Option<SpikeTrace>> {
        check_inputs(self, u)?;
        let lo = if keep.start == 0 { 0.0 } else { readout(keep.start - 1) };
        let hi = readout(keep.end - 1);
        let spikes = self.simulate(u).into_iter().map(|s| s.into_iter().filter(|&t| t > lo - WINDOW_MS && t <= hi).collect()).collect();
        Ok(Some(SpikeTrace::new(spikes, self.n_exc(), keep.map(readout).collect(), TAU_MS, WINDOW_MS)))
    }
}

fn build(p: &ParamMap, inputs: usize, seed: u64) -> resbench::Result<Box<dyn Reservoir>> {
    let lp: LifParams = params::from_map("lif", p)?;
    resbench::validate::count("neurons", lp.neurons, 2, 10_000)?;
    resbench::validate::positive("gain", lp.gain)?;
    resbench::validate::in_range("leak", lp.leak, 1e-6, 0.999_999)?;
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let w = (0..lp.neurons).map(|_| (0..inputs).map(|_| lp.gain * r.random_range(-1.0..1.0)).collect()).collect();
    Ok(Box::new(Lif { w, leak: lp.leak, inputs }))
}

fn sample(budget: usize, s: &mut Sampler) {
    s.int("neurons", budget);
    let g = s.log_u(0.5, 5.0);
    s.float("gain", g);
    let l = s.u(0.5, 0.95);
    s.float("leak", l);
}

/// The spec of `lif`, as code outside the crate writes it.
pub const LIF: ModelSpec = ModelSpec {
    name: "lif",
    about: "out-of-tree test model: leaky integrate-and-fire population",
    build,
    search: Some(SearchSpace { budget: "LIF: neurons = budget", size: None, sample }),
};

/// The registry plus `lif`.
pub fn kinds() -> Kinds {
    let mut k = Kinds::registry();
    k.add_spec(LIF).expect("`lif` is not a registered name");
    k
}
