//! Shared plotting helpers (plotters, SVG backend only: text is rendered by the viewer, no font
//! libraries). Every figure is drawn into a string and written atomically.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};

/// A drawing area of an SVG figure.
pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
/// Result of drawing (plotters' errors are boxed, then reported with the file name).
pub type Draw = std::result::Result<(), Box<dyn std::error::Error>>;

/// Colour of each leg, in data order FR, HR, FL, HL.
pub const LEG_COLOURS: [RGBColor; 4] = [RGBColor(214, 39, 40), RGBColor(31, 119, 180), RGBColor(44, 160, 44), RGBColor(148, 103, 189)];
/// Target traces.
pub const TARGET: RGBColor = RGBColor(20, 20, 20);
/// Caption and label font.
pub const FONT: &str = "sans-serif";
/// Size of tick labels (every axis, colour bars included).
pub const LABEL_SIZE: u32 = 14;
/// Size of axis descriptions.
pub const DESC_SIZE: u32 = 15;

/// Ticks of a log axis over [lo, hi] (lo > 0): the `marks` first (e.g. the budgets), then the
/// decades 10^k, then 2·10^k and 5·10^k while fewer than three ticks are in range; a tick closer
/// than 1/9 of the axis (in log10) to one already kept is dropped, so labels never run together.
pub fn log_ticks(lo: f64, hi: f64, marks: &[f64]) -> Vec<f64> {
    if !(lo > 0.0 && hi > lo && lo.is_finite() && hi.is_finite()) {
        return vec![];
    }
    let (a, b) = (lo.log10(), hi.log10());
    let gap = (b - a) / 9.0;
    let decades: Vec<f64> = (a.floor() as i32..=b.ceil() as i32).map(|k| 10f64.powi(k)).collect();
    let inside = |v: f64| v >= lo && v <= hi;
    let mut cands: Vec<f64> = marks.iter().copied().filter(|&v| inside(v)).collect();
    cands.extend(decades.iter().copied().filter(|&v| inside(v)));
    if cands.len() < 3 {
        for m in [2.0, 5.0, 3.0] {
            cands.extend(decades.iter().map(|d| m * d / 10.0).chain(decades.iter().map(|d| m * d)).filter(|&v| inside(v)));
        }
    }
    let mut kept: Vec<f64> = vec![];
    for v in cands {
        if kept.iter().all(|k| (k.log10() - v.log10()).abs() >= gap) {
            kept.push(v);
        }
    }
    kept.sort_by(f64::total_cmp);
    kept
}

/// A tick label: integers as integers below 10⁵ ("18", "1000"), everything else in short
/// scientific notation ("2e-3", "1.5e5").
pub fn tick_label(v: &f64) -> String {
    let v = *v;
    if (1.0..1e5).contains(&v) && (v - v.round()).abs() < 1e-9 * v.max(1.0) {
        format!("{:.0}", v)
    } else {
        let s = format!("{:.1e}", v);
        s.replace(".0e", "e")
    }
}

/// `n` evenly spread integers from `lo` to `hi` (both included when they fit): ticks of an
/// integer axis.
pub fn integer_ticks(lo: i64, hi: i64, n: usize) -> Vec<i64> {
    if hi < lo {
        return vec![];
    }
    let span = (hi - lo) as f64;
    let raw = span / n.max(1) as f64;
    let step = [1i64, 2, 5, 10, 20, 25, 50, 100, 200, 250, 500, 1000].into_iter().find(|&s| s as f64 >= raw).unwrap_or(raw.ceil() as i64).max(1);
    let first = lo.div_euclid(step) * step;
    (0..).map(|k| first + k * step).take_while(|&v| v <= hi).filter(|&v| v >= lo).collect()
}

/// Draw an SVG of `size` pixels into `path` (atomically).
pub fn svg(path: &Path, size: (u32, u32), draw: impl FnOnce(&Area) -> Draw) -> Result<()> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, size).into_drawing_area();
        let r = root.fill(&WHITE).map_err(|e| e.into()).and_then(|_| draw(&root)).and_then(|_| root.present().map_err(|e| e.into()));
        r.map_err(|e| Error::data(path, format!("cannot draw the figure: {e}")))?;
    }
    crate::atomic_file::write(path, buf.as_bytes())
}

/// One line of a line panel.
pub struct Series {
    pub name: String,
    pub colour: RGBColor,
    pub points: Vec<(f64, f64)>,
}

/// `(lo, hi)` of values with 5 % padding (a unit range if empty or constant).
pub fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 };
    (lo - pad, hi + pad)
}

/// A line chart with a caption, axis descriptions, a legend and an optional shaded x window.
pub fn line_panel(area: &Area, caption: &str, x_desc: &str, y_desc: &str, series: &[Series], shade: Option<(f64, f64)>) -> Draw {
    let (x0, x1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let (y0, y1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FONT, LABEL_SIZE))
        .axis_desc_style((FONT, DESC_SIZE))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    if let Some((a, b)) = shade {
        chart
            .draw_series(std::iter::once(Rectangle::new([(a, y0), (b, y1)], RGBColor(120, 200, 120).mix(0.25).filled())))?
            .label("fault window")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], RGBColor(120, 200, 120).mix(0.4).filled()));
    }
    for s in series {
        let c = s.colour;
        chart
            .draw_series(LineSeries::new(s.points.iter().copied(), c.stroke_width(1)))?
            .label(s.name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
    }
    chart.configure_series_labels().position(SeriesLabelPosition::UpperRight).background_style(WHITE.mix(0.85)).border_style(BLACK).draw()?;
    Ok(())
}

/// A figure that cannot be drawn yet: a framed note saying why (so every output file exists).
pub fn placeholder(path: &Path, title: &str, why: &str) -> Result<()> {
    svg(path, (800, 300), |root| {
        root.draw(&Rectangle::new([(5, 5), (795, 295)], BLACK.stroke_width(1)))?;
        root.draw(&Text::new(title.to_string(), (20, 40), (FONT, 22)))?;
        for (i, line) in why.split('\n').enumerate() {
            root.draw(&Text::new(line.to_string(), (20, 90 + 28 * i as i32), (FONT, 16)))?;
        }
        Ok(())
    })
}
