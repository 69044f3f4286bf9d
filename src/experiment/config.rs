//! Experiment configs (TOML): datasets, models with parameters, seeds, scenarios, the LSM
//! topology grid, the ESN search and the readout ridge values. Every table denies unknown keys;
//! [`Config::load`] parses and range-checks everything before anything runs, and every error
//! names the file and the key (`protocol.train_frac`, `grid.x.to`, …).
//!
//! Relative dataset paths are resolved against the current directory (the repository root when
//! run as `cargo run -- reproduce`).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::data::channels::{Leg, JOINTS};
use crate::error::{Error, Result};
use crate::reservoir::ParamMap;

/// A whole experiment.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Split, seeds and readout settings shared by every model.
    #[serde(default)]
    pub protocol: Protocol,
    /// Terrains in report order: `[[datasets]] name = "flat", path = "datasets/lilibot_flat.csv"`.
    pub datasets: Vec<DatasetConfig>,
    /// Models compared on identical data and protocol.
    pub models: Vec<ModelConfig>,
    /// Which fault scenarios run (on `scenarios.terrain`).
    #[serde(default)]
    pub scenarios: Scenarios,
    /// Fig. 4 topology grid over two integer parameters of one model.
    #[serde(default)]
    pub grid: Option<GridConfig>,
    /// Random hyperparameter search for one model (the ESN).
    #[serde(default)]
    pub search: Option<SearchConfig>,
    /// Which trials produce the time-series figures.
    #[serde(default)]
    pub figures: Figures,
    /// Accuracy–efficiency frontier: searches under neuron budgets (docs/protocol.md §11).
    #[serde(default)]
    pub frontier: Option<super::frontier_config::FrontierConfig>,
}

/// The protocol (docs/protocol.md §2, §6–7, §10).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Protocol {
    /// Fraction of samples (from the start) for training; default 0.8 (the paper's 4000/1000). (0, 1).
    pub train_frac: f64,
    /// Validation tail as a fraction of the training part, used only for selection; default 0.2. (0, 1).
    pub val_frac: f64,
    /// Reservoir seeds of every table cell: `1..=seeds`; default 10. [1, 1000].
    pub seeds: u64,
    /// Seeds averaged per candidate during selection (grid, search, ridge); default 2. [1, 100].
    pub selection_seeds: u64,
    /// Readout ridge used while selecting topology / hyperparameters; default 1e-3. ≥ 0.
    pub ridge: f64,
    /// Ridge values tried (on validation) for every model after its structural selection. Each ≥ 0.
    pub ridges: Vec<f64>,
    /// Terrain on which selection is done (validation tail of its training part); default "flat".
    pub select_terrain: String,
}

impl Default for Protocol {
    fn default() -> Self {
        Protocol {
            train_frac: 0.8,
            val_frac: 0.2,
            seeds: 10,
            selection_seeds: 2,
            ridge: 1e-3,
            ridges: vec![1e-6, 1e-4, 1e-3, 1e-2, 1e-1],
            select_terrain: "flat".into(),
        }
    }
}

/// One terrain's dataset.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetConfig {
    /// Terrain name used in tables (`flat`, `downhill`, `uphill`).
    pub name: String,
    /// CSV in the dataset schema.
    pub path: PathBuf,
}

/// One model: `{ name = "lsm_paper", kind = "lsm", params = { … } }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelConfig {
    /// Name in tables and figures (unique).
    pub name: String,
    /// Registry name (`resbench list`) or a kind added through the harness API.
    pub kind: String,
    /// Hyperparameters handed to the builder (validated by the model itself).
    #[serde(default)]
    pub params: ParamMap,
}

/// Fault scenarios (Table II, Figs. 10–11).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenarios {
    /// Terrain the fault scenarios run on; default "flat".
    pub terrain: String,
    /// Each leg's three sensors faulty over the whole test set (Table II); default true.
    pub leg_faults: bool,
    /// Single-joint faults over the whole test set, e.g. `["FR_k", "HL_h2"]`; default none.
    pub joint_faults: Vec<String>,
    /// A leg faulty over a window of *test* samples (Fig. 11: FR, 200–800).
    pub window: Option<WindowConfig>,
    /// Apply each fault also to the second half of the training part (fault-aware training);
    /// default false (the paper trains fault-free).
    pub fault_aware_training: bool,
}

impl Default for Scenarios {
    fn default() -> Self {
        Scenarios {
            terrain: "flat".into(),
            leg_faults: true,
            joint_faults: vec![],
            window: Some(WindowConfig { leg: "FR".into(), start: 200, end: 800 }),
            fault_aware_training: false,
        }
    }
}

/// A fault window in test-sample indices (0 = first test sample), half-open.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindowConfig {
    /// Faulty leg (FR, HR, FL, HL).
    pub leg: String,
    /// First faulty test sample.
    pub start: usize,
    /// One past the last faulty test sample.
    pub end: usize,
}

/// An integer axis `from..=to` by `step`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// Model parameter it sets (e.g. `n_exc`).
    pub param: String,
    /// First value (≥ 0).
    pub from: i64,
    /// Last value (≥ from).
    pub to: i64,
    /// Step (≥ 1); default 1.
    #[serde(default = "one")]
    pub step: i64,
}

fn one() -> i64 {
    1
}

impl Axis {
    /// The values of the axis.
    pub fn values(&self) -> Vec<i64> {
        (self.from..=self.to).step_by(self.step.max(1) as usize).collect()
    }
}

/// Fig. 4: validation MSE over two integer parameters of one model.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridConfig {
    /// Name of the model (in `models`) whose parameters are varied.
    pub model: String,
    /// x axis (E neurons in the paper).
    pub x: Axis,
    /// y axis (I neurons in the paper).
    pub y: Axis,
}

/// A search range for one hyperparameter.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchRange {
    /// Lower bound.
    pub min: f64,
    /// Upper bound (≥ min).
    pub max: f64,
    /// Sample log-uniformly (needs min > 0); default false (uniform).
    #[serde(default)]
    pub log: bool,
}

/// Random search over real hyperparameters of one model; the name `ridge` is the readout's.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchConfig {
    /// Name of the model (in `models`) searched.
    pub model: String,
    /// Number of sampled configurations (compare with the grid's cell count). [1, 100000].
    pub trials: usize,
    /// Seed of the search trajectory (`Purpose::Search`); default 1.
    #[serde(default = "one_u64")]
    pub seed: u64,
    /// Parameter → range, e.g. `sr = { min = 0.1, max = 1.5 }`.
    pub space: std::collections::BTreeMap<String, SearchRange>,
}

fn one_u64() -> u64 {
    1
}

/// The trials that write time-series traces for Figs. 8, 9, 11.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Figures {
    /// Model drawn (default: the first model of `models`).
    pub model: Option<String>,
    /// The fixed seed of the figure network (default 1).
    pub seed: u64,
}

impl Default for Figures {
    fn default() -> Self {
        Figures { model: None, seed: 1 }
    }
}

fn bad(file: &Path, key: &str, value: impl std::fmt::Display, expected: &str) -> Error {
    Error::Config { file: file.to_path_buf(), msg: format!("key `{key}` = {value}: expected {expected}") }
}

impl Config {
    /// Read, parse and validate a config file.
    pub fn load(path: &Path) -> Result<Config> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Config::parse(&text, path)
    }

    /// Parse and validate config text (`file` is used in messages).
    pub fn parse(text: &str, file: &Path) -> Result<Config> {
        let c: Config = toml::from_str(text)
            .map_err(|e| Error::Config { file: file.to_path_buf(), msg: e.to_string().trim().to_string() })?;
        c.validate(file)?;
        Ok(c)
    }

    /// The model config of a name.
    pub fn model(&self, name: &str) -> Option<&ModelConfig> {
        self.models.iter().find(|m| m.name == name)
    }

    /// The model whose traces are drawn.
    pub fn figure_model(&self) -> &str {
        self.figures.model.as_deref().unwrap_or(&self.models[0].name)
    }

    /// Table-cell seeds `1..=seeds`.
    pub fn seeds(&self) -> Vec<u64> {
        (1..=self.protocol.seeds).collect()
    }

    /// Range checks that need no data and no model (those come in `Harness::new`).
    pub fn validate(&self, f: &Path) -> Result<()> {
        let p = &self.protocol;
        if !(p.train_frac > 0.0 && p.train_frac < 1.0) {
            return Err(bad(f, "protocol.train_frac", p.train_frac, "a fraction in (0, 1)"));
        }
        if !(p.val_frac > 0.0 && p.val_frac < 1.0) {
            return Err(bad(f, "protocol.val_frac", p.val_frac, "a fraction in (0, 1)"));
        }
        if !(1..=1000).contains(&p.seeds) {
            return Err(bad(f, "protocol.seeds", p.seeds, "an integer in [1, 1000]"));
        }
        if !(1..=100).contains(&p.selection_seeds) {
            return Err(bad(f, "protocol.selection_seeds", p.selection_seeds, "an integer in [1, 100]"));
        }
        if !(p.ridge.is_finite() && p.ridge >= 0.0) {
            return Err(bad(f, "protocol.ridge", p.ridge, "a finite number ≥ 0"));
        }
        if p.ridges.is_empty() || p.ridges.iter().any(|r| !(r.is_finite() && *r >= 0.0)) {
            return Err(bad(f, "protocol.ridges", format!("{:?}", p.ridges), "a non-empty list of finite numbers ≥ 0"));
        }
        if self.datasets.is_empty() {
            return Err(bad(f, "datasets", "[]", "at least one [[datasets]] entry"));
        }
        for (i, d) in self.datasets.iter().enumerate() {
            if d.name.is_empty() || !is_word(&d.name) || self.datasets[..i].iter().any(|e| e.name == d.name) {
                return Err(bad(f, "datasets.name", &d.name, "a unique name of letters, digits, `_` or `-`"));
            }
        }
        let terrain = |key: &str, t: &str| -> Result<()> {
            if self.datasets.iter().any(|d| d.name == t) {
                Ok(())
            } else {
                Err(bad(f, key, t, "the name of one of the [[datasets]]"))
            }
        };
        terrain("protocol.select_terrain", &p.select_terrain)?;
        terrain("scenarios.terrain", &self.scenarios.terrain)?;
        if self.models.is_empty() {
            return Err(bad(f, "models", "[]", "at least one [[models]] entry"));
        }
        for (i, m) in self.models.iter().enumerate() {
            if m.name.is_empty() || !is_word(&m.name) || self.models[..i].iter().any(|o| o.name == m.name) {
                return Err(bad(f, "models.name", &m.name, "a unique name of letters, digits, `_` or `-`"));
            }
        }
        let model = |key: &str, name: &str| -> Result<()> {
            if self.model(name).is_some() {
                Ok(())
            } else {
                Err(bad(f, key, name, "the name of one of the [[models]]"))
            }
        };
        if let Some(m) = &self.figures.model {
            model("figures.model", m)?;
        }
        if !(1..=self.protocol.seeds).contains(&self.figures.seed) {
            return Err(bad(f, "figures.seed", self.figures.seed, &format!("a seed in [1, protocol.seeds = {}]", p.seeds)));
        }
        for j in &self.scenarios.joint_faults {
            let ok = j.split_once('_').is_some_and(|(l, k)| Leg::parse(l).is_some() && JOINTS.contains(&k));
            if !ok {
                return Err(bad(f, "scenarios.joint_faults", j, "a leg and joint like FR_h1, HR_h2, FL_k"));
            }
        }
        if let Some(w) = &self.scenarios.window {
            if Leg::parse(&w.leg).is_none() {
                return Err(bad(f, "scenarios.window.leg", &w.leg, "one of FR, HR, FL, HL"));
            }
            if w.start >= w.end {
                return Err(bad(f, "scenarios.window.end", w.end, &format!("a test sample after start = {}", w.start)));
            }
        }
        if let Some(g) = &self.grid {
            model("grid.model", &g.model)?;
            for (name, a) in [("grid.x", &g.x), ("grid.y", &g.y)] {
                if a.from < 0 {
                    return Err(bad(f, &format!("{name}.from"), a.from, "an integer ≥ 0"));
                }
                if a.to < a.from {
                    return Err(bad(f, &format!("{name}.to"), a.to, &format!("an integer ≥ from = {}", a.from)));
                }
                if a.step < 1 {
                    return Err(bad(f, &format!("{name}.step"), a.step, "an integer ≥ 1"));
                }
            }
            if g.x.param == g.y.param {
                return Err(bad(f, "grid.y.param", &g.y.param, "a parameter other than grid.x.param"));
            }
        }
        if let Some(s) = &self.search {
            model("search.model", &s.model)?;
            if !(1..=100_000).contains(&s.trials) {
                return Err(bad(f, "search.trials", s.trials, "an integer in [1, 100000]"));
            }
            if s.space.is_empty() {
                return Err(bad(f, "search.space", "{}", "at least one parameter range"));
            }
            for (k, r) in &s.space {
                let key = format!("search.space.{k}");
                if !(r.min.is_finite() && r.max.is_finite()) || r.max < r.min {
                    return Err(bad(f, &format!("{key}.max"), r.max, &format!("a finite number ≥ min = {}", r.min)));
                }
                if r.log && r.min <= 0.0 {
                    return Err(bad(f, &format!("{key}.min"), r.min, "a number > 0 for a log range"));
                }
                if k == "ridge" && r.min < 0.0 {
                    return Err(bad(f, &format!("{key}.min"), r.min, "a ridge ≥ 0"));
                }
            }
        }
        if let Some(fr) = &self.frontier {
            fr.validate(self, f)?;
        }
        Ok(())
    }
}

fn is_word(s: &str) -> bool {
    s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

#[cfg(test)]
mod tests {
    use super::*;

    const MIN: &str = r#"
[[datasets]]
name = "flat"
path = "x.csv"
[[models]]
name = "id"
kind = "identity"
"#;

    fn err(text: &str) -> String {
        Config::parse(text, Path::new("c.toml")).unwrap_err().to_string()
    }

    #[test]
    fn minimal_config_takes_documented_defaults() {
        let c = Config::parse(MIN, Path::new("c.toml")).unwrap();
        assert_eq!(c.protocol.train_frac, 0.8);
        assert_eq!(c.seeds(), (1..=10).collect::<Vec<_>>());
        assert_eq!(c.figure_model(), "id");
    }

    #[test]
    fn unknown_keys_are_named_with_the_file() {
        let e = err(&format!("{MIN}\n[protocol]\ntrian_frac = 0.8\n"));
        assert!(e.contains("c.toml") && e.contains("trian_frac"), "{e}");
        let e = err(&MIN.replace("kind = \"identity\"", "kind = \"identity\"\ncolour = 1"));
        assert!(e.contains("colour"), "{e}");
    }

    #[test]
    fn out_of_range_values_name_the_key() {
        let e = err(&format!("{MIN}\n[protocol]\ntrain_frac = 1.5\n"));
        assert!(e.contains("protocol.train_frac") && e.contains("1.5"), "{e}");
        let e = err(&format!("{MIN}\n[grid]\nmodel = \"id\"\nx = {{ param = \"a\", from = 5, to = 2 }}\ny = {{ param = \"b\", from = 1, to = 2 }}\n"));
        assert!(e.contains("grid.x.to"), "{e}");
        let e = err(&format!("{MIN}\n[search]\nmodel = \"nope\"\ntrials = 3\nspace = {{ sr = {{ min = 0.1, max = 1.0 }} }}\n"));
        assert!(e.contains("search.model") && e.contains("nope"), "{e}");
        let e = err(&format!("{MIN}\n[scenarios]\njoint_faults = [\"FR_x\"]\n"));
        assert!(e.contains("scenarios.joint_faults"), "{e}");
    }
}
