//! The on-disk formats of a run, below both the harness (`crate::experiment`, which writes them)
//! and the report (`crate::report`, which reads them): the results store `results.csv` and
//! `timings.csv` and the training curves `training.csv` ([`store`]), the figure trials' time series ([`traces`]) and a spiking model's
//! spike trace ([`spikes`]), plus the names they share: the canonical text of a parameter table
//! (part of every trial key and row), the parts of a split and the roles of a frontier point.

pub mod compare;
pub mod spikes;
pub mod store;
pub mod traces;

use crate::reservoir::ParamMap;

pub use spikes::SpikeTrace;
pub use store::{ResultRow, Timing, RESULTS, TIMINGS, TRAINING};
pub use traces::Trace;

/// File name of the config copy inside the output directory (what `resbench report` reads).
pub const CONFIG_COPY: &str = "config.toml";

/// Canonical text of a parameter table: `key=value` sorted by key, joined by `;`; floats in
/// shortest round-trip form, arrays as `[a b]`, strings bare. Never contains `,` or `"`.
pub fn canonical_params(p: &ParamMap) -> String {
    let mut keys: Vec<&String> = p.keys().collect();
    keys.sort();
    keys.iter().map(|k| format!("{k}={}", value_text(&p[k.as_str()]))).collect::<Vec<_>>().join(";")
}

fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) => format!("{f:?}"),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::String(s) => s.replace([',', '"', '|', ';', '\n'], "_"),
        toml::Value::Array(a) => format!("[{}]", a.iter().map(value_text).collect::<Vec<_>>().join(" ")),
        toml::Value::Table(t) => format!("{{{}}}", canonical_params(t)),
        toml::Value::Datetime(d) => d.to_string(),
    }
}

/// A part of a split, as written in traces (`washout`, `train`, `val`, `test`) and as the
/// metric groups of a results row (`train`, `val`, `test`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Part {
    /// Leading training samples whose states are transients (not fitted).
    Washout,
    Train,
    Val,
    Test,
}

impl Part {
    /// The parts with metrics in a results row, in column order.
    pub const METRIC_PARTS: [Part; 3] = [Part::Train, Part::Val, Part::Test];

    /// The name in files.
    pub fn as_str(self) -> &'static str {
        match self {
            Part::Washout => "washout",
            Part::Train => "train",
            Part::Val => "val",
            Part::Test => "test",
        }
    }

    /// Parse a name made by [`Part::as_str`].
    pub fn parse(s: &str) -> Option<Part> {
        [Part::Washout, Part::Train, Part::Val, Part::Test].into_iter().find(|p| p.as_str() == s)
    }
}

/// The role of a point on the accuracy–efficiency frontier, as written in `frontier.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// The winner of a model's search at a budget.
    Search,
    /// The paper's configuration (only its ridge chosen).
    Paper,
    /// The non-reservoir baseline (only its ridge chosen).
    Baseline,
    /// A `[frontier] sized` model at a budget (only its ridge chosen).
    Sized,
}

impl Role {
    /// The name in files and config keys (`frontier.paper`, `frontier.baseline`).
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Search => "search",
            Role::Paper => "paper",
            Role::Baseline => "baseline",
            Role::Sized => "sized",
        }
    }
}

/// The `kind` of a reference row: a readout on features that are not a reservoir's states
/// (the "gait phase only" row, docs/protocol.md §13), written beside the models' rows.
pub const REFERENCE_KIND: &str = "reference";
/// The model name of the gait-phase-only reference rows (docs/protocol.md §13).
pub const PHASE_ONLY: &str = "gait_phase_only";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn canonical_params_are_sorted_and_comma_free() {
        let p: ParamMap = toml::from_str("sr = 0.9\nunits = 100\nmode = \"a,b\"\nlist = [1, 2]\nsmall = 1e-6").unwrap();
        assert_eq!(canonical_params(&p), "list=[1 2];mode=a_b;small=1e-6;sr=0.9;units=100");
    }

    #[test]
    fn part_names_round_trip() {
        for p in [Part::Washout, Part::Train, Part::Val, Part::Test] {
            assert_eq!(Part::parse(p.as_str()), Some(p));
        }
        assert_eq!(Part::parse("learning"), None);
        let names: Vec<&str> = Part::METRIC_PARTS.iter().map(|p| p.as_str()).collect();
        assert_eq!(names, crate::results::store::PARTS);
    }
}
