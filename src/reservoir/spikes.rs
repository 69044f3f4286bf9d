//! A spiking model's recorded run, as the figures of spike activity need it (Figs. 6 and 7):
//! spike times per liquid neuron (excitatory first), the readout times, and the state's decay
//! constant τ and window W. The state of neuron i at readout r is the window sum
//!
//! ```text
//! state_i(r) = Σ_{r − W < t_s < r} exp(−(r − t_s)/τ)      over neuron i's spikes t_s
//! ```
//!
//! A model that spikes returns one from [`crate::reservoir::Reservoir::record_spikes`]; the file
//! format (`traces/spikes.csv`) lives in `crate::results::spikes`.

/// Spikes of the liquid and the readout grid.
#[derive(Debug, Clone, PartialEq)]
pub struct SpikeTrace {
    /// Spike times (ms) per liquid neuron; the first `n_exc` are excitatory.
    pub spikes_ms: Vec<Vec<f64>>,
    /// Number of excitatory neurons.
    pub n_exc: usize,
    /// Readout times (ms).
    pub readout_ms: Vec<f64>,
    /// State decay constant τ (ms).
    pub tau_ms: f64,
    /// State window W (ms).
    pub window_ms: f64,
}

impl SpikeTrace {
    /// Spike times per neuron (E first), readout times, τ and window.
    pub fn new(spikes_ms: Vec<Vec<f64>>, n_exc: usize, readout_ms: Vec<f64>, tau_ms: f64, window_ms: f64) -> SpikeTrace {
        SpikeTrace { spikes_ms, n_exc, readout_ms, tau_ms, window_ms }
    }

    /// The state of neuron `i` at each readout time (the window sum above, computed from the
    /// spike times alone, independently of any model's own state code).
    pub fn state(&self, i: usize) -> Vec<f64> {
        let s = &self.spikes_ms[i];
        self.readout_ms
            .iter()
            .map(|&r| s.iter().filter(|&&t| t > r - self.window_ms && t < r).map(|&t| (-(r - t) / self.tau_ms).exp()).sum())
            .collect()
    }
}
