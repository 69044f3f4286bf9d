//! The scaling figure: CPU time per biological second vs network size, one line per simulator
//! and network family, from the CSV `scripts/peers/scaling.py` writes (`docs/perf/scaling.csv`).
//!
//! Each row is one measured run: `tool, kind, neurons, synapses, noise_events, bio_s, cpu_s,
//! spikes, load1, check`. The plotted value is the cost of simulating one second of network
//! time,
//!
//! ```text
//! y = cpu_s / bio_s        (CPU seconds per biological second; < 1 is faster than real time)
//! ```
//!
//! against `neurons` on log–log axes (a straight line of slope 1 is cost ∝ N). The CSV is
//! read through `crate::csv_io` (quoted fields allowed); a bad row is an error naming the file,
//! row and column.

use std::path::Path;

use plotters::prelude::*;

use super::plot::{log_ticks, svg, tick_label, DESC_SIZE, FONT, LABEL_SIZE};
use crate::csv_io::{Rows, Trim};
use crate::error::{Error, Result};

/// The columns of the scaling CSV, in order.
pub const COLUMNS: [&str; 10] = ["tool", "kind", "neurons", "synapses", "noise_events", "bio_s", "cpu_s", "spikes", "load1", "check"];

/// One measured run.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub tool: String,
    pub kind: String,
    pub neurons: u64,
    pub synapses: u64,
    pub bio_s: f64,
    pub cpu_s: f64,
    pub spikes: u64,
    /// 1-minute load average just before the run.
    pub load1: f64,
    pub check: String,
}

impl Point {
    /// CPU seconds per biological second.
    pub fn cpu_per_bio_s(&self) -> f64 {
        self.cpu_s / self.bio_s
    }
}

/// A scaling row as the file holds it (deserialised by position, `crate::csv_io`).
#[derive(serde::Deserialize)]
struct Record {
    tool: String,
    kind: String,
    neurons: u64,
    synapses: u64,
    _noise_events: u64,
    bio_s: f64,
    cpu_s: f64,
    spikes: u64,
    load1: f64,
    check: String,
}

/// Parse the scaling CSV text (`file` names it in errors).
pub fn parse(file: &Path, text: &str) -> Result<Vec<Point>> {
    let mut rows = Rows::from_bytes(file, text.as_bytes().to_vec(), Trim::None)?;
    rows.expect_header(&COLUMNS)?;
    let mut out = vec![];
    while let Some((row, r)) = rows.next::<Record>()? {
        let real = |c: usize, v: f64, min_exclusive: f64| -> Result<f64> {
            if v.is_finite() && v > min_exclusive { Ok(v) } else { Err(rows.cell(row, c, format!("`{v}` is not a finite number > {min_exclusive}"))) }
        };
        let p = Point {
            bio_s: real(5, r.bio_s, 0.0)?,
            cpu_s: real(6, r.cpu_s, 0.0)?,
            load1: real(8, r.load1, -1e-12)?,
            tool: r.tool,
            kind: r.kind,
            neurons: r.neurons,
            synapses: r.synapses,
            spikes: r.spikes,
            check: r.check,
        };
        if p.tool.is_empty() || p.kind.is_empty() {
            return Err(Error::data(file, format!("row {row}: fields `tool` and `kind` must not be empty")));
        }
        if p.neurons == 0 {
            return Err(rows.cell(row, 2, "0, expected ≥ 1"));
        }
        out.push(p);
    }
    if out.is_empty() {
        return Err(Error::data(file, "no data rows"));
    }
    Ok(out)
}

/// Read and parse the scaling CSV at `path`.
pub fn read(path: &Path) -> Result<Vec<Point>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse(path, &text)
}

/// The lines of the figure: one per (tool, kind) in order of first appearance, points sorted by
/// neurons, y = CPU s per biological s.
pub fn series(points: &[Point]) -> Vec<(String, Vec<(f64, f64)>)> {
    let mut out: Vec<(String, Vec<(f64, f64)>)> = vec![];
    let kinds: Vec<&str> = points.iter().map(|p| p.kind.as_str()).collect();
    let one_kind = kinds.windows(2).all(|w| w[0] == w[1]);
    for p in points {
        let name = if one_kind { p.tool.clone() } else { format!("{} ({})", p.tool, p.kind) };
        let xy = (p.neurons as f64, p.cpu_per_bio_s());
        match out.iter_mut().find(|(n, _)| *n == name) {
            Some((_, v)) => v.push(xy),
            None => out.push((name, vec![xy])),
        }
    }
    for (_, v) in &mut out {
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out
}

const COLOURS: [RGBColor; 6] =
    [RGBColor(214, 39, 40), RGBColor(31, 119, 180), RGBColor(44, 160, 44), RGBColor(148, 103, 189), RGBColor(255, 127, 14), RGBColor(23, 190, 207)];

/// Draw the figure into `out` (SVG): log–log, labelled axes with units, a legend, and the
/// real-time line y = 1 when it falls inside the plotted range.
pub fn draw(points: &[Point], out: &Path) -> Result<()> {
    let lines = series(points);
    let span = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v.fold((f64::INFINITY, 0f64), |(a, b), x| (a.min(x), b.max(x)));
        (lo / 1.5, hi * 1.5)
    };
    let (x0, x1) = span(&mut lines.iter().flat_map(|l| l.1.iter().map(|p| p.0)));
    let (y0, y1) = span(&mut lines.iter().flat_map(|l| l.1.iter().map(|p| p.1)));
    // headroom for the legend in the upper left
    let y1 = y1 * (y1 / y0).powf(0.3);
    let loads: Vec<f64> = points.iter().map(|p| p.load1).collect();
    let (lmin, lmax) = loads.iter().fold((f64::INFINITY, 0f64), |(a, b), &x| (a.min(x), b.max(x)));
    let caption = format!("CPU time per biological second vs network size (1-min load {lmin:.1}–{lmax:.1})");
    svg(out, (900, 600), |root| {
        let xt = log_ticks(x0, x1, &[]);
        let yt = log_ticks(y0, y1, &[1.0]);
        let mut chart = ChartBuilder::on(root)
            .caption(caption, (FONT, 18))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d((x0..x1).log_scale().with_key_points(xt), (y0..y1).log_scale().with_key_points(yt))?;
        chart
            .configure_mesh()
            .x_desc("network size (neurons, encoders included)")
            .y_desc("CPU time per biological second (s/s)")
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .label_style((FONT, LABEL_SIZE))
            .axis_desc_style((FONT, DESC_SIZE))
            .draw()?;
        if y0 < 1.0 && 1.0 < y1 {
            let grey = RGBColor(120, 120, 120);
            chart
                .draw_series(DashedLineSeries::new(vec![(x0, 1.0), (x1, 1.0)], 8, 5, grey.stroke_width(1)))?
                .label("real time (1 s CPU per s)")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], grey.stroke_width(1)));
        }
        for (i, (name, pts)) in lines.iter().enumerate() {
            let c = COLOURS[i % COLOURS.len()];
            chart
                .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))?
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))?;
        }
        chart.configure_series_labels().position(SeriesLabelPosition::UpperLeft).background_style(WHITE.mix(0.85)).border_style(BLACK).draw()?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "tool,kind,neurons,synapses,noise_events,bio_s,cpu_s,spikes,load1,check";

    #[test]
    fn series_are_cpu_over_bio_sorted_by_size() {
        let text = format!(
            "{HEAD}\nA,lsm,1000,3000,10,2.0,0.5,7,1.5,x\nA,lsm,30,66,5,10.0,0.01,3,1.0,x\nB,lsm,30,66,5,4.0,2.0,3,0.5,y\n"
        );
        let pts = parse(Path::new("s.csv"), &text).unwrap();
        let s = series(&pts);
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].0, "A");
        assert_eq!(s[0].1, vec![(30.0, 0.001), (1000.0, 0.25)]);
        assert_eq!(s[1].1, vec![(30.0, 0.5)]);
        // two kinds: the legend names them
        let text2 = format!("{text}A,lif,135,648,0,1.0,1.0,1,1.0,z\n");
        let names: Vec<String> = series(&parse(Path::new("s.csv"), &text2).unwrap()).into_iter().map(|l| l.0).collect();
        assert_eq!(names, ["A (lsm)", "B (lsm)", "A (lif)"]);
    }

    #[test]
    fn bad_rows_name_file_row_and_field() {
        let e = parse(Path::new("s.csv"), &format!("{HEAD}\nA,lsm,30,66,5,0,0.5,7,1.5,x\n")).unwrap_err().to_string();
        assert!(e.contains("s.csv") && e.contains("row 2") && e.contains("bio_s"), "{e}");
        let e = parse(Path::new("s.csv"), &format!("{HEAD}\nA,lsm,30,66,5,1,0.5,7,1.5,x\nA,lsm,ten,66,5,1,0.5,7,1.5,x\n")).unwrap_err().to_string();
        assert!(e.contains("row 3") && e.contains("neurons") && e.contains("ten"), "{e}");
        let p = parse(Path::new("s.csv"), &format!("\u{feff}{HEAD}\r\nA,lsm,30,66,5,1,0.5,7,1.5,\"x, y\"\r\n")).unwrap();
        assert_eq!(p[0].check, "x, y", "a quoted field may hold a comma");
        let e = parse(Path::new("s.csv"), &format!("{HEAD}\nA,lsm,30,66,5,1,0.5,7,1.5,x, y\n")).unwrap_err().to_string();
        assert!(e.contains("row 2") && e.contains("11 fields"), "{e}");
        let e = parse(Path::new("s.csv"), "tool,neurons\nA,30\n").unwrap_err().to_string();
        assert!(e.contains("header"), "{e}");
        assert!(parse(Path::new("s.csv"), HEAD).unwrap_err().to_string().contains("no data rows"));
    }

    #[test]
    fn figure_is_log_log_with_legend_and_axis_units() {
        let text = format!("{HEAD}\nresbench,lsm,30,66,5,60.0,0.02,7,1.5,x\nresbench,lsm,10000,30000,5,1.0,0.4,7,1.5,x\nNEST,lsm,30,66,5,60.0,1.2,7,1.0,y\nNEST,lsm,10000,30000,5,1.0,20.0,7,1.0,y\n");
        let pts = parse(Path::new("s.csv"), &text).unwrap();
        let dir = std::env::temp_dir().join(format!("resbench-scaling-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let out = dir.join("scaling.svg");
        draw(&pts, &out).unwrap();
        let svg = std::fs::read_to_string(&out).unwrap();
        // plotters writes each text element's content on its own line
        for s in ["resbench", "NEST", "network size (neurons", "CPU time per biological second (s/s)", "real time", "\n1000\n", "\n10\n"] {
            assert!(svg.contains(s), "missing {s}");
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
