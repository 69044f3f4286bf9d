//! The synaptic input every neuron receives over a run, per source group, as the engine delivers
//! it ([`Observer::delivery`]; docs/nest-semantics.md §1.10): for neuron i and group g,
//!
//! ```text
//! A_ig = Σ_{events e from g to i, m_e + d_e < steps} jump(receptor_e, w_e)      (mV)
//! ```
//!
//! with w_e the weight actually delivered (w × multiplicity; a tsodyks synapse's w·Δy) and
//! `jump` the model's membrane jump without leak ([`Model::jump`]). An event counts if it acts
//! inside the run; spikes of the last slice are not delivered (the engine's rule), so they are
//! not seen. Used by every spiking reservoir's input shares, whatever its neuron model.

use super::model::Model;
use super::sim::{Delivery, Observer, Source};

/// Sums of delivered input per (neuron, group) over one run, as an observer.
#[derive(Debug, Clone)]
pub struct InputTally<'a, M: Model, G: Fn(Source) -> usize> {
    model: &'a M,
    group: G,
    n_steps: u64,
    /// A_ig (mV), neurons × groups.
    pub amount: Vec<Vec<f64>>,
    /// Events counted into `amount`, neurons × groups.
    pub events: Vec<Vec<u64>>,
    /// Every event the engine delivered (inside the run or not).
    pub delivered: u64,
}

impl<'a, M: Model, G: Fn(Source) -> usize> InputTally<'a, M, G> {
    /// For `neurons` targets and `groups` groups (`group` maps a source to one) of a run of
    /// `n_steps` steps of a network of `model`.
    pub fn new(model: &'a M, neurons: usize, groups: usize, n_steps: u64, group: G) -> Self {
        InputTally { model, group, n_steps, amount: vec![vec![0.0; groups]; neurons], events: vec![vec![0; groups]; neurons], delivered: 0 }
    }
}

impl<M: Model, G: Fn(Source) -> usize> Observer for InputTally<'_, M, G> {
    const WANTS_DELIVERIES: bool = true;
    fn delivery(&mut self, d: &Delivery) {
        self.delivered += 1;
        if d.m + (d.delay as u64) < self.n_steps {
            let (t, g) = (d.target as usize, (self.group)(d.source));
            self.amount[t][g] += self.model.jump(d.receptor, d.w);
            self.events[t][g] += 1;
        }
    }
}
