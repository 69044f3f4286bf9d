//! Fig. 10: with one leg's sensors faulty (FR in the paper), (a) MSE and (b) R of each leg in
//! training (Tr), test (Te) and test with the fault (F); bars are means over seeds, whiskers ±1 std.

use std::path::Path;

use plotters::prelude::*;

use crate::data::channels::LEGS;
use crate::error::Result;
use crate::report::plot::{placeholder, svg, FONT};
use crate::report::table2::FaultCell;

const PARTS: [(&str, &str, RGBColor); 3] =
    [("train", "Tr", RGBColor(31, 119, 180)), ("test", "Te", RGBColor(255, 127, 14)), ("fault", "F", RGBColor(214, 39, 40))];

/// Draw `fig10_fault.svg` from the Table II cells of `model` with `scenario` as the fault.
pub fn draw(cells: &[FaultCell], model: &str, scenario: &str, path: &Path) -> Result<()> {
    let get = |part: &str, leg: &str| {
        cells.iter().find(|c| {
            c.cell.model == model && c.cell.part == part && c.cell.leg == leg && (if part == "fault" { c.scenario == scenario } else { c.scenario == "clean" })
        })
    };
    if get("fault", "FR").is_none() || get("test", "FR").is_none() {
        return placeholder(path, "Fig. 10: fault MSE and R", &format!("no `{scenario}` results for `{model}`: run `resbench reproduce`"));
    }
    svg(path, (1200, 500), |root| {
        let panels = root.split_evenly((1, 2));
        for (k, area) in panels.iter().enumerate() {
            let val = |c: &FaultCell| if k == 0 { c.cell.mse } else { c.cell.r };
            let top = LEGS
                .iter()
                .flat_map(|l| PARTS.iter().filter_map(move |p| get(p.0, l)))
                .map(|c| val(c).0 + val(c).1)
                .fold(0.0f64, f64::max);
            let y_hi = if k == 0 { top * 1.3 + 1e-9 } else { 1.35 };
            let y_lo = if k == 0 {
                0.0
            } else {
                LEGS.iter().flat_map(|l| PARTS.iter().filter_map(move |p| get(p.0, l))).map(|c| val(c).0 - val(c).1).fold(0.0f64, f64::min)
            };
            let (cap, desc) = if k == 0 { ("(a) MSE", "MSE (normalised units²)") } else { ("(b) correlation coefficient R", "R (1)") };
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{cap}: {model}, {scenario}"), (FONT, 18))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(-0.5f64..3.5f64, y_lo..y_hi)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(4)
                .x_label_formatter(&|x| LEGS.get(x.round() as usize).filter(|_| (x - x.round()).abs() < 1e-6).map(|s| s.to_string()).unwrap_or_default())
                .x_desc("leg")
                .y_desc(desc)
                .draw()?;
            for (j, (part, short, colour)) in PARTS.iter().enumerate() {
                let w = 0.25;
                let bars: Vec<(f64, (f64, f64))> =
                    (0..4).filter_map(|l| get(part, LEGS[l]).map(|c| (l as f64 + (j as f64 - 1.0) * w, val(c)))).collect();
                chart
                    .draw_series(bars.iter().map(|&(x, (m, _))| Rectangle::new([(x - w / 2.0, 0.0), (x + w / 2.0, m)], colour.filled())))?
                    .label(*short)
                    .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], colour.filled()));
                chart.draw_series(bars.iter().map(|&(x, (m, s))| PathElement::new(vec![(x, m - s), (x, m + s)], BLACK.stroke_width(1))))?;
            }
            chart.configure_series_labels().position(SeriesLabelPosition::UpperLeft).background_style(WHITE.mix(0.85)).border_style(BLACK).draw()?;
        }
        Ok(())
    })
}
