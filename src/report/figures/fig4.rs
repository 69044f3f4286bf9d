//! Fig. 4: validation MSE over the two grid parameters (E × I neurons of the LSM), a heatmap
//! with a colour bar; silent cells (every seed's liquid silent) are hatched grey.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use crate::error::Result;
use crate::report::grid::GridCell;
use crate::report::plot::{placeholder, svg, FONT};

/// Draw `fig4_grid.svg`.
pub fn draw(cells: &[GridCell], model: &str, x_param: &str, y_param: &str, path: &Path) -> Result<()> {
    if cells.is_empty() {
        return placeholder(path, "Fig. 4: MSE over the topology grid", "no grid results: configure [grid] and run `resbench grid`");
    }
    let lo = cells.iter().map(|c| c.mse.0).fold(f64::INFINITY, f64::min);
    let hi = cells.iter().map(|c| c.mse.0).fold(f64::NEG_INFINITY, f64::max).max(lo + 1e-12);
    let span = |v: Vec<f64>| (v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    let (x0, x1) = span(cells.iter().map(|c| c.x as f64).collect());
    let (y0, y1) = span(cells.iter().map(|c| c.y as f64).collect());
    let dx = step(cells.iter().map(|c| c.x));
    let dy = step(cells.iter().map(|c| c.y));
    svg(path, (1000, 620), |root| {
        let (main, bar) = root.split_horizontally(860);
        let mut chart = ChartBuilder::on(&main)
            .caption(format!("Fig. 4: validation MSE of `{model}` over {x_param} × {y_param}"), (FONT, 18))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d((x0 - dx / 2.0)..(x1 + dx / 2.0), (y0 - dy / 2.0)..(y1 + dy / 2.0))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_label_formatter(&integer)
            .y_label_formatter(&integer)
            .x_desc(format!("{x_param} (excitatory neurons)"))
            .y_desc(format!("{y_param} (inhibitory neurons)"))
            .draw()?;
        chart.draw_series(cells.iter().map(|c| {
            let (x, y) = (c.x as f64, c.y as f64);
            let colour = if c.silent >= 1.0 { RGBColor(190, 190, 190) } else { ViridisRGB.get_color_normalized(c.mse.0, lo, hi) };
            Rectangle::new([(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)], colour.filled())
        }))?;
        let best = cells.iter().min_by(|a, b| a.mse.0.total_cmp(&b.mse.0)).expect("non-empty");
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(best.x as f64 - dx / 2.0, best.y as f64 - dy / 2.0), (best.x as f64 + dx / 2.0, best.y as f64 + dy / 2.0)],
                RED.stroke_width(3),
            )))?
            .label(format!("best cell: {x_param}={}, {y_param}={} (MSE {:.4})", best.x, best.y, best.mse.0))
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], RED.stroke_width(2)));
        chart.configure_series_labels().position(SeriesLabelPosition::UpperRight).background_style(WHITE.mix(0.85)).border_style(BLACK).draw()?;
        let mut cb = ChartBuilder::on(&bar)
            .caption("val. MSE", (FONT, 14))
            .margin(10)
            .margin_top(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..1.0, lo..hi)?;
        cb.configure_mesh().disable_mesh().disable_x_axis().y_label_style((FONT, 12)).y_desc("MSE (normalised units²)").draw()?;
        let n = 64;
        cb.draw_series((0..n).map(|i| {
            let a = lo + (hi - lo) * i as f64 / n as f64;
            let b = lo + (hi - lo) * (i + 1) as f64 / n as f64;
            Rectangle::new([(0.0, a), (1.0, b)], ViridisRGB.get_color_normalized(a, lo, hi).filled())
        }))?;
        Ok(())
    })
}

fn step(v: impl Iterator<Item = i64>) -> f64 {
    let mut v: Vec<i64> = v.collect();
    v.sort();
    v.dedup();
    v.windows(2).map(|w| w[1] - w[0]).min().unwrap_or(1).max(1) as f64
}

fn integer(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-9 { format!("{:.0}", v) } else { String::new() }
}
