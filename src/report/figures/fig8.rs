//! Fig. 8: predicted vs target GRF of the four legs on flat terrain (test set), from the figure
//! model's clean flat trace (the first `VIEW_SAMPLES` test samples).

use std::path::Path;

use crate::data::channels::LEGS;
use crate::error::Result;
use crate::report::plot::{line_panel, placeholder, svg};
use crate::results::Part;
use crate::scenario::Scenario;

use super::{head, leg_series, trace, GRF_AXIS, TIME_AXIS, VIEW_SAMPLES};

/// Draw `fig8_flat.svg` from `<out>/traces/<model>_<terrain>_clean.csv`.
pub fn draw(out: &Path, model: &str, terrain: &str, path: &Path) -> Result<()> {
    let name = crate::results::traces::trace_name(model, terrain, &Scenario::Clean);
    let Some(tr) = trace(out, &name)? else {
        return placeholder(path, "Fig. 8: predicted vs target GRF", &format!("trace {name} missing: run `resbench reproduce`"));
    };
    svg(path, (1200, 800), |root| {
        for (l, area) in root.split_evenly((2, 2)).iter().enumerate() {
            let cap = format!("{} leg, {terrain} terrain, first {VIEW_SAMPLES} test samples ({model})", LEGS[l]);
            line_panel(area, &cap, TIME_AXIS, GRF_AXIS, &head(leg_series(&tr, l, Part::Test), VIEW_SAMPLES), None)?;
        }
        Ok(())
    })
}
