//! `fig_ladder.svg`: test MSE (log axis) of every model against the rung of the sensing ladder
//! (Table IV, docs/robot.md §8), one line per model with its band over the seeds (lowest to
//! highest seed), the paper's published flat-ground test MSE marked on the first rung when it
//! is the paper's conditions; a second panel gives the unseen-run MSE (trained on run 1, tested
//! on run 2). The x axis is the rung, labelled `k name`; the legend sits to the right of the
//! panels so it never covers a line; the figure model is drawn last and widest.

use std::path::Path;

use plotters::prelude::*;

use crate::error::Result;
use crate::report::plot::{log_ticks, placeholder, svg, tick_label, DESC_SIZE, FONT, LABEL_SIZE};
use crate::report::table4::{models, rungs, Cell, Scores};
use crate::results::PHASE_ONLY;

/// Line colours (Tableau 10, then darker variants), one per model in table order.
const COLOURS: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 70, 120),
    RGBColor(120, 60, 0),
];
const PHASE: RGBColor = RGBColor(60, 60, 60);
const PAPER: RGBColor = RGBColor(200, 0, 0);

/// Draw the figure; `paper_mse` is the paper's published test MSE for the first rung (when the
/// first rung is the paper's conditions), `fig_model` the model it belongs to.
pub fn draw(cells: &[Cell], paper_mse: Option<f64>, fig_model: &str, path: &Path) -> Result<()> {
    if cells.is_empty() {
        return placeholder(path, "Sensing ladder", "no ladder results: configure [[ladder]] and run `resbench reproduce`");
    }
    let ms = models(cells);
    let rs = rungs(cells);
    let labels: Vec<String> = rs.iter().map(|(k, r)| format!("{k} {r}")).collect();
    let n = rs.len();
    let legend_w = 420u32;
    svg(path, (1500 + legend_w, 1300), |root| {
        let (plots, legend) = root.split_horizontally(1500);
        let panels = plots.split_evenly((2, 1));
        type Pick = fn(&Cell) -> Scores;
        let parts: [(&str, Pick); 2] = [
            ("test MSE on run 1's test part (log)", |c| c.test),
            ("unseen-run MSE: trained on run 1, tested on run 2 (log)", |c| c.unseen),
        ];
        for (pi, (desc, pick)) in parts.iter().enumerate() {
            let vals = cells.iter().map(|c| pick(c)).flat_map(|s| [s.mse_range.0, s.mse_range.1]).chain(paper_mse.filter(|_| pi == 0));
            let (lo, hi) = vals.filter(|v| v.is_finite() && *v > 0.0).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
            let (y0, y1) = if lo.is_finite() { (lo / 1.3, hi * 1.3) } else { (1e-3, 1e-1) };
            let yt = log_ticks(y0, y1, &[]);
            let mut chart = ChartBuilder::on(&panels[pi])
                .caption(
                    if pi == 0 { "Sensing ladder: test MSE per rung (each rung adds one physical effect)" } else { "Sensing ladder: unseen-run MSE per rung" },
                    (FONT, 20),
                )
                .margin(15)
                .x_label_area_size(50)
                .y_label_area_size(80)
                .build_cartesian_2d(-0.3f64..(n as f64 - 0.7), (y0..y1).log_scale().with_key_points(yt))?;
            chart
                .configure_mesh()
                .x_labels(n)
                .x_label_formatter(&|x: &f64| {
                    let k = x.round();
                    if (x - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < labels.len() { labels[k as usize].clone() } else { String::new() }
                })
                .x_label_style((FONT, LABEL_SIZE + 1))
                .light_line_style(WHITE.mix(0.0))
                .y_label_formatter(&tick_label)
                .x_desc("rung of the ladder (cumulative: each adds its effect to all above)")
                .y_desc(*desc)
                .label_style((FONT, LABEL_SIZE))
                .axis_desc_style((FONT, DESC_SIZE))
                .draw()?;
            // the figure model last, so that a model with the same numbers (its RLS twin) does
            // not hide it
            let mut order: Vec<(usize, &&str)> = ms.iter().enumerate().collect();
            order.sort_by_key(|(_, m)| **m == fig_model);
            for (mi, m) in order {
                let colour = if *m == PHASE_ONLY { PHASE } else { COLOURS[mi % COLOURS.len()] };
                let mine: Vec<(f64, Scores)> =
                    rs.iter().enumerate().filter_map(|(x, (_, r))| cells.iter().find(|c| c.model == *m && c.rung == *r).map(|c| (x as f64, pick(c)))).filter(|(_, s)| s.seeds > 0).collect();
                // the seed band: lowest to highest seed's MSE
                let band: Vec<(f64, f64)> = mine.iter().map(|(x, s)| (*x, s.mse_range.1)).chain(mine.iter().rev().map(|(x, s)| (*x, s.mse_range.0))).collect();
                chart.draw_series(std::iter::once(Polygon::new(band, colour.mix(0.12).filled())))?;
                let line: Vec<(f64, f64)> = mine.iter().map(|(x, s)| (*x, s.mse.0)).collect();
                let style = if *m == PHASE_ONLY { colour.stroke_width(2) } else if *m == fig_model { colour.stroke_width(4) } else { colour.stroke_width(3) };
                if *m == PHASE_ONLY {
                    chart.draw_series(DashedLineSeries::new(line.clone(), 10, 6, style))?;
                } else {
                    chart.draw_series(LineSeries::new(line.clone(), style))?;
                }
                chart.draw_series(line.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
            }
            if let (0, Some(p)) = (pi, paper_mse) {
                chart.draw_series(std::iter::once(TriangleMarker::new((0.0, p), 11, PAPER.filled())))?;
                chart.draw_series(std::iter::once(Text::new(format!("  paper: {p}"), (0.05, p), (FONT, 15).into_font().color(&PAPER))))?;
            }
        }
        // the legend, beside the panels
        let mut y = 60;
        legend.draw(&Text::new("models (line: mean over seeds;", (10, y - 35), (FONT, 16)))?;
        legend.draw(&Text::new("band: lowest to highest seed)", (10, y - 15), (FONT, 16)))?;
        for (mi, m) in ms.iter().enumerate() {
            let colour = if *m == PHASE_ONLY { PHASE } else { COLOURS[mi % COLOURS.len()] };
            legend.draw(&Rectangle::new([(10, y + 6), (40, y + 14)], colour.filled()))?;
            let name = if *m == fig_model { format!("{m} (the paper's network)") } else { m.to_string() };
            legend.draw(&Text::new(name, (50, y), (FONT, 17)))?;
            y += 30;
        }
        if let Some(p) = paper_mse {
            legend.draw(&TriangleMarker::new((25, y + 10), 9, PAPER.filled()))?;
            legend.draw(&Text::new(format!("the paper's Table I flat test MSE ({p})"), (50, y), (FONT, 17)))?;
        }
        Ok(())
    })
}
