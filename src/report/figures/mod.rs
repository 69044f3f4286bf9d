//! The paper's figures as SVG, one file per figure, drawn from `reports/` files alone.

pub mod fig10;
pub mod fig11;
pub mod fig4;
pub mod fig6;
pub mod fig7;
pub mod fig8;
pub mod fig9;
pub mod fig_frontier;
pub mod fig_heatmap;
pub mod fig_ladder;
pub mod fig_training;

use std::path::Path;

use crate::data::channels::LEGS;
use crate::error::Result;
use crate::report::plot::{Series, LEG_COLOURS, TARGET};
use crate::results::{Part, Trace};

/// Target and prediction of leg `l` over the `part` samples of a trace, x in seconds.
pub fn leg_series(tr: &Trace, l: usize, part: Part) -> Vec<Series> {
    let idx = tr.indices(part);
    let pts = |a: &ndarray::Array2<f64>| idx.iter().map(|&i| (tr.t_s[i], a[[i, l]])).collect::<Vec<_>>();
    vec![
        Series { name: format!("{} target", LEGS[l]), colour: TARGET, points: pts(&tr.target) },
        Series { name: format!("{} estimated", LEGS[l]), colour: LEG_COLOURS[l], points: pts(&tr.pred) },
    ]
}

/// Test samples shown by the trace figures 8 and 9 (10 s at 50 ms, so each step stays visible;
/// the metrics cover the whole test set).
pub const VIEW_SAMPLES: usize = 200;

/// The first `n` points of each series.
pub fn head(mut series: Vec<Series>, n: usize) -> Vec<Series> {
    for s in &mut series {
        s.points.truncate(n);
    }
    series
}

/// Read a trace if its file exists.
pub fn trace(out: &Path, name: &str) -> Result<Option<Trace>> {
    let p = out.join("traces").join(name);
    if p.exists() { Trace::read(&p).map(Some) } else { Ok(None) }
}

/// Axis description of scaled GRFs.
pub const GRF_AXIS: &str = "GRF (normalised to training range, 1)";
/// Axis description of time.
pub const TIME_AXIS: &str = "time (s)";

#[cfg(test)]
mod tests {
    use crate::results::spikes::SpikeTrace;

    #[test]
    fn spike_figures_draw_from_a_trace() {
        let dir = std::env::temp_dir().join(format!("resbench-spike-figs-{}", std::process::id()));
        // a denser trace draws both figures
        let spikes: Vec<Vec<f64>> = (0..18).map(|i| (0..400).map(|k| 0.7 * k as f64 * (i + 3) as f64 % 6000.0).collect()).collect();
        let mut spikes = spikes;
        spikes.iter_mut().for_each(|s| s.sort_by(f64::total_cmp));
        let t = SpikeTrace::new(spikes, 14, (1..=100).map(|k| 60.0 * k as f64).collect(), 20.0, 60.0);
        super::fig6::draw(Some(&t), &dir.join("fig6.svg")).unwrap();
        super::fig7::draw(Some(&t), &dir.join("fig7.svg")).unwrap();
        let svg = std::fs::read_to_string(dir.join("fig7.svg")).unwrap();
        assert!(svg.contains("neuron 7") && svg.contains("time (ms)"));
        let rates = super::fig6::rates(&t);
        assert_eq!(rates.len(), 14);
        let _ = std::fs::remove_dir_all(dir);
    }
}
