//! The `[frontier]` section of an experiment config (docs/protocol.md §11): which models are searched at
//! which neuron budgets, with how many trials and successive-halving rungs, on which datasets,
//! and which reference models (the paper's LSM, the `tdl` baseline) are marked on the frontier.
//!
//! ```toml
//! [frontier]
//! models = ["lsm_paper", "esn"]   # names of [[models]]: their kind picks the search space
//! budgets = [18, 50, 100, 200]    # neurons (LSM: n_exc + n_inh = budget; ESN: units = budget)
//! trials = 12                     # rung-0 candidates per (model, budget, dataset), equal for every model
//! rungs = 2                       # successive-halving rungs
//! eta = 3                         # keep the best 1/eta of a rung; the next rung uses eta× the seeds
//! seed = 1                        # seed of the search trajectories (Purpose::Search)
//! test_seeds = 10                 # seeds of each winner's test evaluation
//! paper = { name = "lsm_paper", kind = "lsm", params = { n_exc = 14, n_inh = 4 } }
//! baseline = { name = "tdl", kind = "tdl", params = { lags = 5 } }
//! baselines = [{ name = "nvar", kind = "nvar" }]   # more baselines without neurons
//! sized = ["gru"]                 # names of [[models]] run at every budget unsearched
//! [[frontier.datasets]]
//! name = "flat"
//! path = "datasets/lilibot_flat.csv"
//! ```
//!
//! A dataset whose file is missing is skipped with a note (stderr and REPORT.md), not an error.

use std::path::Path;

use serde::Deserialize;

use crate::error::Result;
use crate::results::Role;

use super::entries::{bad, is_word, DatasetConfig, ModelConfig};

/// The `[frontier]` section.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrontierConfig {
    /// Models searched: names of `[[models]]` entries of a kind with a search space (the
    /// harness checks the kind); their params are the base that the search overrides.
    pub models: Vec<String>,
    /// Neuron budgets; default [18, 50, 100, 200]. Each in [2, 10000].
    #[serde(default = "default_budgets")]
    pub budgets: Vec<usize>,
    /// Rung-0 candidates per (model, budget, dataset), the same for every model. [1, 10000].
    pub trials: usize,
    /// Successive-halving rungs; default 2. [1, 6].
    #[serde(default = "two")]
    pub rungs: usize,
    /// Halving factor: keep ⌈n/eta⌉ candidates, multiply the seeds by eta; default 3. [2, 10].
    #[serde(default = "three")]
    pub eta: usize,
    /// Seed of the search trajectories; default 1.
    #[serde(default = "one")]
    pub seed: u64,
    /// Seeds of each winner's (and reference's) test evaluation; default 10. [1, 1000].
    #[serde(default = "ten")]
    pub test_seeds: u64,
    /// The paper's configuration, marked on the frontier (ridge chosen on validation).
    #[serde(default)]
    pub paper: Option<ModelConfig>,
    /// The non-reservoir baseline, marked on the frontier (ridge chosen on validation).
    #[serde(default)]
    pub baseline: Option<ModelConfig>,
    /// Further baselines without neurons (NVAR), marked like `baseline`.
    #[serde(default)]
    pub baselines: Vec<ModelConfig>,
    /// Models run at every budget with their configured parameters, the one size parameter of
    /// their kind set to the budget (`units`, `hidden`) and only the ridge chosen on validation,
    /// like the references: names of `[[models]]` (the harness checks that the kind has a size
    /// parameter). For models too costly to search at equal trials (a trained network).
    #[serde(default)]
    pub sized: Vec<String>,
    /// Datasets of the frontier, in report order (missing files are skipped with a note).
    pub datasets: Vec<DatasetConfig>,
}

fn default_budgets() -> Vec<usize> {
    vec![18, 50, 100, 200]
}
fn two() -> usize {
    2
}
fn three() -> usize {
    3
}
fn one() -> u64 {
    1
}
fn ten() -> u64 {
    10
}

impl FrontierConfig {
    /// Seeds of rung `r`: 1..=eta^r (at most 100).
    pub fn rung_seeds(&self, r: usize) -> u64 {
        (self.eta as u64).saturating_pow(r as u32).min(100)
    }

    /// The reference models (paper, baseline) with their roles.
    pub fn references(&self) -> Vec<(Role, &ModelConfig)> {
        let mut v = vec![];
        if let Some(p) = &self.paper {
            v.push((Role::Paper, p));
        }
        if let Some(b) = &self.baseline {
            v.push((Role::Baseline, b));
        }
        for b in &self.baselines {
            v.push((Role::Baseline, b));
        }
        v
    }

    /// Range checks against the config's `models` and `datasets`; every error names the key.
    pub fn validate(&self, models: &[ModelConfig], datasets: &[DatasetConfig], f: &Path) -> Result<()> {
        if self.models.is_empty() {
            return Err(bad(f, "frontier.models", "[]", "at least one name of the [[models]]"));
        }
        for m in &self.models {
            if !models.iter().any(|mc| mc.name == *m) {
                return Err(bad(f, "frontier.models", m, "the name of one of the [[models]]"));
            }
        }
        if self.budgets.is_empty() || self.budgets.iter().any(|b| !(2..=10_000).contains(b)) {
            return Err(bad(f, "frontier.budgets", format!("{:?}", self.budgets), "a non-empty list of neuron counts in [2, 10000]"));
        }
        if !(1..=10_000).contains(&self.trials) {
            return Err(bad(f, "frontier.trials", self.trials, "an integer in [1, 10000]"));
        }
        if !(1..=6).contains(&self.rungs) {
            return Err(bad(f, "frontier.rungs", self.rungs, "an integer in [1, 6]"));
        }
        if !(2..=10).contains(&self.eta) {
            return Err(bad(f, "frontier.eta", self.eta, "an integer in [2, 10]"));
        }
        if !(1..=1000).contains(&self.test_seeds) {
            return Err(bad(f, "frontier.test_seeds", self.test_seeds, "an integer in [1, 1000]"));
        }
        for (i, m) in self.sized.iter().enumerate() {
            if !models.iter().any(|mc| mc.name == *m) || self.sized[..i].contains(m) {
                return Err(bad(f, "frontier.sized", m, "the name of one of the [[models]], once"));
            }
            if self.models.contains(m) {
                return Err(bad(f, "frontier.sized", m, "a model not also in frontier.models (it is searched there)"));
            }
        }
        for (role, m) in self.references() {
            if m.name.is_empty() || !is_word(&m.name) {
                return Err(bad(f, &format!("frontier.{}.name", role.as_str()), &m.name, "a name of letters, digits, `_` or `-`"));
            }
        }
        if self.datasets.is_empty() {
            return Err(bad(f, "frontier.datasets", "[]", "at least one [[frontier.datasets]] entry"));
        }
        for (i, d) in self.datasets.iter().enumerate() {
            let word = !d.name.is_empty() && is_word(&d.name);
            if !word || self.datasets[..i].iter().any(|e| e.name == d.name) {
                return Err(bad(f, "frontier.datasets.name", &d.name, "a unique name of letters, digits, `_` or `-`"));
            }
            if let Some(o) = datasets.iter().find(|o| o.name == d.name && o.path != d.path) {
                return Err(bad(
                    f,
                    "frontier.datasets.path",
                    d.path.display(),
                    &format!("the same file as [[datasets]] `{}` ({}) for the same name, or another name", o.name, o.path.display()),
                ));
            }
        }
        Ok(())
    }
}
