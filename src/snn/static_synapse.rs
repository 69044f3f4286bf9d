//! `static_synapse` (docs/nest-semantics.md §1.4): delivers w (× multiplicity at the target) after d
//! steps; no state. NEST defaults: weight 1, delay 1 ms.

/// One static synapse in an outgoing list.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Static {
    /// Target neuron.
    pub target: u32,
    /// Delay in steps (≥ 1).
    pub delay: u32,
    /// Weight (mV jump for an izhikevich target).
    pub w: f64,
}
