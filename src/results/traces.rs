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
use crate::error::{Error, Result};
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

fn header() -> String {
    let mut h = vec!["sample".to_string(), "t_s".into(), "part".into(), "faulty".into()];
    h.extend(LEGS.iter().map(|l| format!("target_{l}")));
    h.extend(LEGS.iter().map(|l| format!("pred_{l}")));
    h.join(",")
}

impl Trace {
    /// Indices of the samples of one part.
    pub fn indices(&self, part: Part) -> Vec<usize> {
        (0..self.t_s.len()).filter(|&i| self.part[i] == part).collect()
    }

    /// Write atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        let mut s = header();
        s.push('\n');
        for i in 0..self.t_s.len() {
            s.push_str(&format!("{i},{},{},{}", self.t_s[i], self.part[i].as_str(), self.faulty[i] as u8));
            for l in 0..N_LEGS {
                s.push_str(&format!(",{}", self.target[[i, l]]));
            }
            for l in 0..N_LEGS {
                s.push_str(&format!(",{}", self.pred[[i, l]]));
            }
            s.push('\n');
        }
        crate::atomic_file::write(path, s.as_bytes())
    }

    /// Read a trace file.
    pub fn read(path: &Path) -> Result<Trace> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let mut lines = text.lines();
        if lines.next() != Some(header().as_str()) {
            return Err(Error::data(path, format!("expected the trace header `{}`", header())));
        }
        let rows: Vec<&str> = lines.filter(|l| !l.is_empty()).collect();
        let n = rows.len();
        let mut tr = Trace {
            t_s: Vec::with_capacity(n),
            part: Vec::with_capacity(n),
            faulty: Vec::with_capacity(n),
            target: Array2::zeros((n, N_LEGS)),
            pred: Array2::zeros((n, N_LEGS)),
        };
        for (i, l) in rows.iter().enumerate() {
            let f: Vec<&str> = l.split(',').collect();
            let bad = || Error::data(path, format!("row {}: malformed trace line", i + 2));
            if f.len() != 4 + 2 * N_LEGS {
                return Err(bad());
            }
            let num = |s: &str| s.parse::<f64>().map_err(|_| bad());
            tr.t_s.push(num(f[1])?);
            tr.part.push(Part::parse(f[2]).ok_or_else(|| {
                Error::data(path, format!("row {}: part `{}` is not one of washout, train, val, test", i + 2, f[2]))
            })?);
            tr.faulty.push(f[3] == "1");
            for c in 0..N_LEGS {
                tr.target[[i, c]] = num(f[4 + c])?;
                tr.pred[[i, c]] = num(f[4 + N_LEGS + c])?;
            }
        }
        Ok(tr)
    }
}
