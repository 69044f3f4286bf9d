//! The paper's figures as SVG, one file per figure, drawn from `reports/` files alone.

pub mod fig10;
pub mod fig11;
pub mod fig4;
pub mod fig6;
pub mod fig7;
pub mod fig8;
pub mod fig9;
pub mod fig_frontier;

use std::path::Path;

use crate::data::channels::LEGS;
use crate::error::Result;
use crate::report::plot::{Series, LEG_COLOURS, TARGET};
use crate::report::traces::Trace;

/// Target and prediction of leg `l` over the `part` samples of a trace, x in seconds.
pub fn leg_series(tr: &Trace, l: usize, part: &str) -> Vec<Series> {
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
