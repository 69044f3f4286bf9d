//! The LSM's input shares ([`crate::reservoir::InputShares`]): for every liquid neuron, the
//! summed |delivered jump| (mV) from the excitatory liquid, the inhibitory liquid, the encoders
//! and the Poisson noise over one run.
//!
//! The run is recorded ([`Lsm::run_recorded`]), then every delivery is recomputed from the spike
//! stamps exactly as the step loop makes it ([`crate::snn::sim`]): a spike with stamp s (emitted
//! in step m = s − 1) is delivered only if m lies before the last slice; a static synapse
//! delivers w, a tsodyks synapse w·Δy from its own state updated at t = s·h; the noise trains
//! are redrawn from the same seed in the order the step loop pulls them (earliest emission step
//! first, ties by train index). An event counts if it lands inside the run (m + d < steps).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use ndarray::ArrayView2;

use super::Lsm;
use crate::error::Result;
use crate::reservoir::InputShares;
use crate::seed::{self, Purpose};
use crate::snn::poisson::{Poisson, Trains};
use crate::snn::time::{last_slice_start, stamp_ms, H};

/// Source groups, in column order.
pub const SOURCES: [&str; 4] = ["liquid E", "liquid I", "encoders", "noise"];
const NOISE: usize = 3;

impl Lsm {
    /// Input shares of every liquid neuron over a run on `inputs` (encoded currents, pA), and
    /// the number of delivered events (the run's `Stats::spike_events`, for checking).
    pub fn input_shares_with_count(&self, inputs: ArrayView2<f64>) -> Result<(InputShares, u64, u64)> {
        let rec = self.run_recorded(inputs)?;
        let net = &self.net;
        let (n_in, n_exc) = (self.n_in, self.params.n_exc);
        let n = net.neurons();
        let (_, _, n_steps) = self.schedule(inputs.nrows());
        let last_slice = last_slice_start(n_steps, net.min_delay());
        let group = |j: usize| if j < n_in { 2 } else if j < n_in + n_exc { 0 } else { 1 };
        let mut amount = vec![vec![0.0f64; SOURCES.len()]; n];
        let mut events = vec![vec![0u64; SOURCES.len()]; n];
        let mut delivered = 0u64;
        let mut tso = net.tsodyks().to_vec();
        let mut add = |m: u64, delay: u32, target: u32, g: usize, w: f64| {
            if m + (delay as u64) < n_steps {
                amount[target as usize][g] += w.abs();
                events[target as usize][g] += 1;
            }
        };
        for (j, stamps) in rec.spike_stamps.iter().enumerate() {
            let g = group(j);
            for &s in stamps {
                let m = s - 1;
                if m >= last_slice {
                    continue;
                }
                for syn in net.static_out(j) {
                    add(m, syn.delay, syn.target, g, syn.w);
                }
                let r = net.tsodyks_range(j);
                delivered += (net.static_out(j).len() + r.len()) as u64;
                for syn in &mut tso[r] {
                    let w = syn.on_spike(stamp_ms(s));
                    add(m, syn.delay, syn.target, g, w);
                }
            }
        }
        let ext = net.external();
        let mut noise = Poisson::new(ext.len(), self.params.noise_rate_hz, H, 1, seed::rng(self.seed, Purpose::Noise));
        let mut heap = BinaryHeap::with_capacity(ext.len());
        for k in 0..ext.len() {
            if let Some((s, mult)) = noise.next_event(k) {
                heap.push(Reverse((s, k, mult)));
            }
        }
        while let Some(Reverse((m, k, mult))) = heap.pop() {
            if m >= n_steps {
                break;
            }
            delivered += 1;
            add(m, ext[k].delay, ext[k].target, NOISE, ext[k].w * mult as f64);
            if let Some((s, mult)) = noise.next_event(k) {
                heap.push(Reverse((s, k, mult)));
            }
        }
        let labels = self.labels();
        let shares = InputShares {
            sources: SOURCES.iter().map(|s| s.to_string()).collect(),
            neurons: labels[n_in..].to_vec(),
            amount_mv: amount[n_in..].to_vec(),
            events: events[n_in..].to_vec(),
        };
        Ok((shares, delivered, rec.stats.spike_events))
    }
}
