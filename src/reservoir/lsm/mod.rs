//! `lsm`: the paper's Liquid State Machine on the NEST-exact engine [`crate::snn`]
//! (docs/models.md §2).
//!
//! * **Encoding** [`Encoding::CURRENT_PA`]: each torque channel maps to [0, 50] pA with
//!   0 N·m ↦ 25 pA, so a faulty (zeroed) channel drives its encoder with 25 pA.
//! * **Protocol** (§2.2): input row k is pattern k. Step current generator c switches to
//!   X[k, c] at o_k = t0 + 60k ms and back to 0 at o_k + 50 (`gap = zero`); it reaches encoder c
//!   through a static connection of weight 1 and delay 1 ms. The readout of pattern k is at
//!   r_k = o_k + 50 + 10 ms, i.e. stamp 600(k+1)+1; the run lasts until r_{n−1} rounded up to the
//!   1 ms slice (3,000,010 steps for 5000 patterns).
//! * **Network** ([`build`]): 12 izhikevich encoders, `n_exc` + `n_inh` izhikevich liquid neurons
//!   (14 + 4), fixed out-degree input, four tsodyks classes, independent Poisson noise.
//! * **State** ([`crate::snn::liquid_state`]): per readout neuron (E, or E+I with
//!   `readout_inh`), the window sum Σ exp(−(r_k − s)/τ) over spikes s in (r_k − W, r_k)
//!   (τ 20 ms, W 60 ms) or the eq. (5) last-spike trace.
//! * **Counts**: `neurons()` = encoders + liquid (the 12 encoders are simulated neurons too; the
//!   12 generators are devices, not counted). `fixed_params()` = 2 per static/current/noise
//!   connection (weight, delay) + 8 per tsodyks synapse (w, delay, U, τ_psc, τ_fac, τ_rec, u0,
//!   x0). `Ops.synaptic_events` = spike deliveries into ring buffers: recurrent (static input
//!   synapses encoder → liquid and tsodyks liquid → liquid, one per outgoing synapse of every
//!   delivered spike) and noise (one per Poisson event, whatever its multiplicity). Generator
//!   currents are *not* counted: they are piecewise constant and handled event-driven (a
//!   recomputation per amplitude change, [`crate::snn::current_input`]); NEST would send one
//!   current event per connection and step (12 × 3,000,010 for the paper run, in
//!   `Stats::current_events`). `Ops.neuron_updates` = neurons × steps (encoders included). An
//!   ESN's multiply-adds compare with the sum of the two: each event is one add into a buffer,
//!   each neuron update ≈ 10 floating-point operations.
//! * **Seeds**: the network from `seed::rng(seed, Weights)`, the noise from
//!   `seed::rng(seed, Noise)`, created afresh in every `run`: same inputs and seed → bit-identical
//!   states. The step loop allocates nothing.
//! * **Streaming** ([`Reservoir::start`], file `stream.rs`): the same protocol one sample at a time,
//!   the engine advanced from one readout to the next (600 steps of 0.1 ms per sample with the
//!   defaults), giving the batch states bit for bit.

mod batch;
pub mod build;
pub mod params;
pub mod search;
pub mod shares;
pub mod stimulus;
mod stream;

use std::ops::Range;

use ndarray::{Array2, ArrayView2};

pub use params::LsmParams;
use params::{Gap, StateKind};

use super::{check_inputs, params as pmap, InputShares, ModelSpec, Ops, ParamMap, Reservoir, Run, SpikeTrace, Stepper};
use crate::data::channels::N_TORQUES;
use crate::data::encoding::Encoding;
use crate::error::{Error, Result};
use crate::seed::{self, Purpose};
use crate::snn::liquid_state::LiquidState;
use crate::snn::network::Network;
use crate::snn::poisson::Poisson;
use crate::simd::Simd;
use crate::snn::fork::simulate_forked;
use crate::snn::sim::{simulate_on, Observer, SpikeRecorder, Stats};
use crate::snn::time::{ms_to_steps, stamp_ms, H};
use stimulus::protocol_generators;

/// The built LSM (immutable).
#[derive(Debug, Clone)]
pub struct Lsm {
    params: LsmParams,
    net: Network,
    n_in: usize,
    readout: Vec<usize>,
    seed: u64,
    simd: Simd,
}

/// A run before its first step: generators, length, readout observer and noise.
struct Prepared {
    gens: Vec<crate::snn::step_current::StepCurrent>,
    n_steps: u64,
    state: LiquidState,
    noise: Poisson,
}

/// A recorded run, for the rate map (Fig. 6) and the decay traces (Fig. 7).
#[derive(Debug, Clone)]
pub struct LsmRecording {
    /// The states (n × state_dim) that `run` returns.
    pub states: Array2<f64>,
    /// Window-sum states (n × readout neurons).
    pub window_sum: Array2<f64>,
    /// Last-spike (eq. 5) states.
    pub last_spike: Array2<f64>,
    /// Spike stamps (steps) per neuron: encoders, then E, then I.
    pub spike_stamps: Vec<Vec<u64>>,
    /// Neuron labels (`enc0`, `E3`, `I1`, …).
    pub labels: Vec<String>,
    /// Firing rate per neuron (Hz) over the whole run.
    pub rates_hz: Vec<f64>,
    /// Readout neurons (indices into the neuron list), one per state column.
    pub readout: Vec<usize>,
    /// Readout time of each pattern (ms).
    pub readout_ms: Vec<f64>,
    /// Simulated duration (ms).
    pub duration_ms: f64,
    /// Counts.
    pub stats: Stats,
}

impl LsmRecording {
    /// Spike times (ms) of neuron i.
    pub fn spike_times_ms(&self, i: usize) -> Vec<f64> {
        self.spike_stamps[i].iter().map(|&s| stamp_ms(s)).collect()
    }
}

impl Lsm {
    /// Validate `p` and build with master `seed`, for the GRF task's 12 torque channels.
    pub fn new(p: LsmParams, seed: u64) -> Result<Self> {
        Lsm::with_inputs(p, N_TORQUES, seed)
    }

    /// Validate `p` and build for `n_in` input channels (one encoder neuron each) with master `seed`.
    pub fn with_inputs(p: LsmParams, n_in: usize, seed: u64) -> Result<Self> {
        p.validate()?;
        if n_in == 0 {
            return Err(Error::param("lsm inputs", n_in, "at least one input channel"));
        }
        let net = build::build_network(&p, n_in, seed)?;
        let n_read = if p.readout_inh { p.n_exc + p.n_inh } else { p.n_exc };
        let readout = (n_in..n_in + n_read).collect();
        Ok(Lsm { params: p, net, n_in, readout, seed, simd: Simd::chosen()? })
    }

    /// Run the engine on the given SIMD level instead of the one chosen at build time (every
    /// level gives the same bits; for tests and benchmarks of each compiled path).
    pub fn with_simd(mut self, simd: Simd) -> Lsm {
        self.simd = simd;
        self
    }

    /// The parameters.
    pub fn params(&self) -> &LsmParams {
        &self.params
    }

    /// The built network.
    pub fn network(&self) -> &Network {
        &self.net
    }

    /// The master seed (network and noise streams).
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Readout neurons (indices into the neuron list), one per state column.
    pub fn readout_neurons(&self) -> &[usize] {
        &self.readout
    }

    /// Neuron labels.
    pub fn labels(&self) -> Vec<String> {
        let p = &self.params;
        (0..self.n_in).map(|i| format!("enc{i}"))
            .chain((0..p.n_exc).map(|i| format!("E{i}")))
            .chain((0..p.n_inh).map(|i| format!("I{i}")))
            .collect()
    }

    /// The schedule of `n` patterns: (first readout stamp, readout interval, steps simulated).
    pub fn schedule(&self, n: usize) -> (u64, u64, u64) {
        let p = &self.params;
        let first = ms_to_steps(p.t0_ms + p.stim_length_ms + p.readout_delay_ms) as u64;
        let interval = ms_to_steps(p.stim_interval_ms) as u64;
        let last = first + interval * (n.max(1) as u64 - 1);
        let md = self.net.min_delay();
        (first, interval, last.div_ceil(md) * md)
    }

    /// Everything a run of `inputs` needs before its first step (inputs checked).
    fn prepare(&self, inputs: ArrayView2<f64>) -> Result<Prepared> {
        check_inputs(self, inputs)?;
        if let Some(v) = inputs.iter().find(|v| !v.is_finite()) {
            return Err(Error::param("lsm inputs", v, "finite currents (pA)"));
        }
        let p = &self.params;
        let n = inputs.nrows();
        let gens = protocol_generators(inputs, self.n_in, p.t0_ms, p.stim_interval_ms, p.stim_length_ms, p.gap == Gap::Hold)?;
        let (first, interval, n_steps) = self.schedule(n);
        let window = ms_to_steps(p.state_window_ms) as u64;
        let state = LiquidState::new(&self.readout, self.net.neurons(), first, interval, n, window, p.state_tau_ms);
        let noise = Poisson::new(self.net.external().len(), p.noise_rate_hz, H, 1, seed::rng(self.seed, Purpose::Noise));
        Ok(Prepared { gens, n_steps, state, noise })
    }

    fn simulate_with<O: Observer>(&self, inputs: ArrayView2<f64>, extra: &mut O) -> Result<(LiquidState, Stats, u64)> {
        let Prepared { gens, n_steps, state, mut noise } = self.prepare(inputs)?;
        let mut obs = (state, extra);
        let out = simulate_on(self.simd, &self.net, n_steps, &gens, &mut noise, &mut obs)?;
        Ok((obs.0, out.stats, n_steps))
    }

    /// [`Reservoir::run_forked`] on inputs of one length.
    fn run_forked_same_length(&self, inputs: &[ArrayView2<f64>]) -> Result<Vec<Run>> {
        let mut gens = Vec::with_capacity(inputs.len());
        let mut first = None;
        for x in inputs {
            let p = self.prepare(*x)?;
            gens.push(p.gens);
            first.get_or_insert((p.n_steps, p.state, p.noise));
        }
        let (n_steps, state, noise) = first.expect("at least one input");
        let runs = simulate_forked(self.simd, &self.net, n_steps, &gens, &noise, &state)?;
        runs.into_iter().map(|(out, state)| self.to_run(inputs[0].nrows(), &state, out.stats)).collect()
    }

    /// The [`Run`] of a finished simulation.
    fn to_run(&self, n: usize, state: &LiquidState, st: Stats) -> Result<Run> {
        Ok(Run {
            states: self.to_array(n, self.pick(state))?,
            ops: Ops { synaptic_events: st.spike_events, neuron_updates: st.neuron_updates, multiply_adds: 0 },
        })
    }

    fn to_array(&self, n: usize, v: Vec<f64>) -> Result<Array2<f64>> {
        Array2::from_shape_vec((n, self.readout.len()), v).map_err(|e| Error::numerical("lsm states", e.to_string()))
    }

    fn pick(&self, s: &LiquidState) -> Vec<f64> {
        match self.params.state {
            StateKind::WindowSum => s.window_sum.clone(),
            StateKind::LastSpike => s.last_spike.clone(),
        }
    }

    /// Run and record every spike (for figures).
    pub fn run_recorded(&self, inputs: ArrayView2<f64>) -> Result<LsmRecording> {
        let mut rec = SpikeRecorder::new(self.net.neurons());
        let (state, stats, n_steps) = self.simulate_with(inputs, &mut rec)?;
        let n = inputs.nrows();
        let duration_ms = n_steps as f64 * H;
        let rates_hz = rec.stamps.iter().map(|s| s.len() as f64 / (duration_ms * 1e-3)).collect();
        Ok(LsmRecording {
            states: self.to_array(n, self.pick(&state))?,
            window_sum: self.to_array(n, state.window_sum.clone())?,
            last_spike: self.to_array(n, state.last_spike.clone())?,
            spike_stamps: rec.stamps,
            labels: self.labels(),
            rates_hz,
            readout: self.readout.clone(),
            readout_ms: (0..n).map(|k| stamp_ms(state.readout_stamp(k))).collect(),
            duration_ms,
            stats,
        })
    }
}

fn build_boxed(p: &ParamMap, input_dim: usize, seed: u64) -> Result<Box<dyn Reservoir>> {
    let params: LsmParams = pmap::from_map("lsm", p)?;
    Ok(Box::new(Lsm::with_inputs(params, input_dim, seed)?))
}

/// Registry entry.
pub const SPEC: ModelSpec = ModelSpec {
    name: "lsm",
    about: "the paper's LSM: 12 Izhikevich encoders, 14 E + 4 I liquid, tsodyks synapses, NEST-exact",
    build: build_boxed,
    search: Some(search::SPACE),
};

impl Reservoir for Lsm {
    fn name(&self) -> &str {
        "lsm"
    }
    fn input_dim(&self) -> usize {
        self.n_in
    }
    fn state_dim(&self) -> usize {
        self.readout.len()
    }
    fn neurons(&self) -> usize {
        self.net.neurons()
    }
    fn fixed_params(&self) -> usize {
        self.net.fixed_params()
    }
    fn encoding(&self) -> Encoding {
        Encoding::CURRENT_PA
    }
    fn washout(&self) -> usize {
        self.params.washout
    }
    /// The liquid: n_exc + n_inh (the encoders are not part of the budget).
    fn liquid_neurons(&self) -> usize {
        self.params.n_exc + self.params.n_inh
    }
    fn spiking(&self) -> bool {
        true
    }
    /// A recorded run over every sample (as the trial runs it); the trace keeps the liquid's
    /// spikes from one window before the readout preceding `keep` to its last readout.
    fn record_spikes(&self, inputs: ArrayView2<f64>, keep: Range<usize>) -> Result<Option<SpikeTrace>> {
        let n = inputs.nrows();
        if keep.is_empty() || keep.end > n {
            return Err(Error::param("spike trace samples", format!("{keep:?}"), &format!("a non-empty range inside the {n} samples")));
        }
        let p = &self.params;
        let rec = self.run_recorded(inputs)?;
        let (first, last) = (keep.start, keep.end);
        // the span of these patterns: from the previous readout to the last readout
        let lo = if first == 0 { 0.0 } else { rec.readout_ms[first - 1] };
        let hi = rec.readout_ms[last - 1];
        let liquid: Vec<usize> = (0..rec.labels.len()).filter(|&i| rec.labels[i].starts_with(['E', 'I'])).collect();
        let spikes_ms = liquid
            .iter()
            .map(|&i| rec.spike_times_ms(i).into_iter().filter(|t| *t > lo - p.state_window_ms && *t <= hi).collect())
            .collect();
        let readout_ms = rec.readout_ms[first..last].to_vec();
        Ok(Some(SpikeTrace::new(spikes_ms, p.n_exc, readout_ms, p.state_tau_ms, p.state_window_ms)))
    }
    fn run(&self, inputs: ArrayView2<f64>) -> Result<Run> {
        let (state, st, _) = self.simulate_with(inputs, &mut ())?;
        self.to_run(inputs.nrows(), &state, st)
    }
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }
    /// Every LSM of the group in one lockstep loop (file `batch.rs`); `None` if one is not an
    /// LSM or they are on different SIMD levels.
    fn run_batch(&self, group: &[(&dyn Reservoir, ArrayView2<f64>)]) -> Option<Result<Vec<Run>>> {
        batch::run_group(group)
    }
    /// The shared prefix of the inputs simulated once (`crate::snn::fork`).
    fn run_forked(&self, inputs: &[ArrayView2<f64>]) -> Option<Result<Vec<Run>>> {
        super::one_shape(inputs).then(|| self.run_forked_same_length(inputs))
    }
    fn input_shares(&self, inputs: ArrayView2<f64>) -> Result<Option<InputShares>> {
        self.input_shares_with_count(inputs).map(|r| Some(r.0))
    }
    /// The per-sample protocol (file `stream.rs`); an error if the parameters make a state depend on
    /// the next sample (a readout after the next pattern's input has arrived).
    fn start(&self) -> Result<Box<dyn Stepper + '_>> {
        Ok(Box::new(stream::LsmStepper::new(self)?))
    }
}
