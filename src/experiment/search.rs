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
//! Every trial goes through the harness runner (`runner::run`), so it is appended to the results
//! store, skipped when already there (resumable), computed in parallel and deterministic
//! whatever the thread count. The trajectory itself is a pure function of the config and the
//! results rows ([`trajectories`]), so `resbench report` recomputes it from the store alone.

use std::collections::HashMap;

use crate::error::{Error, Result};
use crate::report::results_store::{self, ResultRow, RESULTS};
use crate::scenario::Scenario;
use crate::seed::{mix64, rng_sub, Purpose};

use super::config::{Config, ModelConfig};
use super::frontier_config::FrontierConfig;
use super::harness::{check_terrains, Harness};
use super::plan::{self, canonical_params, ModelRun, Terrain, Trial};
use super::runner::{self, RunStats};
use super::search_space;

/// Clean-scenario rows by (model, params, ridge bits, terrain, has validation tail, seed).
pub struct RowIndex<'a> {
    map: HashMap<(&'a str, &'a str, u64, &'a str, bool, u64), &'a ResultRow>,
}

impl<'a> RowIndex<'a> {
    /// Index the clean rows of a results file.
    pub fn new(rows: &'a [ResultRow]) -> RowIndex<'a> {
        let map = rows
            .iter()
            .filter(|r| r.scenario == "clean")
            .map(|r| ((r.model.as_str(), r.params.as_str(), r.ridge.to_bits(), r.terrain.as_str(), r.n_val > 0, r.seed), r))
            .collect();
        RowIndex { map }
    }

    /// The rows of seeds 1..=seeds of a model on a dataset (validation split or test split);
    /// `None` unless every seed is there.
    pub fn rows(&self, m: &ModelRun, terrain: &str, val: bool, seeds: u64) -> Option<Vec<&'a ResultRow>> {
        let p = canonical_params(&m.params);
        (1..=seeds).map(|s| self.map.get(&(m.name.as_str(), p.as_str(), m.ridge.to_bits(), terrain, val, s)).copied()).collect()
    }

    /// Mean validation MSE (four-leg mean) over seeds 1..=seeds, if all are there.
    pub fn val_score(&self, m: &ModelRun, terrain: &str, seeds: u64) -> Option<f64> {
        let rows = self.rows(m, terrain, true, seeds)?;
        let v: Option<Vec<f64>> = rows.iter().map(|r| r.val.map(|v| v.mean.mse)).collect();
        let v = v?;
        Some(v.iter().sum::<f64>() / v.len() as f64)
    }
}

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

/// Rung-0 candidates of a model at a budget (deterministic in `frontier.seed`, the model name
/// and the budget; the same on every dataset).
pub fn candidates(fr: &FrontierConfig, mc: &ModelConfig, budget: usize) -> Result<Vec<ModelRun>> {
    let mut r = rng_sub(fr.seed, Purpose::Search, mix64(text_hash(&mc.name) ^ budget as u64));
    (0..fr.trials)
        .map(|_| {
            let (params, ridge) = search_space::sample(&mc.kind, budget, &mc.params, &mut r)?;
            Ok(ModelRun { name: run_name(&mc.name, budget), kind: mc.kind.clone(), params, ridge })
        })
        .collect()
}

/// Successive halving over the results so far.
pub fn trajectory(fr: &FrontierConfig, mc: &ModelConfig, budget: usize, dataset: &str, idx: &RowIndex) -> Result<Search> {
    let mut s = Search {
        model: mc.name.clone(),
        kind: mc.kind.clone(),
        budget,
        dataset: dataset.to_string(),
        rungs: vec![],
        pending: None,
        winner: None,
    };
    let mut alive: Vec<(usize, ModelRun)> = candidates(fr, mc, budget)?.into_iter().enumerate().collect();
    for r in 0..fr.rungs {
        let seeds = fr.rung_seeds(r);
        let scores: Option<Vec<f64>> = alive.iter().map(|(_, m)| idx.val_score(m, dataset, seeds)).collect();
        let Some(scores) = scores else {
            s.pending = Some((alive.into_iter().map(|(_, m)| m).collect(), seeds));
            return Ok(s);
        };
        let last = r + 1 == fr.rungs;
        let keep = if last { 1 } else { alive.len().div_ceil(fr.eta).max(1) };
        let mut order: Vec<usize> = (0..alive.len()).collect();
        order.sort_by(|&a, &b| scores[a].total_cmp(&scores[b]).then(a.cmp(&b)));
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

/// A reference model (paper or baseline) on one dataset: its ridge chosen on validation.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// `paper` or `baseline`.
    pub role: String,
    pub dataset: String,
    /// Ridge candidates still to run (seeds 1..=selection_seeds), if any.
    pub pending: Vec<ModelRun>,
    /// The chosen configuration and its validation MSE.
    pub chosen: Option<(ModelRun, f64)>,
}

fn reference(config: &Config, role: &str, mc: &ModelConfig, dataset: &str, idx: &RowIndex) -> Reference {
    let seeds = config.protocol.selection_seeds;
    let cands: Vec<ModelRun> = config
        .protocol
        .ridges
        .iter()
        .map(|&ridge| ModelRun { name: mc.name.clone(), kind: mc.kind.clone(), params: mc.params.clone(), ridge })
        .collect();
    let scores: Option<Vec<f64>> = cands.iter().map(|m| idx.val_score(m, dataset, seeds)).collect();
    let mut out = Reference { role: role.into(), dataset: dataset.into(), pending: vec![], chosen: None };
    match scores {
        None => out.pending = cands,
        Some(v) => {
            let best = (0..v.len()).min_by(|&a, &b| v[a].total_cmp(&v[b]).then(a.cmp(&b))).expect("ridges are non-empty");
            out.chosen = Some((cands[best].clone(), v[best]));
        }
    }
    out
}

/// Every search of the config, as far as the rows go (datasets × models × budgets, config order).
pub fn trajectories(config: &Config, rows: &[ResultRow]) -> Result<Vec<Search>> {
    let Some(fr) = &config.frontier else { return Ok(vec![]) };
    let idx = RowIndex::new(rows);
    let mut out = vec![];
    for d in &fr.datasets {
        for m in &fr.models {
            let mc = config.model(m).expect("frontier models are validated");
            for &b in &fr.budgets {
                out.push(trajectory(fr, mc, b, &d.name, &idx)?);
            }
        }
    }
    Ok(out)
}

/// Every reference choice of the config (datasets × references).
pub fn references(config: &Config, rows: &[ResultRow]) -> Vec<Reference> {
    let Some(fr) = &config.frontier else { return vec![] };
    let idx = RowIndex::new(rows);
    fr.datasets
        .iter()
        .flat_map(|d| fr.references().into_iter().map(|(role, mc)| reference(config, role, mc, &d.name, &idx)).collect::<Vec<_>>())
        .collect()
}

/// What the frontier run did.
#[derive(Debug, Clone, Default)]
pub struct FrontierRun {
    /// Search and reference-ridge trials (validation tail).
    pub search: RunStats,
    /// Test trials of the winners and references.
    pub test: RunStats,
    /// Datasets skipped because their file is missing.
    pub skipped: Vec<String>,
}

fn add(a: &mut RunStats, b: RunStats) {
    a.planned += b.planned;
    a.skipped += b.skipped;
    a.ran += b.ran;
}

/// Run the frontier of `h`'s config: every search (or only `(model, budget)`), the references
/// (unless `only`), then the test runs. Datasets whose file is missing are skipped with a note.
pub fn run(h: &Harness, only: Option<(&str, usize)>) -> Result<FrontierRun> {
    let config = &h.config;
    let mut done = FrontierRun::default();
    let Some(fr) = &config.frontier else { return Ok(done) };
    let mut terrains = vec![];
    for d in &fr.datasets {
        if d.path.exists() {
            terrains.push(Terrain::load(&d.name, &d.path)?);
        } else {
            eprintln!("note: frontier dataset `{}` ({}) not found: skipped", d.name, d.path.display());
            done.skipped.push(d.name.clone());
        }
    }
    check_terrains(h.out(), &terrains)?;
    let wanted = |s: &Search| only.is_none_or(|(m, b)| s.model == m && s.budget == b);
    let split = |t: &Terrain, val: bool| plan::split(config, t.data.len(), val);
    let clean = |m: &ModelRun, ti: usize, seed: u64, val: bool| -> Result<Trial> {
        Ok(plan::trial(m, &terrains, ti, Scenario::Clean, false, seed, split(&terrains[ti], val)?, None))
    };
    let ti_of = |name: &str| terrains.iter().position(|t| t.name == name);
    for _ in 0..fr.rungs + 2 {
        let rows = results_store::read(&h.out().join(RESULTS))?;
        let mut trials = vec![];
        for s in trajectories(config, &rows)?.iter().filter(|s| wanted(s)) {
            let (Some(ti), Some((cands, seeds))) = (ti_of(&s.dataset), &s.pending) else { continue };
            for c in cands {
                for seed in 1..=*seeds {
                    trials.push(clean(c, ti, seed, true)?);
                }
            }
        }
        if only.is_none() {
            for r in references(config, &rows) {
                let Some(ti) = ti_of(&r.dataset) else { continue };
                for c in &r.pending {
                    for seed in 1..=config.protocol.selection_seeds {
                        trials.push(clean(c, ti, seed, true)?);
                    }
                }
            }
        }
        if trials.is_empty() {
            break;
        }
        add(&mut done.search, runner::run(&trials, h.kinds(), &terrains, h.out(), "search")?);
    }
    let rows = results_store::read(&h.out().join(RESULTS))?;
    let mut finals: Vec<(ModelRun, usize)> = vec![];
    for s in trajectories(config, &rows)?.iter().filter(|s| wanted(s)) {
        if let (Some(ti), Some((w, _))) = (ti_of(&s.dataset), &s.winner) {
            finals.push((w.clone(), ti));
        } else if ti_of(&s.dataset).is_some() {
            return Err(Error::numerical("frontier search", format!("`{}` at budget {} on `{}` did not finish", s.model, s.budget, s.dataset)));
        }
    }
    if only.is_none() {
        for r in references(config, &rows) {
            if let (Some(ti), Some((m, _))) = (ti_of(&r.dataset), &r.chosen) {
                finals.push((m.clone(), ti));
            }
        }
    }
    let mut trials = vec![];
    for (m, ti) in &finals {
        for seed in 1..=fr.test_seeds {
            trials.push(clean(m, *ti, seed, false)?);
        }
    }
    done.test = runner::run(&trials, h.kinds(), &terrains, h.out(), "frontier")?;
    Ok(done)
}
