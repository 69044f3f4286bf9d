//! Fig. 4: validation MSE over the two grid parameters (E × I neurons of the LSM), a heatmap
//! with a colour bar; silent cells (every seed's liquid silent) are hatched grey.
//!
//! The colour scale is logarithmic: cell colour = viridis((log MSE − log lo) / (log hi − log lo)),
//! so a few very bad cells (the smallest liquids) do not saturate the scale and hide the
//! structure among the good ones; the colour bar is a log axis with ticks at the decades (and
//! 2·, 5·10^k when the range spans less than a decade). Both grid axes are integer: ticks sit on
//! grid values only.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use crate::error::Result;
use crate::report::grid::GridCell;
use crate::report::plot::{log_ticks, placeholder, svg, tick_label, DESC_SIZE, FONT, LABEL_SIZE};

/// Colour of `v` on the log scale [lo, hi].
fn colour(v: f64, lo: f64, hi: f64) -> RGBColor {
    ViridisRGB.get_color_normalized(v.max(lo).log10(), lo.log10(), hi.log10())
}

/// Draw `fig4_grid.svg`.
pub fn draw(cells: &[GridCell], model: &str, x_param: &str, y_param: &str, path: &Path) -> Result<()> {
    if cells.is_empty() {
        return placeholder(path, "Fig. 4: MSE over the topology grid", "no grid results: configure [grid] and run `resbench grid`");
    }
    let positive = |v: f64| v.is_finite() && v > 0.0;
    let lo = cells.iter().map(|c| c.mse.0).filter(|v| positive(*v)).fold(f64::INFINITY, f64::min);
    let lo = if lo.is_finite() { lo } else { 1e-6 };
    let hi = cells.iter().map(|c| c.mse.0).filter(|v| positive(*v)).fold(f64::NEG_INFINITY, f64::max).max(lo * (1.0 + 1e-9));
    let span = |v: Vec<i64>| (v.iter().copied().min().unwrap_or(0), v.iter().copied().max().unwrap_or(0));
    let (x0, x1) = span(cells.iter().map(|c| c.x).collect());
    let (y0, y1) = span(cells.iter().map(|c| c.y).collect());
    let dx = step(cells.iter().map(|c| c.x));
    let dy = step(cells.iter().map(|c| c.y));
    let xt = grid_ticks(x0, x1, dx as i64, 10);
    let yt = grid_ticks(y0, y1, dy as i64, 10);
    let (x0, x1, y0, y1) = (x0 as f64, x1 as f64, y0 as f64, y1 as f64);
    svg(path, (1000, 620), |root| {
        let (main, bar) = root.split_horizontally(850);
        let mut chart = ChartBuilder::on(&main)
            .caption(format!("Fig. 4: validation MSE of `{model}` over {x_param} × {y_param} (log colour scale)"), (FONT, 18))
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(55)
            .build_cartesian_2d((x0 - dx / 2.0)..(x1 + dx / 2.0), (y0 - dy / 2.0)..(y1 + dy / 2.0))?;
        // Candidate ticks every grid step; only the grid values in `xt` / `yt` are labelled.
        let pick = |t: &[f64], v: f64| if t.iter().any(|g| (g - v).abs() < 1e-6) { format!("{v:.0}") } else { String::new() };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(((x1 - x0) / dx) as usize + 2)
            .y_labels(((y1 - y0) / dy) as usize + 2)
            .x_label_formatter(&|v| pick(&xt, *v))
            .y_label_formatter(&|v| pick(&yt, *v))
            .label_style((FONT, LABEL_SIZE))
            .axis_desc_style((FONT, DESC_SIZE))
            .x_desc(format!("{x_param} (excitatory neurons)"))
            .y_desc(format!("{y_param} (inhibitory neurons)"))
            .draw()?;
        chart.draw_series(cells.iter().map(|c| {
            let (x, y) = (c.x as f64, c.y as f64);
            let fill = if c.silent >= 1.0 || !positive(c.mse.0) { RGBColor(190, 190, 190) } else { colour(c.mse.0, lo, hi) };
            Rectangle::new([(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)], fill.filled())
        }))?;
        let best = cells.iter().min_by(|a, b| a.mse.0.total_cmp(&b.mse.0)).expect("non-empty");
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(best.x as f64 - dx / 2.0, best.y as f64 - dy / 2.0), (best.x as f64 + dx / 2.0, best.y as f64 + dy / 2.0)],
                RED.stroke_width(3),
            )))?
            .label(format!("best cell: {x_param}={}, {y_param}={} (MSE {:.4})", best.x, best.y, best.mse.0))
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], RED.stroke_width(2)));
        chart
            .configure_series_labels()
            .label_font((FONT, LABEL_SIZE))
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        let mut cb = ChartBuilder::on(&bar)
            .caption("val. MSE", (FONT, DESC_SIZE))
            .margin(10)
            .margin_top(40)
            .margin_bottom(55)
            .y_label_area_size(75)
            .build_cartesian_2d(0.0..1.0, (lo..hi).log_scale().with_key_points(log_ticks(lo, hi, &[])))?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_label_formatter(&tick_label)
            .label_style((FONT, LABEL_SIZE))
            .axis_desc_style((FONT, DESC_SIZE))
            .y_desc("MSE (normalised units², log)")
            .draw()?;
        let n = 64;
        let at = |i: usize| lo * (hi / lo).powf(i as f64 / n as f64);
        cb.draw_series((0..n).map(|i| Rectangle::new([(0.0, at(i)), (1.0, at(i + 1))], colour(at(i), lo, hi).filled())))?;
        Ok(())
    })
}

/// Grid values from, from + k·d, … ≤ to, with the smallest k giving at most `max` ticks.
fn grid_ticks(from: i64, to: i64, d: i64, max: usize) -> Vec<f64> {
    let n = ((to - from) / d.max(1)) as usize + 1;
    let k = n.div_ceil(max.max(1)).max(1) as i64;
    (0..).map(|i| from + i * k * d.max(1)).take_while(|&v| v <= to).map(|v| v as f64).collect()
}

fn step(v: impl Iterator<Item = i64>) -> f64 {
    let mut v: Vec<i64> = v.collect();
    v.sort();
    v.dedup();
    v.windows(2).map(|w| w[1] - w[0]).min().unwrap_or(1).max(1) as f64
}
