//! The optional sections of a config: fault scenarios, the topology grid, the structural search
//! and the figure trials. Each denies unknown keys; `Config::validate` range-checks them.

use serde::Deserialize;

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
    /// Models run on clean data only, left out of the fault scenarios (Table II, fault figures),
    /// e.g. a costly variant; names of [[models]]; default none.
    pub clean_only: Vec<String>,
}

impl Default for Scenarios {
    fn default() -> Self {
        Scenarios {
            terrain: "flat".into(),
            leg_faults: true,
            joint_faults: vec![],
            window: Some(WindowConfig { leg: "FR".into(), start: 200, end: 800 }),
            fault_aware_training: false,
            clean_only: vec![],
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
