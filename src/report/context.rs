//! What every table and figure reads: the config copy, the results rows, the timings and the
//! selection recomputed from the rows (`crate::selection`), all from `<out>` alone; and the
//! model kinds, so that each model describes itself (spiking, baseline, liquid neurons) instead
//! of the report naming kinds.

use std::path::{Path, PathBuf};

use crate::config::{Config, ModelRun};
use crate::data::channels::N_TORQUES;
use crate::error::Result;
use crate::reservoir::Kinds;
use crate::results::store::{self, ResultRow, Timing, RESULTS, TIMINGS};
use crate::results::{canonical_params, CONFIG_COPY};
use crate::selection::stages::selected_so_far;

/// What a model says about itself, for tables and figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Traits {
    /// A spiking model (Figs. 6–7, the frontier's "best spiking configuration").
    pub spiking: bool,
    /// A baseline without a reservoir.
    pub baseline: bool,
    /// Neurons a budget counts.
    pub liquid_neurons: usize,
    /// It trains its own weights (`Reservoir::trains`).
    pub trains: bool,
}

/// The report's inputs.
pub struct Ctx {
    pub out: PathBuf,
    pub config: Config,
    pub rows: Vec<ResultRow>,
    pub timings: Vec<Timing>,
    /// Selected configuration of each model whose selection trials are all present (config order).
    pub selected: Vec<ModelRun>,
    /// The model kinds (the registry plus any added through the API).
    pub kinds: Kinds,
}

impl Ctx {
    /// Load `<out>/config.toml`, `<out>/results.csv` and `<out>/timings.csv`.
    pub fn load(out: &Path, kinds: &Kinds) -> Result<Ctx> {
        let config = Config::load(&out.join(CONFIG_COPY))?;
        let rows = store::read(&out.join(RESULTS))?;
        let timings = store::read_timings(&out.join(TIMINGS))?;
        let selected = selected_so_far(&config, &rows);
        Ok(Ctx { out: out.to_path_buf(), config, rows, timings, selected, kinds: kinds.clone() })
    }

    /// What a model configuration says about itself (built once with seed 1 for the dataset
    /// schema's torque channels); `None` if its kind is unknown here or it does not build.
    pub fn traits(&self, m: &ModelRun) -> Option<Traits> {
        let model = self.kinds.build(&m.kind, &m.params, N_TORQUES, 1).ok()?;
        Some(Traits { spiking: model.spiking(), baseline: model.is_baseline(), liquid_neurons: model.liquid_neurons(), trains: model.trains() })
    }

    /// The selected configuration of a model.
    pub fn model(&self, name: &str) -> Option<&ModelRun> {
        self.selected.iter().find(|m| m.name == name)
    }

    /// Final (test-set) rows of a model's selected configuration, optionally of one terrain and
    /// scenario, ordered by seed.
    pub fn final_rows(&self, model: &str, terrain: Option<&str>, scenario: &str) -> Vec<&ResultRow> {
        let Some(m) = self.model(model) else { return vec![] };
        let params = canonical_params(&m.params);
        let mut v: Vec<&ResultRow> = self
            .rows
            .iter()
            .filter(|r| {
                r.n_val == 0
                    && r.model == m.name
                    && r.params == params
                    && r.ridge == m.ridge
                    && r.scenario == scenario
                    && terrain.is_none_or(|t| r.terrain == t)
                    && r.seed <= self.config.protocol.seeds
            })
            .collect();
        v.sort_by(|a, b| (a.terrain.as_str(), a.seed).cmp(&(b.terrain.as_str(), b.seed)));
        v.dedup_by(|a, b| a.key == b.key);
        v
    }

    /// Terrain names in config order.
    pub fn terrains(&self) -> Vec<String> {
        self.config.datasets.iter().map(|d| d.name.clone()).collect()
    }
}
