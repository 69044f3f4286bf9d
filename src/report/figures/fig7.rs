//! Fig. 7: one neuron's (a) exponential decay traces exp(−(r − t_s)/τ) of its spikes inside each
//! readout window and (b) its state, the window sum at each readout (docs/models.md §2.3), from
//! `traces/spikes.csv`. The neuron shown is the paper's ID 7 if it exists and spikes, else the
//! most active one.

use std::path::Path;

use crate::error::Result;
use crate::report::plot::{line_panel, placeholder, svg, Series, LEG_COLOURS, TARGET};
use crate::results::spikes::SpikeTrace;

/// Readout windows shown in (b).
pub const WINDOWS: usize = 30;
/// Readout windows whose decay traces are drawn in (a) (a few, so each curve stays visible).
pub const TRACE_WINDOWS: usize = 6;

/// The neuron drawn.
pub fn neuron(tr: &SpikeTrace) -> Option<usize> {
    if tr.spikes_ms.get(7).is_some_and(|s| !s.is_empty()) {
        return Some(7);
    }
    (0..tr.spikes_ms.len()).filter(|&i| !tr.spikes_ms[i].is_empty()).max_by_key(|&i| tr.spikes_ms[i].len())
}

/// Draw `fig7_state.svg`, or a placeholder when there is no spike trace.
pub fn draw(trace: Option<&SpikeTrace>, path: &Path) -> Result<()> {
    let Some((tr, i)) = trace.and_then(|t| neuron(t).map(|i| (t, i))).filter(|(t, _)| !t.readout_ms.is_empty()) else {
        return placeholder(
            path,
            "Fig. 7: decay traces and state of one neuron",
            "no spike trace (traces/spikes.csv): the figure model does not spike\n(Reservoir::spiking), or `resbench reproduce` has not run yet.",
        );
    };
    let reads: Vec<f64> = tr.readout_ms.iter().copied().take(WINDOWS).collect();
    let (w, tau) = (tr.window_ms, tr.tau_ms);
    let mut decay = vec![];
    for &r in reads.iter().take(TRACE_WINDOWS) {
        for &t in tr.spikes_ms[i].iter().filter(|&&t| t > r - w && t < r) {
            // one curve per spike, from the spike to the readout, then a gap (NaN-free: separate points)
            let steps = 20;
            for k in 0..=steps {
                let x = t + (r - t) * k as f64 / steps as f64;
                decay.push((x, (-(x - t) / tau).exp()));
            }
            decay.push((r, 0.0));
        }
    }
    let state: Vec<(f64, f64)> = reads.iter().copied().zip(tr.state(i)).collect();
    svg(path, (1200, 800), |root| {
        let a = root.split_evenly((2, 1));
        line_panel(
            &a[0],
            &format!("(a) neuron {i}: exp(−(t − t_s)/τ) of each spike t_s, τ = {tau} ms, first {TRACE_WINDOWS} readout windows of {w} ms"),
            "time (ms)",
            "decay amplitude (1)",
            &[Series { name: "spike decay traces".into(), colour: LEG_COLOURS[1], points: decay.clone() }],
            None,
        )?;
        line_panel(
            &a[1],
            &format!("(b) neuron {i}: state = window sum of the decays, at each readout"),
            "readout time (ms)",
            "state (1)",
            &[Series { name: "state".into(), colour: TARGET, points: state.clone() }],
            None,
        )?;
        Ok(())
    })
}
