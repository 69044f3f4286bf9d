//! Whole runs of the engine ([`super::engine`], which describes the step) and the [`Observer`]
//! hook. Observers are a generic parameter, so `()` (no recording) compiles to nothing.

use super::current_input::CurrentInput;
use super::engine::Engine;
use super::model::Model;
use super::network::Network;
use super::poisson::Trains;
use super::step_current::StepCurrent;
use super::tsodyks::Tsodyks;
use crate::error::{Error, Result};
use crate::simd::Simd;

/// Where a delivered spike event comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// A neuron of the network (its static or tsodyks synapse).
    Neuron(u32),
    /// External train k (a Poisson or spike generator).
    Train(u32),
}

/// One spike event as the engine adds it to a ring: weight `w` (× multiplicity; for a tsodyks
/// synapse w·Δy) into receptor `receptor` of `target`, emitted in step `m` through a connection
/// of `delay` steps (it acts in step m + delay).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Delivery {
    /// The sender.
    pub source: Source,
    /// Target neuron.
    pub target: u32,
    /// Receptor port of the target.
    pub receptor: usize,
    /// Delivered weight.
    pub w: f64,
    /// Emission step.
    pub m: u64,
    /// Delay (steps).
    pub delay: u32,
}

/// Receives what happens during a run. Every method has an empty default.
pub trait Observer {
    /// Whether [`Observer::step_end`] must be called (checked at compile time).
    const WANTS_STEP: bool = false;
    /// Whether [`Observer::delivery`] must be called (checked at compile time).
    const WANTS_DELIVERIES: bool = false;
    /// Neuron `neuron` fired with stamp `stamp` (emitted in step stamp − 1).
    #[inline(always)]
    fn spike(&mut self, _neuron: usize, _stamp: u64) {}
    /// End of step m: V_m and U_m of every neuron after the update of step m (time (m+1)·h).
    #[inline(always)]
    fn step_end(&mut self, _m: u64, _v: &[f64], _u: &[f64]) {}
    /// A spike event added to a ring, in the engine's order.
    #[inline(always)]
    fn delivery(&mut self, _d: &Delivery) {}
}

impl Observer for () {}

impl<A: Observer, B: Observer> Observer for (A, B) {
    const WANTS_STEP: bool = A::WANTS_STEP || B::WANTS_STEP;
    const WANTS_DELIVERIES: bool = A::WANTS_DELIVERIES || B::WANTS_DELIVERIES;
    #[inline(always)]
    fn delivery(&mut self, d: &Delivery) {
        if A::WANTS_DELIVERIES {
            self.0.delivery(d);
        }
        if B::WANTS_DELIVERIES {
            self.1.delivery(d);
        }
    }
    #[inline(always)]
    fn spike(&mut self, n: usize, s: u64) {
        self.0.spike(n, s);
        self.1.spike(n, s);
    }
    #[inline(always)]
    fn step_end(&mut self, m: u64, v: &[f64], u: &[f64]) {
        if A::WANTS_STEP {
            self.0.step_end(m, v, u);
        }
        if B::WANTS_STEP {
            self.1.step_end(m, v, u);
        }
    }
}

impl<O: Observer> Observer for &mut O {
    const WANTS_STEP: bool = O::WANTS_STEP;
    const WANTS_DELIVERIES: bool = O::WANTS_DELIVERIES;
    #[inline(always)]
    fn delivery(&mut self, d: &Delivery) {
        (**self).delivery(d)
    }
    #[inline(always)]
    fn spike(&mut self, n: usize, s: u64) {
        (**self).spike(n, s)
    }
    #[inline(always)]
    fn step_end(&mut self, m: u64, v: &[f64], u: &[f64]) {
        (**self).step_end(m, v, u)
    }
}

/// Records every spike stamp per neuron (allocates as spikes come; use only when recording).
#[derive(Debug, Clone, Default)]
pub struct SpikeRecorder {
    /// Stamps per neuron.
    pub stamps: Vec<Vec<u64>>,
}

impl SpikeRecorder {
    /// For `n` neurons.
    pub fn new(n: usize) -> Self {
        SpikeRecorder { stamps: vec![Vec::new(); n] }
    }
}

impl Observer for SpikeRecorder {
    fn spike(&mut self, neuron: usize, stamp: u64) {
        self.stamps[neuron].push(stamp);
    }
}

/// Counts of one run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Steps simulated.
    pub steps: u64,
    /// Spikes emitted by neurons.
    pub spikes: u64,
    /// Spike events delivered into ring buffers (recurrent, input and external).
    pub spike_events: u64,
    /// Current events NEST sends (generator → neuron, one per connection and step). This engine
    /// does not send them (see [`CurrentInput`]); the count is for comparison only.
    pub current_events: u64,
    /// Neuron updates (neurons × steps).
    pub neuron_updates: u64,
}

/// What a run leaves behind.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Counts.
    pub stats: Stats,
    /// Tsodyks synapse states at the end, in CSR order (see
    /// [`Network::tsodyks_in_insertion_order`]).
    pub tsodyks: Vec<Tsodyks>,
}

/// Simulate `n_steps` steps from the initial state. `gens` has one entry per generator.
///
/// One [`Engine::advance`] over the whole run, on the level [`Simd::chosen`] (the widest the
/// CPU runs unless `RESBENCH_SIMD` says otherwise): only the vector width of the neuron pass
/// differs between levels, so every level gives the same bits.
pub fn simulate<M: Model, T: Trains, O: Observer>(
    net: &Network<M>,
    n_steps: u64,
    gens: &[StepCurrent],
    trains: &mut T,
    obs: &mut O,
) -> Result<Outcome> {
    simulate_on(Simd::chosen()?, net, n_steps, gens, trains, obs)
}

/// [`simulate`] on a given [`Simd`] level.
pub fn simulate_on<M: Model, T: Trains, O: Observer>(
    simd: Simd,
    net: &Network<M>,
    n_steps: u64,
    gens: &[StepCurrent],
    trains: &mut T,
    obs: &mut O,
) -> Result<Outcome> {
    let mut engine = start(simd, net, n_steps, gens, trains)?;
    engine.advance(n_steps, trains, obs)?;
    Ok(engine.finish())
}

/// The engine of a whole run of `n_steps` (generators checked: one per generator of the network,
/// or none for a network fed by spike trains only; spikes of the last slice not delivered),
/// before its first step.
pub fn start<'a, M: Model, T: Trains>(simd: Simd, net: &'a Network<M>, n_steps: u64, gens: &'a [StepCurrent], trains: &mut T) -> Result<Engine<'a, M>> {
    let (currents, last_slice) = whole_run(net, n_steps, gens)?;
    Ok(Engine::new(net, currents, trains, simd, last_slice))
}

/// What a whole run of `n_steps` starts from: the current inputs of `gens` (checked: one per
/// generator) and the first step of the last slice, whose spikes are not delivered. Shared by
/// [`start`] and [`super::batch`], so both set a run up identically.
pub(super) fn whole_run<'a, M: Model>(net: &'a Network<M>, n_steps: u64, gens: &'a [StepCurrent]) -> Result<(CurrentInput<'a>, u64)> {
    if gens.len() != net.n_gens {
        return Err(Error::param("generators", gens.len(), &format!("{} step current generators", net.n_gens)));
    }
    let last_slice = super::time::last_slice_start(n_steps, net.min_delay);
    Ok((CurrentInput::new(&net.currents, gens), last_slice))
}
