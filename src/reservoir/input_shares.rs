//! Where a spiking reservoir's neurons get their synaptic input from, for the diagnostics.
//!
//! For liquid neuron i and source group g (e.g. recurrent excitatory, recurrent inhibitory,
//! encoders, noise), the *input* is the summed magnitude of the membrane jumps delivered to i
//! over one run,
//!
//! ```text
//! A_ig = Σ_{events e from g to i} |w_e|          (mV)
//! share_ig = A_ig / Σ_g' A_ig'                    (1; 0 for a neuron that received nothing)
//! ```
//!
//! with w_e the weight actually delivered (for a depressing/facilitating synapse the
//! short-term-plasticity-scaled w·Δy, not the nominal weight). A model that has no such notion
//! (rate models, baselines) returns `None` from [`super::Reservoir::input_shares`].

/// Delivered input per neuron and source group over one run.
#[derive(Debug, Clone, PartialEq)]
pub struct InputShares {
    /// Source groups, in column order (`liquid E`, `liquid I`, `encoders`, `noise`).
    pub sources: Vec<String>,
    /// Neuron labels, in row order.
    pub neurons: Vec<String>,
    /// A_ig (mV), neurons × sources.
    pub amount_mv: Vec<Vec<f64>>,
    /// Number of delivered events per neuron and source.
    pub events: Vec<Vec<u64>>,
}

impl InputShares {
    /// share_ig of every neuron (rows sum to 1, or are all 0 for a neuron without input).
    pub fn shares(&self) -> Vec<Vec<f64>> {
        self.amount_mv
            .iter()
            .map(|row| {
                let total: f64 = row.iter().sum();
                row.iter().map(|a| if total > 0.0 { a / total } else { 0.0 }).collect()
            })
            .collect()
    }

    /// Share of each source in the input of all neurons together: Σ_i A_ig / Σ_ig A_ig.
    pub fn pooled(&self) -> Vec<f64> {
        let mut by_source = vec![0.0; self.sources.len()];
        for row in &self.amount_mv {
            for (g, a) in row.iter().enumerate() {
                by_source[g] += a;
            }
        }
        let total: f64 = by_source.iter().sum();
        by_source.iter().map(|a| if total > 0.0 { a / total } else { 0.0 }).collect()
    }

    /// Mean over neurons of share_ig, per source.
    pub fn mean_share(&self) -> Vec<f64> {
        let s = self.shares();
        let n = s.len().max(1) as f64;
        (0..self.sources.len()).map(|g| s.iter().map(|r| r[g]).sum::<f64>() / n).collect()
    }
}
