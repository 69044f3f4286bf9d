//! The one index of results rows that every choice reads (the structural selection, the readout
//! ridge, the frontier's successive halving, the report's grid and frontier tables), and the one
//! rule every choice applies: the lowest mean validation MSE wins, ties go to the earlier
//! candidate.
//!
//! Rows are indexed by (model name, canonical params, ridge bits, terrain, has a validation
//! tail, seed), clean scenario only; when two rows share an index (a config edited between
//! runs), the first in file order counts.

use std::collections::HashMap;

use crate::config::ModelRun;
use crate::results::{canonical_params, ResultRow};

type Key<'a> = (&'a str, &'a str, u64, &'a str, bool, u64);

/// Clean-scenario rows by (model, params, ridge bits, terrain, has validation tail, seed).
pub struct RowIndex<'a> {
    map: HashMap<Key<'a>, &'a ResultRow>,
}

/// A candidate's validation score over the seeds found.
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

impl<'a> RowIndex<'a> {
    /// Index the clean rows of a results file.
    pub fn new(rows: &'a [ResultRow]) -> RowIndex<'a> {
        let mut map = HashMap::new();
        for r in rows.iter().filter(|r| r.scenario == "clean") {
            map.entry((r.model.as_str(), r.params.as_str(), r.ridge.to_bits(), r.terrain.as_str(), r.n_val > 0, r.seed)).or_insert(r);
        }
        RowIndex { map }
    }

    fn found(&self, m: &ModelRun, terrain: &str, val: bool, seeds: u64) -> Vec<Option<&'a ResultRow>> {
        let p = canonical_params(&m.params);
        (1..=seeds).map(|s| self.map.get(&(m.name.as_str(), p.as_str(), m.ridge.to_bits(), terrain, val, s)).copied()).collect()
    }

    /// The rows of seeds 1..=seeds of a model on a dataset (validation split or test split);
    /// `None` unless every seed is there.
    pub fn rows(&self, m: &ModelRun, terrain: &str, val: bool, seeds: u64) -> Option<Vec<&'a ResultRow>> {
        self.found(m, terrain, val, seeds).into_iter().collect()
    }

    /// Validation score over the seeds of 1..=seeds that are there (`None` if none is).
    pub fn score(&self, m: &ModelRun, terrain: &str, seeds: u64) -> Option<Score> {
        let rows: Vec<&ResultRow> = self.found(m, terrain, true, seeds).into_iter().flatten().collect();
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

    /// Mean validation MSE over seeds 1..=seeds, only when every seed is there.
    pub fn val_mse(&self, m: &ModelRun, terrain: &str, seeds: u64) -> Option<f64> {
        self.rows(m, terrain, true, seeds)?;
        self.score(m, terrain, seeds).map(|s| s.mean)
    }
}

/// Indices of `scores` from best to worst: lowest first, ties in candidate order.
pub fn ranking(scores: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..scores.len()).collect();
    order.sort_by(|&a, &b| scores[a].total_cmp(&scores[b]).then(a.cmp(&b)));
    order
}

/// A choice among candidates, as far as the rows go.
#[derive(Debug, Clone, PartialEq)]
pub enum Choice {
    /// Some candidate has not every seed yet: these are still to run.
    Pending(Vec<ModelRun>),
    /// The winner and its validation MSE.
    Chosen(ModelRun, f64),
}

/// Choose among `cands` on `terrain`'s validation tail over seeds 1..=seeds.
pub fn choose(idx: &RowIndex, cands: &[ModelRun], terrain: &str, seeds: u64) -> Choice {
    let scores: Option<Vec<f64>> = cands.iter().map(|m| idx.val_mse(m, terrain, seeds)).collect();
    match scores {
        Some(v) if !v.is_empty() => {
            let best = ranking(&v)[0];
            Choice::Chosen(cands[best].clone(), v[best])
        }
        _ => Choice::Pending(cands.to_vec()),
    }
}
