//! Fig. 11: a leg's sensors faulty over a window of test samples (FR, 200–800 in the paper):
//! target vs estimated GRF of the faulty leg and of HL, the window shaded.

use std::path::Path;

use crate::data::channels::Leg;
use crate::error::Result;
use crate::report::plot::{line_panel, placeholder, svg};
use crate::results::Part;
use crate::scenario::Scenario;

use super::{leg_series, trace, GRF_AXIS, TIME_AXIS};

/// Draw `fig11_fault_window.svg` for the window scenario.
pub fn draw(out: &Path, model: &str, terrain: &str, window: Option<&Scenario>, path: &Path) -> Result<()> {
    let tr = match window {
        Some(s) => trace(out, &crate::results::traces::trace_name(model, terrain, s))?,
        None => None,
    };
    let (Some(tr), Some(Scenario::Window(leg, a, b))) = (tr, window) else {
        return placeholder(path, "Fig. 11: fault window", "no window scenario trace: set [scenarios.window] and run `resbench reproduce`");
    };
    let test = tr.indices(Part::Test);
    let faulty: Vec<usize> = test.iter().copied().filter(|&i| tr.faulty[i]).collect();
    let shade = match (faulty.first(), faulty.last()) {
        (Some(&s), Some(&e)) => Some((tr.t_s[s], tr.t_s[e])),
        _ => None,
    };
    let legs = if *leg == Leg::HL { vec![Leg::HL, Leg::FR] } else { vec![*leg, Leg::HL] };
    svg(path, (1200, 800), |root| {
        for (area, l) in root.split_evenly((2, 1)).iter().zip(&legs) {
            let cap = format!("{} leg, {} sensors faulty over test samples {a}–{b} ({model}, {terrain})", l.name(), leg.name());
            line_panel(area, &cap, TIME_AXIS, GRF_AXIS, &leg_series(&tr, l.index(), Part::Test), shade)?;
        }
        Ok(())
    })
}
