//! Fig. 6: spike-rate map of the excitatory neurons: rate (Hz) of each E neuron in each readout
//! window over the first seconds of the run, from `traces/spikes.csv` (the figure model's
//! recorded run, `Reservoir::record_spikes`).
//! Neuron indices and window numbers are integers: neuron i's row spans [i, i + 1] and its tick
//! sits in the middle of the row.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use crate::error::Result;
use crate::report::plot::{integer_ticks, placeholder, svg, DESC_SIZE, FONT, LABEL_SIZE};
use crate::results::spikes::SpikeTrace;

/// Readout windows shown.
pub const WINDOWS: usize = 100;

/// Rates (Hz) of E neuron i in window k: spikes in (r_k − W, r_k] / W.
pub fn rates(tr: &SpikeTrace) -> Vec<Vec<f64>> {
    let w = tr.window_ms;
    (0..tr.n_exc)
        .map(|i| {
            tr.readout_ms
                .iter()
                .take(WINDOWS)
                .map(|&r| tr.spikes_ms[i].iter().filter(|&&t| t > r - w && t <= r).count() as f64 * 1000.0 / w)
                .collect()
        })
        .collect()
}

/// Draw `fig6_rates.svg`, or a placeholder when there is no spike trace.
pub fn draw(trace: Option<&SpikeTrace>, path: &Path) -> Result<()> {
    let Some(tr) = trace.filter(|t| t.n_exc > 0 && !t.readout_ms.is_empty()) else {
        return placeholder(
            path,
            "Fig. 6: E-neuron rate map",
            "no spike trace (traces/spikes.csv): the figure model does not spike\n(Reservoir::spiking), or `resbench reproduce` has not run yet.",
        );
    };
    let r = rates(tr);
    let hi = r.iter().flatten().copied().fold(1.0f64, f64::max);
    let n_w = r[0].len();
    svg(path, (1100, 520), |root| {
        let (main, bar) = root.split_horizontally(960);
        // Candidate ticks every half row; the row middles i + 0.5 of the neurons in `yt` are
        // labelled i.
        let yt: Vec<i64> = integer_ticks(0, tr.n_exc as i64 - 1, 15);
        let label_y = |v: f64| {
            let i = (v - 0.5).round();
            if (v - 0.5 - i).abs() < 1e-6 && yt.contains(&(i as i64)) { format!("{i:.0}") } else { String::new() }
        };
        let mut chart = ChartBuilder::on(&main)
            .caption("Fig. 6: spike rate of the excitatory neurons per readout window", (FONT, 18))
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..n_w as f64, 0.0..tr.n_exc as f64)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(11)
            .y_labels(2 * tr.n_exc + 1)
            .x_label_formatter(&|v| format!("{:.0}", v))
            .y_label_formatter(&|v| label_y(*v))
            .label_style((FONT, LABEL_SIZE))
            .axis_desc_style((FONT, DESC_SIZE))
            .x_desc(format!("readout window ({} ms each)", tr.window_ms))
            .y_desc("E neuron index")
            .draw()?;
        chart.draw_series(r.iter().enumerate().flat_map(|(i, row)| {
            row.iter().enumerate().map(move |(k, &v)| {
                Rectangle::new([(k as f64, i as f64), (k as f64 + 1.0, i as f64 + 1.0)], ViridisRGB.get_color_normalized(v, 0.0, hi).filled())
            })
        }))?;
        let mut cb = ChartBuilder::on(&bar)
            .caption("rate", (FONT, DESC_SIZE))
            .margin(10)
            .margin_top(40)
            .margin_bottom(55)
            .y_label_area_size(65)
            .build_cartesian_2d(0.0..1.0, 0.0..hi)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .label_style((FONT, LABEL_SIZE))
            .axis_desc_style((FONT, DESC_SIZE))
            .y_label_formatter(&|v| if hi >= 10.0 { format!("{v:.0}") } else { format!("{v:.1}") })
            .y_desc("rate (Hz)")
            .draw()?;
        cb.draw_series((0..64).map(|i| {
            let (a, b) = (hi * i as f64 / 64.0, hi * (i + 1) as f64 / 64.0);
            Rectangle::new([(0.0, a), (1.0, b)], ViridisRGB.get_color_normalized(a, 0.0, hi).filled())
        }))?;
        Ok(())
    })
}
