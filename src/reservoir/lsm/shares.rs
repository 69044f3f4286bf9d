//! The LSM's input shares ([`crate::reservoir::InputShares`]): for every liquid neuron, the
//! summed |delivered jump| (mV) from the excitatory liquid, the inhibitory liquid, the encoders
//! and the Poisson noise over one run, tallied from the engine's own deliveries
//! ([`crate::snn::input_tally`]): a static synapse delivers w, a tsodyks synapse w·Δy, a noise
//! event w × multiplicity; spikes of the last slice are not delivered; an event counts if it
//! lands inside the run (m + d < steps).

use ndarray::ArrayView2;

use super::Lsm;
use crate::error::Result;
use crate::reservoir::InputShares;
use crate::snn::input_tally::InputTally;
use crate::snn::sim::Source;

/// Source groups, in column order.
pub const SOURCES: [&str; 4] = ["liquid E", "liquid I", "encoders", "noise"];
const NOISE: usize = 3;

impl Lsm {
    /// Input shares of every liquid neuron over a run on `inputs` (encoded currents, pA), the
    /// number of events the tally saw and the run's `Stats::spike_events` (equal: the tally sees
    /// every delivery).
    pub fn input_shares_with_count(&self, inputs: ArrayView2<f64>) -> Result<(InputShares, u64, u64)> {
        let (n_in, n_exc) = (self.n_in, self.params.n_exc);
        let n = self.net.neurons();
        let (_, _, n_steps) = self.schedule(inputs.nrows());
        let group = |s: Source| match s {
            Source::Train(_) => NOISE,
            Source::Neuron(j) if (j as usize) < n_in => 2,
            Source::Neuron(j) if (j as usize) < n_in + n_exc => 0,
            Source::Neuron(_) => 1,
        };
        let mut tally = InputTally::new(self.net.model(), n, SOURCES.len(), n_steps, group);
        let (_, stats, _) = self.simulate_with(inputs, &mut tally)?;
        let (amount, events, delivered) = (tally.amount, tally.events, tally.delivered);
        let labels = self.labels();
        let shares = InputShares {
            sources: SOURCES.iter().map(|s| s.to_string()).collect(),
            neurons: labels[n_in..].to_vec(),
            amount_mv: amount[n_in..].to_vec(),
            events: events[n_in..].to_vec(),
        };
        Ok((shares, delivered, stats.spike_events))
    }
}
