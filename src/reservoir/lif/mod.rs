//! `maass` (module `lif`): the liquid of Maass, Natschläger & Markram, "Real-time computing without stable
//! states" (Neural Computation 14(11), 2002): leaky integrate-and-fire neurons with exponential
//! PSCs on a 15 × 3 × 3 grid, distance-dependent connectivity and Markram–Tsodyks dynamic
//! synapses, simulated with NEST 3.10's `iaf_psc_exp` + `tsodyks_synapse` semantics
//! (docs/models.md §6, docs/nest-semantics.md §3).
//!
//! * **Neurons** ([`crate::snn::iaf_psc_exp`], on the one engine [`crate::snn::engine`]): exact integration, τ_m 30 ms, R 1 MΩ (C_m 30 nF), θ 15 mV, reset
//!   13.5 mV, refractory 3 ms (E) / 2 ms (I), background I_b 13.5 nA, V_m(0) ~ U[13.5, 15) mV.
//! * **Column** ([`build`]): P(a → b) = C·exp(−(D(a,b)/λ)²), λ = 2, C = 0.3 EE, 0.2 EI,
//!   0.4 IE, 0.1 II; A = 30, 60, −19, −19 nA; U, D, F per class; delays 1.5 ms EE, 0.8 ms else.
//! * **Input**: the 12 encoded torques (the spiking models' [0, 50] pA encoding) as step
//!   currents: sample k holds generator c at X[k, c] from o_k = t0 + k·interval to o_{k+1};
//!   channel c reaches a random subset of neurons (probability `input_prob`) with weight
//!   `input_w_exc`/`input_w_inh` and delay `input_delay_ms`. With `input = "poisson"` channel c
//!   is instead a spike train on the 0.1 ms grid whose rate follows X[k, c] ([`spikes`]), into
//!   the same subset through static synapses of `poisson_a_exc`/`poisson_a_inh` nA.
//! * **State**: per neuron, at the readout r_k = o_{k+1} + `readout_delay_ms` (stamp), the
//!   filtered spike train Σ_{r−W < s < r} exp(−(r − s)/τ), τ = 30 ms (the paper's readout),
//!   or, with `state = "vm"`, V_m (mV) at r_k. Every neuron is read (135 features; the
//!   excitatory neurons first, then the inhibitory, each in index order).
//! * **Counts**: `neurons()` = N; `fixed_params()` = 8 per synapse (w, delay, U, τ_psc, τ_fac,
//!   τ_rec, u0, x0) + 2 per input connection + 2 per neuron (V_m(0), refractory);
//!   `Ops.synaptic_events` = synapse deliveries, `Ops.neuron_updates` = N × steps.
//! * **Seeds**: network and V_m(0) from `seed::rng(seed, Weights)`; the Poisson input's spike
//!   steps from `seed::rng(seed, Noise)`; a run is a deterministic function of inputs and seed. The step loop allocates nothing.
//! * **Streaming** (file `stream.rs`): the engine advanced from one readout to the next.

pub mod build;
mod fork;
pub mod params;
pub mod search;
mod shares;
pub mod spikes;
mod stream;

use std::ops::Range;

use ndarray::{Array2, ArrayView2};

pub use params::{LifInput, LifNeuron, LifParams, LifState};

use super::{check_inputs, params as pmap, ModelSpec, Ops, ParamMap, Reservoir, Run, SpikeTrace, Stepper};
use crate::data::channels::N_TORQUES;
use crate::data::encoding::Encoding;
use crate::error::{Error, Result};
use crate::seed::{self, Purpose};
use crate::snn::current_input::CurrentInput;
use crate::snn::liquid_state::LiquidState;
use crate::snn::sim::{Observer, SpikeRecorder};
use crate::snn::step_current::StepCurrent;
use crate::simd::Simd;
use crate::snn::engine::Engine;
use crate::snn::model::Model;
use crate::snn::network::Network;
use crate::snn::time::{last_slice_start, ms_to_steps, stamp_ms};
use build::LifNet;
use spikes::SpikeInput;

/// The built liquid (immutable).
#[derive(Debug, Clone)]
pub struct Lif {
    params: LifParams,
    net: LifNet,
    seed: u64,
    /// State column j reads neuron readout[j]: the excitatory neurons, then the inhibitory.
    readout: Vec<usize>,
    /// The compiled level of the neuron pass (same bits on every level).
    simd: Simd,
}

/// V_m at every readout (the `vm` state), as an observer.
#[derive(Debug, Clone)]
pub struct VmSampler {
    cols: Vec<usize>,
    first: u64,
    interval: u64,
    n: usize,
    next_k: usize,
    store: bool,
    /// Stored rows (batch), n × neurons.
    pub rows: Vec<f64>,
    /// The latest row.
    pub latest: Vec<f64>,
}

impl VmSampler {
    /// Readouts of the neurons `cols` (one column each) at stamps first + k·interval, k < n
    /// (usize::MAX and `store = false`: streaming).
    pub fn new(cols: &[usize], first: u64, interval: u64, n: usize, store: bool) -> Self {
        let c = cols.len();
        let rows = if store { vec![0.0; n * c] } else { Vec::new() };
        VmSampler { cols: cols.to_vec(), first, interval, n, next_k: 0, store, rows, latest: vec![0.0; c] }
    }
    /// Rows emitted so far.
    pub fn emitted(&self) -> usize {
        self.next_k
    }
}

impl Observer for VmSampler {
    const WANTS_STEP: bool = true;
    #[inline(always)]
    fn step_end(&mut self, m: u64, v: &[f64], _u: &[f64]) {
        if self.next_k < self.n && m + 1 == self.first + self.next_k as u64 * self.interval {
            for (x, &i) in self.latest.iter_mut().zip(&self.cols) {
                *x = v[i];
            }
            if self.store {
                let c = self.cols.len();
                self.rows[self.next_k * c..(self.next_k + 1) * c].copy_from_slice(&self.latest);
            }
            self.next_k += 1;
        }
    }
}

/// The generators of the protocol: sample k switches generator c to X[k, c] at stamp
/// on + k·iv (held until the next sample).
pub fn generators(x: ArrayView2<f64>, n_gen: usize, on: u64, iv: u64) -> Result<Vec<StepCurrent>> {
    (0..n_gen)
        .map(|c| {
            let s = (0..x.nrows()).map(|k| on + iv * k as u64).collect();
            StepCurrent::from_stamps(s, x.column(c).to_vec())
        })
        .collect()
}

impl Lif {
    /// Validate `p` and build for `n_in` input channels with master `seed`.
    pub fn with_inputs(p: LifParams, n_in: usize, seed: u64) -> Result<Self> {
        p.validate()?;
        if n_in == 0 {
            return Err(Error::param("lif inputs", n_in, "at least one input channel"));
        }
        let net = build::build(&p, n_in, seed)?;
        let readout = (0..net.n).filter(|&i| !net.inh[i]).chain((0..net.n).filter(|&i| net.inh[i])).collect();
        Ok(Lif { params: p, net, seed, readout, simd: Simd::chosen()? })
    }

    /// For the GRF task's 12 torque channels.
    pub fn new(p: LifParams, seed: u64) -> Result<Self> {
        Lif::with_inputs(p, N_TORQUES, seed)
    }

    /// The same liquid with its neuron pass on `simd` (every level gives the same bits).
    pub fn with_simd(mut self, simd: Simd) -> Lif {
        self.simd = simd;
        self
    }

    /// The parameters.
    pub fn params(&self) -> &LifParams {
        &self.params
    }

    /// The built liquid.
    pub fn network(&self) -> &LifNet {
        &self.net
    }

    /// The master seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// (first onset, interval, first readout stamp) in steps.
    pub fn grid(&self) -> (u64, u64, u64) {
        let p = &self.params;
        let on = ms_to_steps(p.t0_ms) as u64;
        let iv = ms_to_steps(p.interval_ms).max(1) as u64;
        (on, iv, on + iv + ms_to_steps(p.readout_delay_ms) as u64)
    }

    /// Steps simulated for `n` samples: the last readout rounded up to the 0.1 ms·min_delay slice.
    pub fn steps_for(&self, n: usize) -> u64 {
        let (_, iv, first) = self.grid();
        let last = first + iv * (n.max(1) as u64 - 1);
        let md = self.net.min_delay().max(1);
        last.div_ceil(md) * md
    }

    /// Emission steps [from, to) of sample k's input spikes: [o_k + δ_r, o_{k+1} + δ_r), from
    /// the readout of sample k − 1 to that of sample k.
    pub fn spike_span(&self, k: usize) -> (u64, u64) {
        let (_, iv, first) = self.grid();
        let a = first - iv + iv * k as u64;
        (a, a + iv)
    }

    /// The Poisson input's spikes for `inputs` (none with current input), drawn from
    /// `seed::rng(seed, Noise)` sample by sample ([`spikes::draw_sample`]).
    pub fn input_spikes(&self, inputs: ArrayView2<f64>) -> SpikeInput {
        if !self.net.spike_input {
            return SpikeInput::none();
        }
        let mut s = SpikeInput::new(self.net.n_in, 0);
        let mut r = seed::rng(self.seed, Purpose::Noise);
        let mut row = vec![0.0; self.net.n_in];
        for (k, x) in inputs.rows().into_iter().enumerate() {
            row.iter_mut().zip(x.iter()).for_each(|(a, b)| *a = *b);
            let (from, to) = self.spike_span(k);
            spikes::draw_sample(&self.params, &mut r, &row, from, to, &mut s);
        }
        s
    }

    fn check(&self, inputs: ArrayView2<f64>) -> Result<()> {
        check_inputs(self, inputs)?;
        if let Some(v) = inputs.iter().find(|v| !v.is_finite()) {
            return Err(Error::param("lif inputs", v, "finite currents (pA)"));
        }
        Ok(())
    }

    /// Run over `inputs` with an extra observer; returns the states, the ops and the engine's
    /// final synapse states and membrane potentials.
    pub fn simulate_with<O: Observer>(&self, inputs: ArrayView2<f64>, extra: &mut O) -> Result<(Array2<f64>, Ops)> {
        self.check(inputs)?;
        build::on_network!(&self.net.net, net => self.simulate_on(net, inputs, extra))
    }

    /// [`Lif::simulate_with`] on the liquid's network `net` (inputs checked).
    fn simulate_on<M: Model, O: Observer>(&self, net: &Network<M>, inputs: ArrayView2<f64>, extra: &mut O) -> Result<(Array2<f64>, Ops)> {
        let p = &self.params;
        let n = inputs.nrows();
        let (on, iv, first) = self.grid();
        let n_steps = self.steps_for(n);
        let last_slice = last_slice_start(n_steps, self.net.min_delay());
        let gens = if self.net.spike_input { vec![] } else { generators(inputs, self.net.n_in, on, iv)? };
        let mut spikes = self.input_spikes(inputs);
        let mut engine = Engine::new(net, CurrentInput::new(net.currents(), &gens), &mut spikes, self.simd, last_slice);
        let readout = &self.readout;
        let states = match p.state {
            LifState::Filtered => {
                let window = ms_to_steps(p.state_window_ms) as u64;
                let mut obs = (LiquidState::new(readout, self.net.n, first, iv, n, window, p.state_tau_ms), extra);
                engine.advance(n_steps, &mut spikes, &mut obs)?;
                obs.0.window_sum
            }
            LifState::Vm => {
                let mut obs = (VmSampler::new(readout, first, iv, n, true), extra);
                engine.advance(n_steps, &mut spikes, &mut obs)?;
                obs.0.rows
            }
        };
        let states = Array2::from_shape_vec((n, self.net.n), states).map_err(|e| Error::numerical("lif states", e.to_string()))?;
        let ops = Ops { synaptic_events: engine.stats().spike_events, neuron_updates: self.net.n as u64 * n_steps, multiply_adds: 0 };
        Ok((states, ops))
    }

    /// Every spike stamp per neuron over a run on `inputs` (index order).
    pub fn spike_stamps(&self, inputs: ArrayView2<f64>) -> Result<Vec<Vec<u64>>> {
        let mut rec = SpikeRecorder::new(self.net.n);
        self.simulate_with(inputs, &mut rec)?;
        Ok(rec.stamps)
    }

    /// Readout stamp of sample k.
    pub fn readout_stamp(&self, k: usize) -> u64 {
        let (_, iv, first) = self.grid();
        first + iv * k as u64
    }
}

fn build_boxed(p: &ParamMap, input_dim: usize, seed: u64) -> Result<Box<dyn Reservoir>> {
    let params: LifParams = pmap::from_map("maass", p)?;
    Ok(Box::new(Lif::with_inputs(params, input_dim, seed)?))
}

/// Registry entry.
pub const SPEC: ModelSpec = ModelSpec {
    name: "maass",
    about: "Maass et al. (2002) liquid: 15×3×3 iaf_psc_exp (or iaf_psc_alpha) neurons, distance-dependent tsodyks synapses, NEST-exact",
    build: build_boxed,
    search: Some(search::SPACE),
};

impl Reservoir for Lif {
    fn name(&self) -> &str {
        "maass"
    }
    fn input_dim(&self) -> usize {
        self.net.n_in
    }
    fn state_dim(&self) -> usize {
        self.net.n
    }
    fn neurons(&self) -> usize {
        self.net.n
    }
    fn fixed_params(&self) -> usize {
        8 * self.net.synapses().len() + 2 * self.net.currents.len() + 2 * self.net.n
    }
    fn encoding(&self) -> Encoding {
        Encoding::CURRENT_PA
    }
    fn washout(&self) -> usize {
        self.params.washout
    }
    fn spiking(&self) -> bool {
        true
    }
    fn run(&self, inputs: ArrayView2<f64>) -> Result<Run> {
        let (states, ops) = self.simulate_with(inputs, &mut ())?;
        Ok(Run { states, ops })
    }
    /// Spikes from one window before the readout preceding `keep` to its last readout, E first.
    fn record_spikes(&self, inputs: ArrayView2<f64>, keep: Range<usize>) -> Result<Option<SpikeTrace>> {
        let n = inputs.nrows();
        if keep.is_empty() || keep.end > n {
            return Err(Error::param("spike trace samples", format!("{keep:?}"), &format!("a non-empty range inside the {n} samples")));
        }
        let p = &self.params;
        let stamps = self.spike_stamps(inputs)?;
        let readout_ms: Vec<f64> = keep.clone().map(|k| stamp_ms(self.readout_stamp(k))).collect();
        let lo = if keep.start == 0 { 0.0 } else { stamp_ms(self.readout_stamp(keep.start - 1)) };
        let hi = *readout_ms.last().unwrap_or(&0.0);
        let spikes_ms = self
            .readout
            .iter()
            .map(|&i| stamps[i].iter().map(|&s| stamp_ms(s)).filter(|t| *t > lo - p.state_window_ms && *t <= hi).collect())
            .collect();
        let n_exc = self.net.n - self.params.n_inh();
        Ok(Some(SpikeTrace::new(spikes_ms, n_exc, readout_ms, p.state_tau_ms, p.state_window_ms)))
    }
    /// Current input: the shared prefix simulated once (file `fork.rs`); Poisson input: `None`.
    fn run_forked(&self, inputs: &[ArrayView2<f64>]) -> Option<Result<Vec<Run>>> {
        (!self.net.spike_input && super::one_shape(inputs)).then(|| self.run_forked_currents(inputs))
    }
    fn input_shares(&self, inputs: ArrayView2<f64>) -> Result<Option<crate::reservoir::InputShares>> {
        self.input_shares_of(inputs).map(Some)
    }
    fn start(&self) -> Result<Box<dyn Stepper + '_>> {
        build::on_network!(&self.net.net, net => Ok(Box::new(stream::LifStepper::new(self, net)?) as Box<dyn Stepper + '_>))
    }
}

#[cfg(test)]
mod tests;
