//! The frontier search (docs/protocol.md §11): for every model of `[frontier]`, every neuron budget and every
//! dataset, a seeded random search with successive halving, selection on the validation tail
//! only, then the winner on test with `test_seeds` seeds; the reference models (the paper's LSM,
//! the `tdl` baseline) get the same treatment with only their readout ridge selected.
//!
//! Successive halving (Jamieson & Talwalkar 2016; Li et al., Hyperband, 2018): rung 0 scores
//! `trials` sampled candidates on 1 seed; rung r keeps the best ⌈n/eta⌉ of rung r − 1 and
//! scores them on seeds 1..=eta^r (the earlier seeds' trials are reused, not rerun). A score is
//! the mean over those seeds of the four-leg mean validation MSE; ties go to the earlier
//! candidate. The winner is the best of the last rung.
//!
//! This module is pure: the config, the model kinds (their search spaces) and the results rows
//! in, each search's scored rungs and its next candidates (or its winner) out
//! ([`trajectories`], [`references`]). The harness (`crate::experiment`) runs the pending trials
//! and asks again; `resbench report` recomputes the same trajectories from the store alone.

use crate::config::{Config, FrontierConfig, ModelConfig, ModelRun};
use crate::error::{Error, Result};
use crate::reservoir::Kinds;
use crate::results::{ResultRow, Role};
use crate::seed::{mix64, rng_sub, Purpose};

use super::index::{choose, ranking, Choice, RowIndex};

/// One scored candidate of a rung.
#[derive(Debug, Clone, PartialEq)]
pub struct Scored {
    /// Index of the candidate in rung 0 (its draw order).
    pub index: usize,
    pub model: ModelRun,
    /// Mean validation MSE over the rung's seeds.
    pub val_mse: f64,
    /// Kept for the next rung (or the winner, in the last rung).
    pub kept: bool,
}

/// The search of one (model, budget, dataset) as far as the results go.
#[derive(Debug, Clone, PartialEq)]
pub struct Search {
    /// Config model name searched.
    pub model: String,
    pub kind: String,
    pub budget: usize,
    pub dataset: String,
    /// Completed rungs: (seeds, scored candidates in candidate order).
    pub rungs: Vec<(u64, Vec<Scored>)>,
    /// The next rung to run: candidates and seeds, if the search is not finished.
    pub pending: Option<(Vec<ModelRun>, u64)>,
    /// The winner and its last-rung validation MSE, once every rung is done.
    pub winner: Option<(ModelRun, f64)>,
}

/// Row name of a searched model at a budget: `lsm_paper@18`.
pub fn run_name(model: &str, budget: usize) -> String {
    format!("{model}@{budget}")
}

fn text_hash(s: &str) -> u64 {
    s.bytes().fold(0x5EA4C4u64, |h, b| mix64(h ^ b as u64))
}

/// Rung-0 candidates of a model at a budget, drawn from its kind's search space (deterministic
/// in `frontier.seed`, the model name and the budget; the same on every dataset).
pub fn candidates(fr: &FrontierConfig, kinds: &Kinds, mc: &ModelConfig, budget: usize) -> Result<Vec<ModelRun>> {
    let space = kinds.search_space(&mc.kind).ok_or_else(|| {
        Error::param("frontier model kind", &mc.kind, &format!("a kind with a search space ({})", kinds.searchable().join(", ")))
    })?;
    let mut r = rng_sub(fr.seed, Purpose::Search, mix64(text_hash(&mc.name) ^ budget as u64));
    Ok((0..fr.trials)
        .map(|_| {
            let (params, ridge) = space.sample_with_ridge(budget, &mc.params, &mut r);
            ModelRun { name: run_name(&mc.name, budget), kind: mc.kind.clone(), params, ridge, rls: None }
        })
        .collect())
}

/// Successive halving over the results so far.
pub fn trajectory(fr: &FrontierConfig, kinds: &Kinds, mc: &ModelConfig, budget: usize, dataset: &str, idx: &RowIndex) -> Result<Search> {
    let mut s = Search {
        model: mc.name.clone(),
        kind: mc.kind.clone(),
        budget,
        dataset: dataset.to_string(),
        rungs: vec![],
        pending: None,
        winner: None,
    };
    let mut alive: Vec<(usize, ModelRun)> = candidates(fr, kinds, mc, budget)?.into_iter().enumerate().collect();
    for r in 0..fr.rungs {
        let seeds = fr.rung_seeds(r);
        let scores: Option<Vec<f64>> = alive.iter().map(|(_, m)| idx.val_mse(m, dataset, seeds)).collect();
        let Some(scores) = scores else {
            s.pending = Some((alive.into_iter().map(|(_, m)| m).collect(), seeds));
            return Ok(s);
        };
        let last = r + 1 == fr.rungs;
        let keep = if last { 1 } else { alive.len().div_ceil(fr.eta).max(1) };
        let order = ranking(&scores);
        let kept: Vec<usize> = order[..keep].to_vec();
        let scored: Vec<Scored> = alive
            .iter()
            .zip(&scores)
            .enumerate()
            .map(|(i, ((index, m), v))| Scored { index: *index, model: m.clone(), val_mse: *v, kept: kept.contains(&i) })
            .collect();
        if last {
            let w = &alive[order[0]];
            s.winner = Some((w.1.clone(), scores[order[0]]));
        }
        let mut next: Vec<usize> = kept;
        next.sort();
        alive = next.into_iter().map(|i| alive[i].clone()).collect();
        s.rungs.push((seeds, scored));
    }
    Ok(s)
}

/// A reference model (paper, baseline, or a `sized` model at one budget) on one dataset: its
/// ridge chosen on validation.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    pub role: Role,
    /// Config model name (`gru` for the rows `gru@18`, …).
    pub model: String,
    /// The budget of a `sized` model; `None` for the paper and the baseline.
    pub budget: Option<usize>,
    pub dataset: String,
    /// Ridge candidates still to run (seeds 1..=selection_seeds), if any.
    pub pending: Vec<ModelRun>,
    /// The chosen configuration and its validation MSE.
    pub chosen: Option<(ModelRun, f64)>,
}

fn reference(config: &Config, role: Role, mc: &ModelConfig, budget: Option<usize>, dataset: &str, idx: &RowIndex) -> Reference {
    let cands: Vec<ModelRun> = config.protocol.ridges.iter().map(|&ridge| mc.at_ridge(ridge)).collect();
    let model = budget.map_or(mc.name.clone(), |_| mc.name.split('@').next().unwrap_or(&mc.name).to_string());
    let mut out = Reference { role, model, budget, dataset: dataset.into(), pending: vec![], chosen: None };
    match choose(idx, &cands, dataset, config.protocol.selection_seeds) {
        Choice::Pending(c) => out.pending = c,
        Choice::Chosen(m, v) => out.chosen = Some((m, v)),
    }
    out
}

/// Every search of the config, as far as the rows go (datasets × models × budgets, config order).
pub fn trajectories(config: &Config, kinds: &Kinds, rows: &[ResultRow]) -> Result<Vec<Search>> {
    let Some(fr) = &config.frontier else { return Ok(vec![]) };
    let idx = RowIndex::new(rows);
    let mut out = vec![];
    for d in &fr.datasets {
        for m in &fr.models {
            let mc = config.model(m).expect("frontier models are validated");
            for &b in &fr.budgets {
                out.push(trajectory(fr, kinds, mc, b, &d.name, &idx)?);
            }
        }
    }
    Ok(out)
}

/// A `sized` model at `budget`: its config with the kind's size parameter set to the budget,
/// named like a search row (`gru@18`).
pub fn sized_at(kinds: &Kinds, mc: &ModelConfig, budget: usize) -> Result<ModelConfig> {
    let size = kinds.search_space(&mc.kind).and_then(|s| s.size).ok_or_else(|| {
        Error::param("frontier.sized kind", &mc.kind, "a kind with one size parameter equal to the budget")
    })?;
    let mut m = mc.clone();
    m.name = run_name(&mc.name, budget);
    m.params.insert(size.into(), toml::Value::Integer(budget as i64));
    Ok(m)
}

/// Every reference choice of the config: per dataset, the paper and the baseline, then every
/// `sized` model at every budget.
pub fn references(config: &Config, kinds: &Kinds, rows: &[ResultRow]) -> Result<Vec<Reference>> {
    let Some(fr) = &config.frontier else { return Ok(vec![]) };
    let idx = RowIndex::new(rows);
    let mut out = vec![];
    for d in &fr.datasets {
        for (role, mc) in fr.references() {
            out.push(reference(config, role, mc, None, &d.name, &idx));
        }
        for name in &fr.sized {
            let mc = config.model(name).expect("sized frontier models are validated");
            for &b in &fr.budgets {
                out.push(reference(config, Role::Sized, &sized_at(kinds, mc, b)?, Some(b), &d.name, &idx));
            }
        }
    }
    Ok(out)
}
