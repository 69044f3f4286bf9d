//! What every table and figure reads: the config copy, the results rows, the timings and the
//! selection recomputed from the rows (`experiment::selection`), all from `<out>` alone.

use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::experiment::config::Config;
use crate::experiment::harness::CONFIG_COPY;
use crate::experiment::plan::{canonical_params, ModelRun};
use crate::experiment::selection::{self, ValIndex};

use super::results_store::{self, ResultRow, Timing, RESULTS, TIMINGS};

/// The report's inputs.
pub struct Ctx {
    pub out: PathBuf,
    pub config: Config,
    pub rows: Vec<ResultRow>,
    pub timings: Vec<Timing>,
    /// Selected configuration of each model whose selection trials are all present (config order).
    pub selected: Vec<ModelRun>,
}

impl Ctx {
    /// Load `<out>/config.toml`, `<out>/results.csv` and `<out>/timings.csv`.
    pub fn load(out: &Path) -> Result<Ctx> {
        let config = Config::load(&out.join(CONFIG_COPY))?;
        let rows = results_store::read(&out.join(RESULTS))?;
        let timings = results_store::read_timings(&out.join(TIMINGS))?;
        let idx = ValIndex::new(&config, &rows);
        let selected = config
            .models
            .iter()
            .filter_map(|m| {
                let s = idx.best(&selection::structural_candidates(&config, &m.name)).ok()?;
                idx.best(&selection::ridge_candidates(&config, &s)).ok()
            })
            .collect();
        Ok(Ctx { out: out.to_path_buf(), config, rows, timings, selected })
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
