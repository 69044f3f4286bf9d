//! Fig. 9: the FL leg's predicted vs target GRF on the sloped terrains (test set), one panel
//! per terrain other than the fault terrain (downhill and uphill in the paper).

use std::path::Path;

use crate::data::channels::Leg;
use crate::error::Result;
use crate::report::plot::{line_panel, placeholder, svg};
use crate::results::Part;
use crate::scenario::Scenario;

use super::{head, leg_series, trace, GRF_AXIS, TIME_AXIS, VIEW_SAMPLES};

/// Draw `fig9_slopes.svg` for `terrains`.
pub fn draw(out: &Path, model: &str, terrains: &[String], path: &Path) -> Result<()> {
    let mut traces = vec![];
    for t in terrains {
        if let Some(tr) = trace(out, &crate::results::traces::trace_name(model, t, &Scenario::Clean))? {
            traces.push((t.clone(), tr));
        }
    }
    if traces.is_empty() {
        return placeholder(path, "Fig. 9: FL leg on slopes", "no downhill/uphill traces: run `resbench reproduce`");
    }
    let fl = Leg::FL.index();
    svg(path, (1200, 420 * traces.len() as u32), |root| {
        for (area, (t, tr)) in root.split_evenly((traces.len(), 1)).iter().zip(&traces) {
            line_panel(
                area,
                &format!("FL leg, {t} terrain, first {VIEW_SAMPLES} test samples ({model})"),
                TIME_AXIS,
                GRF_AXIS,
                &head(leg_series(tr, fl, Part::Test), VIEW_SAMPLES),
                None,
            )?;
        }
        Ok(())
    })
}
