//! Time-series traces of the figure trials, `reports/traces/<model>_<terrain>_<scenario>.csv`,
//! written by the runner so that Figs. 8, 9 and 11 are redrawn from files alone:
//!
//! ```text
//! sample, t_s, part, faulty, target_FR, target_HR, target_FL, target_HL, pred_FR, …, pred_HL
//! ```
//!
//! `part` is `washout`, `train`, `val` or `test`; `faulty` is 1 where any input channel was
//! faulty; targets and predictions are in min–max-scaled units (training range = [0, 1]).

use std::path::Path;

use ndarray::Array2;

use crate::data::channels::{LEGS, N_LEGS};
use crate::csv_io::{self, Rows, Trim};
use crate::error::Result;
use crate::scenario::Scenario;

use super::Part;

/// File name of the spike trace (Figs. 6, 7) inside `<out>/traces/`.
pub const SPIKES: &str = "spikes.csv";

/// Trace file name of a figure trial: `<model>_<terrain>_<scenario>.csv`.
pub fn trace_name(model: &str, terrain: &str, scenario: &Scenario) -> String {
    format!("{model}_{terrain}_{}.csv", scenario.name())
}

/// One trial's series.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    pub t_s: Vec<f64>,
    pub part: Vec<Part>,
    pub faulty: Vec<bool>,
    /// n × 4 scaled targets.
    pub target: Array2<f64>,
    /// n × 4 predictions.
    pub pred: Array2<f64>,
}

fn header() -> Vec<String> {
    let mut h = vec!["sample".to_string(), "t_s".into(), "part".into(), "faulty".into()];
    h.extend(LEGS.iter().map(|l| format!("target_{l}")));
    h.extend(LEGS.iter().map(|l| format!("pred_{l}")));
    h
}

/// A trace row as the file holds it (deserialised by position, `crate::csv_io`).
#[derive(serde::Deserialize)]
struct Record {
    _sample: u64,
    t_s: f64,
    part: String,
    faulty: u8,
    target: [f64; N_LEGS],
    pred: [f64; N_LEGS],
}

impl Trace {
    /// Indices of the samples of one part.
    pub fn indices(&self, part: Part) -> Vec<usize> {
        (0..self.t_s.len()).filter(|&i| self.part[i] == part).collect()
    }

    /// Write atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        let mut w = csv_io::Writer::new(path);
        w.record(header())?;
        for i in 0..self.t_s.len() {
            let mut f = vec![i.to_string(), self.t_s[i].to_string(), self.part[i].as_str().to_string(), (self.faulty[i] as u8).to_string()];
            f.extend((0..N_LEGS).map(|l| self.target[[i, l]].to_string()));
            f.extend((0..N_LEGS).map(|l| self.pred[[i, l]].to_string()));
            w.record(f)?;
        }
        crate::atomic_file::write(path, &w.into_bytes()?)
    }

    /// Read a trace file.
    pub fn read(path: &Path) -> Result<Trace> {
        let mut rows = Rows::open(path, Trim::None)?;
        rows.expect_header(&header())?;
        let mut recs = vec![];
        while let Some((line, r)) = rows.next::<Record>()? {
            let part = Part::parse(&r.part).ok_or_else(|| rows.cell(line, 2, format!("`{}` is not one of washout, train, val, test", r.part)))?;
            if r.faulty > 1 {
                return Err(rows.cell(line, 3, format!("`{}` is not 0 or 1", r.faulty)));
            }
            recs.push((part, r));
        }
        let n = recs.len();
        let mut tr = Trace {
            t_s: Vec::with_capacity(n),
            part: Vec::with_capacity(n),
            faulty: Vec::with_capacity(n),
            target: Array2::zeros((n, N_LEGS)),
            pred: Array2::zeros((n, N_LEGS)),
        };
        for (i, (part, r)) in recs.into_iter().enumerate() {
            tr.t_s.push(r.t_s);
            tr.part.push(part);
            tr.faulty.push(r.faulty == 1);
            for c in 0..N_LEGS {
                tr.target[[i, c]] = r.target[c];
                tr.pred[[i, c]] = r.pred[c];
            }
        }
        Ok(tr)
    }
}
