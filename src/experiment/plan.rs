//! Config → a deterministic, ordered list of trials. Each trial has a stable key made of the
//! model name, kind, canonical params, terrain (with a fingerprint of the dataset's numbers),
//! scenario, seed, readout ridge and split, so a rerun recognises what is already done, and two
//! stages that ask for the same trial (a grid cell and a ridge candidate) share it.
//!
//! Plan order is the order of `models` × terrains × scenarios × seeds in the config (the fault
//! scenarios seed by seed); the runner
//! appends results in this order whatever the thread count.

use std::path::Path;

use crate::config::{Config, ModelRun};
use crate::data::split::Split;
use crate::data::Dataset;
use crate::error::Result;
use crate::results::{canonical_params, ResultRow};
use crate::results::traces::trace_name;
use crate::scenario::{Fault, Scenario};
use crate::seed::mix64;

/// Smallest number of samples a split part may have.
pub const MIN_PART: usize = 10;

/// A loaded terrain dataset.
#[derive(Debug, Clone)]
pub struct Terrain {
    /// Name in tables (`flat`, …).
    pub name: String,
    /// The data.
    pub data: Dataset,
    /// 16 hex digits hashing every number of the dataset, part of every trial key.
    pub fingerprint: String,
}

impl Terrain {
    /// Wrap a dataset under a name.
    pub fn new(name: &str, data: Dataset) -> Terrain {
        let mut h = mix64(data.len() as u64);
        for v in data.t_s.iter().chain(data.torques.iter()).chain(data.grf.iter()) {
            h = mix64(h ^ v.to_bits());
        }
        Terrain { name: name.to_string(), data, fingerprint: format!("{h:016x}") }
    }

    /// Table III's train → test sequence (docs/protocol.md §12): `train`'s training part (the
    /// chronological split without a validation tail) followed by `test`'s test part, as one
    /// sequence the reservoir runs through once (as the paper's single simulation), named
    /// `train>test`; its split trains on the first part and tests on the second. Times of the
    /// second part continue the first at `train`'s sample period; command columns present in
    /// both are joined, others dropped. For `train = test` these are the dataset's own samples
    /// (torques and GRFs bit for bit) and its Table I split.
    pub fn transfer(config: &Config, train: &Terrain, test: &Terrain) -> Result<(Terrain, Split)> {
        let a = split(config, train.data.len(), false)?.train;
        let b = split(config, test.data.len(), false)?.test;
        let (da, db) = (&train.data, &test.data);
        let n = a.len() + b.len();
        let mut t_s = da.t_s.slice(ndarray::s![a.clone()]).to_vec();
        let (t_end, dt) = (t_s[t_s.len() - 1], da.sample_period());
        t_s.extend(b.clone().map(|i| t_end + dt + (db.t_s[i] - db.t_s[b.start])));
        let join = |x: &ndarray::Array2<f64>, y: &ndarray::Array2<f64>| {
            ndarray::concatenate(ndarray::Axis(0), &[x.slice(ndarray::s![a.clone(), ..]), y.slice(ndarray::s![b.clone(), ..])])
                .expect("both datasets have the schema's columns")
        };
        let source = format!("{} (training part) + {} (test part)", da.source.display(), db.source.display());
        let mut data = Dataset::new(source, ndarray::Array1::from(t_s), join(&da.torques, &db.torques), join(&da.grf, &db.grf));
        for (name, va) in &da.extra {
            if let Some((_, vb)) = db.extra.iter().find(|(k, _)| k == name) {
                data.extra.push((name.clone(), va[a.clone()].iter().chain(&vb[b.clone()]).copied().collect()));
            }
        }
        let sp = Split { train: 0..a.len(), val: a.len()..a.len(), test: a.len()..n };
        Ok((Terrain::new(&format!("{}>{}", train.name, test.name), data), sp))
    }

    /// Read a dataset file.
    pub fn load(name: &str, path: &Path) -> Result<Terrain> {
        Ok(Terrain::new(name, crate::data::csv::read_dataset(path, 5 * MIN_PART)?))
    }
}

/// One planned trial.
#[derive(Debug, Clone)]
pub struct Trial {
    /// Stable identity (see the module doc).
    pub key: String,
    /// The model.
    pub model: ModelRun,
    /// Index into the harness's terrains.
    pub terrain: usize,
    /// Terrain name.
    pub terrain_name: String,
    /// Scenario.
    pub scenario: Scenario,
    /// Faults also on part of the training data.
    pub fault_aware: bool,
    /// Reservoir seed.
    pub seed: u64,
    /// The split.
    pub split: Split,
    /// Trace file (under `<out>/traces/`) to write for a figure, if any.
    pub trace: Option<String>,
}

impl Trial {
    /// Scenario name with the fault-aware suffix.
    pub fn scenario_name(&self) -> String {
        self.scenario.run_name(self.fault_aware)
    }

    /// This trial's results row with its identity columns filled in (key, model, kind, params,
    /// terrain, scenario, seed, ridge, split sizes) and the measured ones at their defaults, for
    /// the executor to complete.
    pub fn row(&self) -> ResultRow {
        ResultRow {
            key: self.key.clone(),
            model: self.model.name.clone(),
            kind: self.model.kind.clone(),
            params: canonical_params(&self.model.params),
            terrain: self.terrain_name.clone(),
            scenario: self.scenario_name(),
            seed: self.seed,
            ridge: self.model.ridge,
            n_train: self.split.train.len(),
            n_val: self.split.val.len(),
            n_test: self.split.test.len(),
            ..ResultRow::default()
        }
    }

    /// The faults on absolute sample indices.
    pub fn faults(&self) -> Result<Vec<Fault>> {
        self.scenario.faults(&self.split, self.fault_aware)
    }
}

/// The split of a terrain: with the validation tail for selection, without for the final runs.
pub fn split(config: &Config, n: usize, with_val: bool) -> Result<Split> {
    let val = if with_val { config.protocol.val_frac } else { 0.0 };
    Split::chronological(n, config.protocol.train_frac, val, MIN_PART)
}

/// Build one trial with its key.
#[allow(clippy::too_many_arguments)]
pub fn trial(
    model: &ModelRun,
    terrains: &[Terrain],
    terrain: usize,
    scenario: Scenario,
    fault_aware: bool,
    seed: u64,
    split: Split,
    trace: Option<String>,
) -> Trial {
    let t = &terrains[terrain];
    let mut tr = Trial {
        key: String::new(),
        model: model.clone(),
        terrain,
        terrain_name: t.name.clone(),
        scenario,
        fault_aware,
        seed,
        split,
        trace,
    };
    let s = &tr.split;
    tr.key = format!(
        "{}|{}|{}|{}#{}|{}|seed={}|ridge={:?}|split={}-{}-{}",
        model.name,
        model.kind,
        canonical_params(&model.params),
        t.name,
        t.fingerprint,
        tr.scenario_name(),
        seed,
        model.ridge,
        s.train.end,
        s.val.end,
        s.test.end
    );
    if let Some(r) = &model.rls {
        tr.key.push_str(&format!("|readout=rls;lambda={:?};delta={:?}", r.lambda, r.delta));
    }
    tr
}

/// Table III's trials: every selected model on every transfer sequence (`transfers[i]` with its
/// split `splits[i]`), clean, over every seed.
pub fn transfer_trials(config: &Config, transfers: &[Terrain], splits: &[Split], models: &[ModelRun]) -> Vec<Trial> {
    let mut out = vec![];
    for m in models {
        for (ti, sp) in splits.iter().enumerate() {
            for seed in config.seeds() {
                out.push(trial(m, transfers, ti, Scenario::Clean, false, seed, sp.clone(), None));
            }
        }
    }
    out
}

/// Validation trials of candidate configurations on the selection terrain (clean, no faults).
pub fn selection_trials(config: &Config, terrains: &[Terrain], candidates: &[ModelRun]) -> Result<Vec<Trial>> {
    let ti = terrain_index(terrains, &config.protocol.select_terrain);
    let sp = split(config, terrains[ti].data.len(), true)?;
    let mut out = vec![];
    for c in candidates {
        for seed in 1..=config.protocol.selection_seeds {
            out.push(trial(c, terrains, ti, Scenario::Clean, false, seed, sp.clone(), None));
        }
    }
    Ok(out)
}

/// Index of a terrain by name (validated to exist).
pub fn terrain_index(terrains: &[Terrain], name: &str) -> usize {
    terrains.iter().position(|t| t.name == name).expect("terrain names are validated against the config")
}

/// The test-set trials of the selected models: every terrain clean, then the fault scenarios on
/// the fault terrain (not for `scenarios.clean_only` models), every scenario of a seed, seed by seed. The figure model at the figure seed writes traces of
/// its clean runs and of the window scenario.
pub fn final_trials(config: &Config, terrains: &[Terrain], models: &[ModelRun]) -> Result<Vec<Trial>> {
    let fig_model = config.figure_model();
    let fault_t = terrain_index(terrains, &config.scenarios.terrain);
    let scen = config.fault_scenarios();
    let mut out = vec![];
    for m in models {
        let traced = |seed: u64, terrain: &str, s: &Scenario, wanted: bool| {
            (wanted && m.name == fig_model && seed == config.figures.seed).then(|| trace_name(&m.name, terrain, s))
        };
        for (ti, t) in terrains.iter().enumerate() {
            let sp = split(config, t.data.len(), false)?;
            for seed in config.seeds() {
                let tr = traced(seed, &t.name, &Scenario::Clean, true);
                out.push(trial(m, terrains, ti, Scenario::Clean, false, seed, sp.clone(), tr));
            }
        }
        if config.scenarios.clean_only.contains(&m.name) {
            continue;
        }
        let sp = split(config, terrains[fault_t].data.len(), false)?;
        // seed-major: a seed's scenarios meet in one runner chunk and share their clean prefix
        // (`group.rs`)
        for seed in config.seeds() {
            for s in &scen {
                let tr = traced(seed, &terrains[fault_t].name, s, matches!(s, Scenario::Window(..)));
                let fa = config.scenarios.fault_aware_training;
                out.push(trial(m, terrains, fault_t, s.clone(), fa, seed, sp.clone(), tr));
            }
        }
    }
    Ok(out)
}
