//! A neuron model on the engine, shaped like a NEST model (docs/nest-semantics.md §1.10): its
//! parameters and derived constants shared by a population ([`Model`], e.g. NEST's propagators),
//! its per-neuron arrays ([`Model::Arrays`]: state variables, buffers and the parameters that
//! vary per neuron, one array each, structure of arrays), its receptor ports, and one update
//! routine that advances every neuron by one step and reports who fired.
//!
//! Everything else of NEST's update cycle (generators, spike rings by receptor, synapses, slices,
//! observers) is the model-free [`super::engine`]: a new model is one file implementing this
//! trait (`izhikevich`, `iaf_psc_exp`, `iaf_psc_alpha`).
//!
//! Per step m the engine hands the update the current `cur` stored in step m − 1 (generators,
//! NEST's `currents_` buffer) and, per receptor r, the spike input of slot m, `s_in[r·stride + i]`
//! for neuron i (summed weight × multiplicity in arrival order); the update reads it (the engine
//! zeroes the entries it wrote afterwards, so a step without input writes nothing there) and
//! writes 1 into `fired[i]` for a neuron that fired in this step (stamp m + 1), 0 otherwise. It must perform each neuron's IEEE operations in NEST's order whatever the vector
//! width (`SCALAR`: one neuron at a time, for the `scalar` level), so that every
//! [`crate::simd::Simd`] level gives the same bits.

use std::fmt::Debug;

/// A neuron model (see the module documentation).
pub trait Model: Clone + Debug + Send + Sync {
    /// Per-neuron arrays: state, buffers and per-neuron parameters.
    type Arrays: Arrays;
    /// Receptor ports: spike inputs with their own ring (NEST's `SYN_EX`/`SYN_IN`, …).
    const RECEPTORS: usize;
    /// Populations are padded to a multiple of this with idle neurons ([`Model::padded`]).
    const LANES: usize = super::lanes::BLOCK;
    /// The receptor a spike of weight `w` enters (NEST's `handle(SpikeEvent&)`).
    fn receptor(w: f64) -> usize;
    /// Whether `other`'s shared constants are bit-identical to this one's, so one update call may
    /// run over both populations' arrays (the batch of many networks, [`super::batch`]).
    fn same_update(&self, other: &Self) -> bool;
    /// `a` padded to `n` neurons with idle ones (never fire without input).
    fn padded(&self, a: &Self::Arrays, n: usize) -> Self::Arrays;
    /// The membrane jump (mV) a spike of weight `w` into `receptor` makes if the membrane did not
    /// leak: for a current-based synapse the charge it delivers over C_m, for a jump model |w|
    /// itself (the input shares of the diagnostics, [`crate::reservoir::InputShares`]).
    fn jump(&self, receptor: usize, w: f64) -> f64;
    /// One step of neurons `lo .. hi` (module documentation).
    #[allow(clippy::too_many_arguments)]
    fn update<const SCALAR: bool>(&self, a: &mut Self::Arrays, lo: usize, hi: usize, cur: &[f64], s_in: &[f64], stride: usize, fired: &mut [u8]) -> bool;
}

/// A population's per-neuron arrays.
pub trait Arrays: Clone + Debug + Send + Sync {
    /// Neurons (padding included).
    fn len(&self) -> usize;
    /// Whether there is no neuron.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Append `other`'s neurons (the batch's concatenated populations).
    fn append(&mut self, other: &Self);
    /// The recorded membrane variable of every neuron (the model's V_m convention, documented by
    /// the model) and a second state variable (U_m, or V_m again), as an observer sees them.
    fn observed(&self) -> (&[f64], &[f64]);
}
