//! Fair model selection, on the validation tail of the selection terrain's training part only
//! (never on test):
//!
//! 1. structure: the topology grid of Fig. 4 (two integer parameters of one model, e.g. n_exc ×
//!    n_inh of the LSM) and a random search over real hyperparameters of another (sr, lr,
//!    input_scaling and the readout `ridge` of the ESN), both at `protocol.ridge` unless the
//!    search samples it; give them comparable budgets (grid cells ≈ `search.trials`). Other
//!    models keep their configured parameters;
//! 2. readout: for every model, each of `protocol.ridges` (plus the searched ridge) on the
//!    chosen structure.
//!
//! A candidate's score is its mean validation MSE (four-leg mean) over `protocol.selection_seeds`
//! seeds; the lowest wins, ties go to the earlier candidate. Every function here is pure over
//! the results rows, so `resbench report` recomputes the same choice from `results.csv` alone.

use std::collections::HashMap;

use rand::RngExt;

use crate::error::{Error, Result};
use crate::report::results_store::ResultRow;
use crate::seed::{rng, Purpose};

use super::config::Config;
use super::plan::{canonical_params, ModelRun};

/// The configured models at the selection ridge.
pub fn base_runs(config: &Config) -> Vec<ModelRun> {
    config
        .models
        .iter()
        .map(|m| ModelRun { name: m.name.clone(), kind: m.kind.clone(), params: m.params.clone(), ridge: config.protocol.ridge })
        .collect()
}

fn base(config: &Config, name: &str) -> ModelRun {
    base_runs(config).into_iter().find(|m| m.name == name).expect("model names are validated")
}

/// Grid cells `(x, y, model)` in row-major order (x outer).
pub fn grid_cells(config: &Config) -> Vec<(i64, i64, ModelRun)> {
    let Some(g) = &config.grid else { return vec![] };
    let b = base(config, &g.model);
    let mut out = vec![];
    for x in g.x.values() {
        for y in g.y.values() {
            let mut m = b.clone();
            m.params.insert(g.x.param.clone(), toml::Value::Integer(x));
            m.params.insert(g.y.param.clone(), toml::Value::Integer(y));
            out.push((x, y, m));
        }
    }
    out
}

fn round3(v: f64) -> f64 {
    format!("{v:.2e}").parse().unwrap_or(v)
}

/// The search's sampled configurations (deterministic in `search.seed`).
pub fn search_candidates(config: &Config) -> Vec<ModelRun> {
    let Some(s) = &config.search else { return vec![] };
    let b = base(config, &s.model);
    let mut r = rng(s.seed, Purpose::Search);
    (0..s.trials)
        .map(|_| {
            let mut m = b.clone();
            for (k, range) in &s.space {
                let u: f64 = r.random::<f64>();
                let v = if range.log {
                    (range.min.ln() + u * (range.max.ln() - range.min.ln())).exp()
                } else {
                    range.min + u * (range.max - range.min)
                };
                let v = round3(v.clamp(range.min, range.max));
                if k == "ridge" {
                    m.ridge = v;
                } else {
                    m.params.insert(k.clone(), toml::Value::Float(v));
                }
            }
            m
        })
        .collect()
}

/// Structural candidates of one model (its grid, its search, or just itself).
pub fn structural_candidates(config: &Config, model: &str) -> Vec<ModelRun> {
    let mut out = vec![];
    if config.grid.as_ref().is_some_and(|g| g.model == model) {
        out.extend(grid_cells(config).into_iter().map(|c| c.2));
    }
    if config.search.as_ref().is_some_and(|s| s.model == model) {
        out.extend(search_candidates(config));
    }
    if out.is_empty() {
        out.push(base(config, model));
    }
    out
}

/// Readout candidates on a chosen structure.
pub fn ridge_candidates(config: &Config, chosen: &ModelRun) -> Vec<ModelRun> {
    let mut ridges = config.protocol.ridges.clone();
    if !ridges.contains(&chosen.ridge) {
        ridges.push(chosen.ridge);
    }
    ridges.into_iter().map(|r| ModelRun { ridge: r, ..chosen.clone() }).collect()
}

/// A candidate's validation score.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// Mean over seeds of the four-leg mean validation MSE.
    pub mean: f64,
    /// Standard deviation over seeds (population).
    pub sd: f64,
    /// Seeds found.
    pub n: usize,
    /// Fraction of seeds whose reservoir was silent.
    pub silent: f64,
}

/// Validation rows indexed by (model, params, ridge bits).
pub struct ValIndex<'a> {
    map: HashMap<(String, String, u64), Vec<&'a ResultRow>>,
}

impl<'a> ValIndex<'a> {
    /// Index the selection rows of `rows` (selection terrain, clean, with a validation tail).
    pub fn new(config: &Config, rows: &'a [ResultRow]) -> ValIndex<'a> {
        let mut map: HashMap<_, Vec<&ResultRow>> = HashMap::new();
        for r in rows.iter().filter(|r| {
            r.n_val > 0
                && r.scenario == "clean"
                && r.terrain == config.protocol.select_terrain
                && (1..=config.protocol.selection_seeds).contains(&r.seed)
        }) {
            map.entry((r.model.clone(), r.params.clone(), r.ridge.to_bits())).or_default().push(r);
        }
        for v in map.values_mut() {
            v.sort_by_key(|r| r.seed);
            v.dedup_by_key(|r| r.seed);
        }
        ValIndex { map }
    }

    /// Score of a candidate, if any of its rows exist.
    pub fn score(&self, c: &ModelRun) -> Option<Score> {
        let rows = self.map.get(&(c.name.clone(), canonical_params(&c.params), c.ridge.to_bits()))?;
        let v: Vec<f64> = rows.iter().filter_map(|r| r.val.map(|m| m.mean.mse)).collect();
        if v.is_empty() {
            return None;
        }
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
        let silent = rows.iter().filter(|r| r.silent).count() as f64 / rows.len() as f64;
        Some(Score { mean, sd, n: v.len(), silent })
    }

    /// The candidate with the lowest score; an error if some candidate has no rows yet.
    pub fn best(&self, cands: &[ModelRun]) -> Result<ModelRun> {
        let mut best: Option<(f64, &ModelRun)> = None;
        for c in cands {
            let s = self.score(c).ok_or_else(|| Error::Numerical {
                context: "model selection".into(),
                msg: format!("no validation results for `{}` ({}); run `resbench reproduce`", c.name, canonical_params(&c.params)),
            })?;
            if best.is_none_or(|(b, _)| s.mean < b) {
                best = Some((s.mean, c));
            }
        }
        best.map(|(_, c)| c.clone()).ok_or_else(|| Error::numerical("model selection", "no candidates"))
    }
}

/// The structure chosen for every model (stage 1), in config order.
pub fn structures(config: &Config, rows: &[ResultRow]) -> Result<Vec<ModelRun>> {
    let idx = ValIndex::new(config, rows);
    config.models.iter().map(|m| idx.best(&structural_candidates(config, &m.name))).collect()
}

/// The fully selected models (stage 2 on top of stage 1), in config order.
pub fn selected(config: &Config, rows: &[ResultRow]) -> Result<Vec<ModelRun>> {
    let idx = ValIndex::new(config, rows);
    structures(config, rows)?.iter().map(|m| idx.best(&ridge_candidates(config, m))).collect()
}
