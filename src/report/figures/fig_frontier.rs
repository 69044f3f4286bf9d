//! `fig_frontier.svg`: test MSE (log) of every searched model's winner against neurons,
//! trainable parameters, operations per sample and estimated energy per estimate
//! ([`crate::report::energy`]) (log axes), one row of panels per dataset, with a line for each
//! `[frontier] sized` model (run at every budget with its configured parameters),
//! (neurons = the budget: the LSM's liquid n_exc + n_inh, the ESN's units; the LSM's 12 encoder
//! neurons are in `frontier.csv`'s `neurons` column), with the paper's LSM (triangle) and the baseline (dashed line: it has no neurons) marked.
//!
//! Log axes carry ticks at the decades and, on the neuron axis, at the budgets
//! ([`crate::report::plot::log_ticks`]); integers print as integers. Legend entries say what a
//! line is (the best spiking or rate reservoir found per budget), with the config name after it.

use std::path::Path;

use plotters::prelude::*;

use crate::error::Result;
use crate::report::frontier::{Frontier, Point};
use crate::report::plot::{log_ticks, placeholder, svg, tick_label, DESC_SIZE, FONT, LABEL_SIZE};
use crate::results::Role;

const COLOURS: [RGBColor; 4] = [RGBColor(214, 39, 40), RGBColor(31, 119, 180), RGBColor(44, 160, 44), RGBColor(148, 103, 189)];
const PAPER: RGBColor = RGBColor(255, 127, 14);
/// Baselines without neurons: dashed lines in these colours, in config order.
const BASES: [RGBColor; 3] = [RGBColor(90, 90, 90), RGBColor(140, 86, 75), RGBColor(23, 190, 207)];

type Axis = (&'static str, fn(&Point) -> f64);
const AXES: [Axis; 4] = [
    ("neurons (LSM liquid / ESN units / GRU hidden)", |p| p.budget as f64),
    ("trainable parameters", |p| p.trainable as f64),
    ("operations per sample", |p| p.ops_per_sample),
    ("estimated energy per estimate (nJ)", |p| p.energy_nj),
];

fn span(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v.filter(|v| v.is_finite() && *v > 0.0).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (1.0, 10.0);
    }
    (lo / 1.5, hi * 1.5)
}

/// Draw the figure (a placeholder when there are no frontier points).
pub fn draw(f: &Frontier, path: &Path) -> Result<()> {
    let mut datasets: Vec<&str> = f.points.iter().map(|p| p.dataset.as_str()).collect();
    datasets.dedup();
    if datasets.is_empty() {
        return placeholder(path, "Accuracy–efficiency frontier", "no frontier results: configure [frontier] and run `resbench reproduce` or `resbench search`");
    }
    // one line per searched model, then per `sized` model (run at every budget unsearched)
    let lined = |r: Role| r == Role::Search || r == Role::Sized;
    let mut models: Vec<(Role, &str, bool)> = f.points.iter().filter(|p| lined(p.role)).map(|p| (p.role, p.model.as_str(), p.spiking)).collect();
    models.sort_by(|a, b| (a.0 != Role::Search, a.1).cmp(&(b.0 != Role::Search, b.1)));
    models.dedup();
    let budgets: Vec<f64> = {
        let mut b: Vec<f64> = f.points.iter().filter(|p| p.role == Role::Search).map(|p| p.budget as f64).collect();
        b.sort_by(f64::total_cmp);
        b.dedup();
        b
    };
    svg(path, (2000, 420 * datasets.len() as u32), |root| {
        let rows = root.split_evenly((datasets.len(), AXES.len()));
        for (di, d) in datasets.iter().enumerate() {
            let pts: Vec<&Point> = f.points.iter().filter(|p| p.dataset == *d).collect();
            let (y0, y1) = span(pts.iter().map(|p| p.test_mse.0));
            // headroom for the legend (upper right, five lines ≈ 40 % of the panel): the data
            // keep the lower 60 % of the log axis
            let y1 = y1 * (y1 / y0).powf(0.7);
            for (ai, (desc, x)) in AXES.iter().enumerate() {
                let (x0, x1) = span(pts.iter().map(|p| x(p)));
                let xt = log_ticks(x0, x1, if ai == 0 { &budgets[..] } else { &[] });
                let yt = log_ticks(y0, y1, &[]);
                let mut chart = ChartBuilder::on(&rows[di * AXES.len() + ai])
                    .caption(format!("{d}: test MSE vs {desc}"), (FONT, 16))
                    .margin(10)
                    .x_label_area_size(40)
                    .y_label_area_size(65)
                    .build_cartesian_2d((x0..x1).log_scale().with_key_points(xt), (y0..y1).log_scale().with_key_points(yt))?;
                chart
                    .configure_mesh()
                    .x_desc(*desc)
                    .y_desc("test MSE (normalised units²)")
                    .x_label_formatter(&tick_label)
                    .y_label_formatter(&tick_label)
                    .label_style((FONT, LABEL_SIZE))
                    .axis_desc_style((FONT, DESC_SIZE))
                    .draw()?;
                for (mi, (role, m, spiking)) in models.iter().enumerate() {
                    let c = COLOURS[mi % COLOURS.len()];
                    let mut line: Vec<(f64, f64)> =
                        pts.iter().filter(|p| p.role == *role && p.model == *m).map(|p| (x(p), p.test_mse.0)).filter(|p| p.0 > 0.0).collect();
                    line.sort_by(|a, b| a.0.total_cmp(&b.0));
                    let label = if *role == Role::Sized {
                        format!("`{m}` at every budget, not searched")
                    } else {
                        format!("best {} reservoir per budget (`{m}` search)", if *spiking { "spiking" } else { "rate" })
                    };
                    chart
                        .draw_series(LineSeries::new(line.clone(), c.stroke_width(2)))?
                        .label(label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
                    chart.draw_series(line.iter().map(|&p| Circle::new(p, 4, c.filled())))?;
                }
                for p in pts.iter().filter(|p| p.role == Role::Paper && x(p) > 0.0) {
                    chart
                        .draw_series(std::iter::once(TriangleMarker::new((x(p), p.test_mse.0), 9, PAPER.filled())))?
                        .label(format!("the paper's network (`{}`)", p.model))
                        .legend(|(x, y)| TriangleMarker::new((x + 9, y), 6, PAPER.filled()));
                }
                for (bi, p) in pts.iter().filter(|p| p.role == Role::Baseline).enumerate() {
                    let base = BASES[bi % BASES.len()];
                    let y = p.test_mse.0;
                    chart
                        .draw_series(DashedLineSeries::new(vec![(x0, y), (x1, y)], 8, 5, base.stroke_width(2)))?
                        .label(format!("baseline without neurons (`{}`)", p.model))
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], base.stroke_width(2)));
                    if x(p) > 0.0 {
                        chart.draw_series(std::iter::once(Cross::new((x(p), y), 6, base.stroke_width(2))))?;
                    }
                }
                chart.configure_series_labels().position(SeriesLabelPosition::UpperRight).background_style(WHITE.mix(0.85)).border_style(BLACK).draw()?;
            }
        }
        Ok(())
    })
}
