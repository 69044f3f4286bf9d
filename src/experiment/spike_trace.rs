//! The spike hook for Figs. 6 and 7: a recorded run of the figure model, when it is an LSM, on
//! the figure terrain and split, with the figure seed. The run covers every sample (as the trial
//! does); the trace keeps the first [`TRACE_PATTERNS`] test patterns, so that
//! `reports/traces/spikes.csv` stays small enough to commit.

use std::sync::Arc;

use ndarray::s;

use super::harness::SpikeHook;
use crate::report::spikes::SpikeTrace;
use crate::reservoir::lsm::{Lsm, LsmParams};
use crate::reservoir::{params, Reservoir};

/// Patterns of the test part kept in the trace.
pub const TRACE_PATTERNS: usize = 200;

/// The hook to pass to `Harness::with_spike_hook`.
pub fn lsm_spike_hook() -> SpikeHook {
    Arc::new(|m, terrain, split, seed| {
        if m.kind != "lsm" {
            return Ok(None);
        }
        let p: LsmParams = params::from_map("lsm", &m.params)?;
        let lsm = Lsm::new(p.clone(), seed)?;
        let data = &terrain.data;
        let enc = lsm.encoding().fit(data.torques.slice(s![split.train.clone(), ..]));
        let rec = lsm.run_recorded(enc.apply(data.torques.view()).view())?;
        let first = split.test.start;
        let last = (first + TRACE_PATTERNS).min(split.test.end);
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
    })
}
