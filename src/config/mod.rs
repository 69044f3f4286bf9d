//! Experiment configs (TOML): datasets, models with parameters, seeds, scenarios, the topology
//! grid, the structural search, the readout ridge values and the frontier ([`frontier`]). Every table denies unknown keys;
//! [`Config::load`] parses and range-checks everything before anything runs, and every error
//! names the file and the key (`protocol.train_frac`, `grid.x.to`, …).
//!
//! Relative dataset paths are resolved against the current directory (the repository root when
//! run as `cargo run -- reproduce`).

use std::path::Path;

pub mod entries;
pub mod frontier;
pub mod ladder;
pub mod sections;
pub mod transfer;

use serde::Deserialize;

use crate::data::channels::{Leg, JOINTS};
use crate::error::{Error, Result};
use crate::scenario::Scenario;

use entries::{bad, is_word};
pub use entries::{DatasetConfig, ModelConfig, ModelRun};
pub use frontier::FrontierConfig;
pub use ladder::{LadderConfig, RungNames};
pub use sections::{Axis, Figures, GridConfig, Scenarios, SearchConfig, SearchRange, WindowConfig};
pub use transfer::TransferConfig;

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
    pub frontier: Option<FrontierConfig>,
    /// Datasets used only as Table III test sets (no Table I column, no selection).
    #[serde(default)]
    pub held_out: Vec<DatasetConfig>,
    /// Table III: train on one dataset, test on others (docs/protocol.md §12).
    #[serde(default)]
    pub transfer: Vec<TransferConfig>,
    /// Table IV: the sensing ladder's rungs, each with two runs (docs/protocol.md §14).
    #[serde(default)]
    pub ladder: Vec<LadderConfig>,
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

    /// The fault scenarios of the config, in order: every leg (if `leg_faults`), the joint
    /// faults, then the window.
    pub fn fault_scenarios(&self) -> Vec<Scenario> {
        let s = &self.scenarios;
        let mut out = vec![];
        if s.leg_faults {
            out.extend(Leg::ALL.iter().map(|l| Scenario::Leg(*l)));
        }
        for j in &s.joint_faults {
            if let Some((l, k)) = j.split_once('_') {
                if let (Some(l), Some(k)) = (Leg::parse(l), JOINTS.iter().position(|x| *x == k)) {
                    out.push(Scenario::Joint(l, k));
                }
            }
        }
        if let Some(w) = &s.window {
            if let Some(l) = Leg::parse(&w.leg) {
                out.push(Scenario::Window(l, w.start, w.end));
            }
        }
        out
    }

    /// The run name of a fault scenario under this config's training (`_fatrain` when fault-aware).
    pub fn fault_run_name(&self, s: &Scenario) -> String {
        s.run_name(self.scenarios.fault_aware_training)
    }

    /// The window scenario (Fig. 11), if configured.
    pub fn window_scenario(&self) -> Option<Scenario> {
        self.fault_scenarios().into_iter().find(|s| matches!(s, Scenario::Window(..)))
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
            if let Some(r) = &m.rls {
                if m.readout != entries::ReadoutKind::Rls {
                    return Err(bad(f, &format!("models.{}.rls", m.name), "{…}", "`readout = \"rls\"` beside it"));
                }
                r.validate().map_err(|e| bad(f, &format!("models.{}.rls", m.name), e, "valid RLS parameters"))?;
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
        for m in &self.scenarios.clean_only {
            model("scenarios.clean_only", m)?;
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
            fr.validate(&self.models, &self.datasets, f)?;
        }
        transfer::validate(&self.datasets, &self.held_out, &self.transfer, f)?;
        ladder::validate(&self.ladder, &self.datasets, &self.held_out, f)
    }

    /// Table IV's rungs with their terrain names, in config order.
    pub fn ladder_names(&self) -> Vec<RungNames> {
        ladder::names(&self.ladder, &self.datasets, &self.held_out)
    }

    /// Table III's (train, test) dataset pairs in config order.
    pub fn transfer_pairs(&self) -> Vec<(String, String)> {
        self.transfer.iter().flat_map(|t| t.test.iter().map(|x| (t.train.clone(), x.clone()))).collect()
    }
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
    fn transfer_entries_name_their_key() {
        let ok = format!("{MIN}\n[[held_out]]\nname = \"run2\"\npath = \"y.csv\"\n[[transfer]]\ntrain = \"flat\"\ntest = [\"run2\"]\n");
        let c = Config::parse(&ok, Path::new("c.toml")).unwrap();
        assert_eq!(c.transfer_pairs(), vec![("flat".to_string(), "run2".to_string())]);
        let e = err(&ok.replace("train = \"flat\"", "train = \"run2\""));
        assert!(e.contains("transfer.train") && e.contains("run2"), "{e}");
        let e = err(&ok.replace("test = [\"run2\"]", "test = [\"flat\"]"));
        assert!(e.contains("transfer.test") && e.contains("Table I"), "{e}");
        let e = err(&ok.replace("test = [\"run2\"]", "test = [\"nope\"]"));
        assert!(e.contains("transfer.test") && e.contains("nope"), "{e}");
        let e = err(&ok.replace("name = \"run2\"", "name = \"flat\""));
        assert!(e.contains("held_out.name"), "{e}");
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
        let e = err(&format!("{MIN}\n[scenarios]\nclean_only = [\"nope\"]\n"));
        assert!(e.contains("scenarios.clean_only") && e.contains("nope"), "{e}");
    }
}
