//! The harness API: a validated config, its datasets and the model kinds, and the stages of a
//! reproduction (`resbench reproduce`, `resbench grid`, `examples/custom_reservoir.rs`):
//!
//! ```text
//! Harness::new ─ validate config, load datasets (once, frontier ones too), build every model
//!   │            once (bad params fail here)
//!   ├─ stage 1: grid + search trials (validation tail)      → results.csv
//!   ├─ stage 2: ridge trials of the chosen structures       → results.csv
//!   ├─ stage 3: final trials, ≥ 10 seeds, test set, faults  → results.csv, traces/*.csv
//!   │            (+ the gait-phase-only reference per terrain)
//!   ├─ Table III: every selected model (+ reference) on the train → test sequences → results.csv
//!   ├─ spike trace of the figure model, if it spikes        → traces/spikes.csv (Figs. 6–7)
//!   └─ frontier: pending rungs, then winners on test        → results.csv
//! ```
//!
//! What to run at each stage is chosen by `crate::selection` from the rows so far; the harness
//! runs it. The config is copied to `<out>/config.toml` so that `resbench report` needs `<out>`
//! alone.

use std::path::{Path, PathBuf};

use crate::config::{Config, ModelRun};
use crate::data::split::Split;
use crate::error::{Error, Result};
use crate::reservoir::Kinds;
use crate::results::store::{self, RESULTS};
use crate::results::traces::SPIKES;
use crate::results::CONFIG_COPY;
use crate::seed::mix64;
use crate::selection::stages as selection;

use super::frontier::{self, FrontierRun};
use super::plan::{self, Terrain};
use super::runner::{self, RunStats};
use super::stages::{self, Pipeline, Stage};

/// Test patterns of the figure model's spike trace (Figs. 6–7): the first 200, so that
/// `reports/traces/spikes.csv` stays small enough to commit.
pub const SPIKE_PATTERNS: usize = 200;

/// A validated experiment ready to run.
pub struct Harness {
    /// The config.
    pub config: Config,
    text: String,
    file: PathBuf,
    kinds: Kinds,
    terrains: Vec<Terrain>,
    frontier_terrains: Vec<Terrain>,
    frontier_missing: Vec<(String, PathBuf)>,
    /// Table III's train → test sequences (`[[transfer]]` pairs in order) and their splits.
    transfers: Vec<Terrain>,
    transfer_splits: Vec<Split>,
    /// Table IV: per `[[ladder]]` rung, run 1 (its chronological split) then run 1 → run 2.
    ladder: Vec<Terrain>,
    ladder_splits: Vec<Split>,
    out: PathBuf,
}

/// What a reproduction ran, stage by stage.
#[derive(Debug, Clone, Default)]
pub struct Summary {
    pub structure: RunStats,
    pub ridge: RunStats,
    pub final_: RunStats,
    /// Table III (train on one dataset, test on others).
    pub transfer: RunStats,
    /// Table IV (the sensing ladder).
    pub ladder: RunStats,
    /// The selected models, in config order.
    pub selected: Vec<ModelRun>,
    /// The accuracy–efficiency frontier (`[frontier]`), if configured.
    pub frontier: FrontierRun,
}

impl Harness {
    /// Load `config` (a TOML file) and validate it against the data and the kinds.
    pub fn new(config: &Path, out: &Path, kinds: Kinds) -> Result<Harness> {
        let text = std::fs::read_to_string(config).map_err(|e| Error::io(config, e))?;
        Harness::from_text(&text, config, out, kinds)
    }

    /// As [`Harness::new`] from config text (`file` names it in errors).
    pub fn from_text(text: &str, file: &Path, out: &Path, kinds: Kinds) -> Result<Harness> {
        let config = Config::parse(text, file)?;
        let cerr = |msg: String| Error::Config { file: file.to_path_buf(), msg };
        for m in &config.models {
            if !kinds.knows(&m.kind) {
                let e = kinds.build(&m.kind, &m.params, 1, 1).err().map(|e| e.to_string()).unwrap_or_default();
                return Err(cerr(format!("key `models.kind` = \"{}\" (model `{}`): {e}", m.kind, m.name)));
            }
        }
        if let Some(fr) = &config.frontier {
            for m in &fr.models {
                let mc = config.model(m).expect("frontier models are validated");
                if kinds.search_space(&mc.kind).is_none() {
                    return Err(cerr(format!(
                        "key `frontier.models` = {m}: expected a model of a searchable kind ({}), not `{}`",
                        kinds.searchable().join(", "),
                        mc.kind
                    )));
                }
            }
            for m in &fr.sized {
                let mc = config.model(m).expect("sized frontier models are validated");
                if kinds.search_space(&mc.kind).and_then(|s| s.size).is_none() {
                    return Err(cerr(format!(
                        "key `frontier.sized` = {m}: expected a model whose kind has one size parameter equal to the budget (ESN `units`, GRU `hidden`), not `{}`",
                        mc.kind
                    )));
                }
            }
        }
        let mut terrains = vec![];
        for d in &config.datasets {
            terrains.push(Terrain::load(&d.name, &d.path)?);
        }
        for t in &terrains {
            plan::split(&config, t.data.len(), true).map_err(|e| cerr(format!("dataset `{}`: {e}", t.name)))?;
            if let Some(w) = &config.scenarios.window {
                let n_test = plan::split(&config, t.data.len(), false)?.test.len();
                if t.name == config.scenarios.terrain && w.end > n_test {
                    return Err(cerr(format!(
                        "key `scenarios.window.end` = {}: expected ≤ the {n_test} test samples of `{}`",
                        w.end, t.name
                    )));
                }
            }
        }
        let (mut frontier_terrains, mut frontier_missing) = (vec![], vec![]);
        for d in config.frontier.iter().flat_map(|fr| &fr.datasets) {
            if let Some(t) = terrains.iter().find(|t| t.name == d.name) {
                frontier_terrains.push(t.clone());
            } else if d.path.exists() {
                frontier_terrains.push(Terrain::load(&d.name, &d.path)?);
            } else {
                frontier_missing.push((d.name.clone(), d.path.clone()));
            }
        }
        let mut held_out = vec![];
        for d in &config.held_out {
            held_out.push(Terrain::load(&d.name, &d.path)?);
        }
        let (mut transfers, mut transfer_splits) = (vec![], vec![]);
        for (a, b) in config.transfer_pairs() {
            let find = |n: &str| terrains.iter().chain(&held_out).find(|t| t.name == n).expect("transfer names are validated");
            let (t, sp) = Terrain::transfer(&config, find(&a), find(&b)).map_err(|e| cerr(format!("transfer `{a}` → `{b}`: {e}")))?;
            transfers.push(t);
            transfer_splits.push(sp);
        }
        let (ladder, ladder_splits) = load_ladder(&config, &terrains, &held_out).map_err(|e| match e {
            Error::Config { .. } | Error::Data { .. } | Error::Io { .. } | Error::Cell { .. } => e,
            e => cerr(format!("ladder: {e}")),
        })?;
        for t in terrains.iter() {
            let (v, f) = (plan::split(&config, t.data.len(), true)?, plan::split(&config, t.data.len(), false)?);
            for w in t.data.constant_target_warnings(&[("validation", v.val), ("test", f.test)]) {
                eprintln!("{w}");
            }
        }
        for (t, sp) in transfers.iter().zip(&transfer_splits) {
            for w in t.data.constant_target_warnings(&[("transfer test", sp.test.clone())]) {
                eprintln!("{w}");
            }
        }
        let h = Harness {
            config,
            text: text.to_string(),
            file: file.to_path_buf(),
            kinds,
            terrains,
            frontier_terrains,
            frontier_missing,
            transfers,
            transfer_splits,
            ladder,
            ladder_splits,
            out: out.to_path_buf(),
        };
        h.check_models()?;
        check_terrains(&h.out, &h.terrains)?;
        check_terrains(&h.out, &h.frontier_terrains)?;
        check_terrains(&h.out, &h.transfers)?;
        check_terrains(&h.out, &h.ladder)?;
        Ok(h)
    }

    /// Table IV's rungs for the diagnostics: (ladder step, rung name, run 1's torques, its split).
    pub fn ladder_runs(&self) -> Vec<crate::diagnostics::ladder::Rung<'_>> {
        self.config
            .ladder_names()
            .into_iter()
            .enumerate()
            .map(|(i, n)| crate::diagnostics::ladder::Rung {
                step: crate::sim::ladder::index(&n.rung).unwrap_or(usize::MAX),
                name: n.rung,
                torques: self.ladder[2 * i].data.torques.view(),
                split: self.ladder_splits[2 * i].clone(),
                fingerprint: self.ladder[2 * i].fingerprint.clone(),
            })
            .collect()
    }

    /// Table IV's terrains (per rung: run 1, then run 1 → run 2) and their splits.
    pub fn ladder(&self) -> (&[Terrain], &[Split]) {
        (&self.ladder, &self.ladder_splits)
    }

    /// The loaded terrains, in config order.
    pub fn terrains(&self) -> &[Terrain] {
        &self.terrains
    }

    /// The frontier's terrains that exist (in `[frontier]` order), and the missing ones (name, path).
    pub fn frontier_terrains(&self) -> (&[Terrain], &[(String, PathBuf)]) {
        (&self.frontier_terrains, &self.frontier_missing)
    }

    /// Table III's train → test sequences, in `[[transfer]]` order, and their splits.
    pub fn transfers(&self) -> (&[Terrain], &[Split]) {
        (&self.transfers, &self.transfer_splits)
    }

    /// The output directory.
    pub fn out(&self) -> &Path {
        &self.out
    }

    /// Input channels of the data (every dataset has the schema's torque columns).
    fn input_dim(&self) -> usize {
        self.terrains[0].data.torques.ncols()
    }

    /// Build every configured model, the grid corners and the first search candidates once, so a
    /// bad parameter fails before anything runs.
    fn check_models(&self) -> Result<()> {
        let mut probe: Vec<ModelRun> = selection::base_runs(&self.config);
        let cells = selection::grid_cells(&self.config);
        if let (Some(first), Some(last)) = (cells.first(), cells.last()) {
            probe.push(first.2.clone());
            probe.push(last.2.clone());
        }
        probe.extend(selection::search_candidates(&self.config).into_iter().take(3));
        for m in &probe {
            self.kinds.build(&m.kind, &m.params, self.input_dim(), 1).map_err(|e| Error::Config {
                file: self.file.clone(),
                msg: format!("model `{}` (kind `{}`), params {{{}}}: {e}", m.name, m.kind, crate::results::canonical_params(&m.params)),
            })?;
        }
        Ok(())
    }

    /// The model kinds.
    pub fn kinds(&self) -> &Kinds {
        &self.kinds
    }

    fn rows(&self) -> Result<Vec<store::ResultRow>> {
        store::read(&self.out.join(RESULTS))
    }

    /// Copy the config text to `<out>/config.toml` (what `resbench report` reads).
    pub fn save_config(&self) -> Result<()> {
        crate::atomic_file::write(&self.out.join(CONFIG_COPY), self.text.as_bytes())
    }

    /// Fig. 4 alone: the grid model's topology grid on the validation tail.
    pub fn run_grid(&self) -> Result<RunStats> {
        self.save_config()?;
        let trials = stages::plan(self, &Pipeline::Grid, Stage::Grid, &[])?;
        runner::run(&trials, &self.kinds, &self.terrains, &self.out, "grid")
    }

    /// Everything: selection, the final trials, the spike trace and the frontier, stage by stage
    /// ([`stages`]: each stage planned from the rows of the ones before it).
    pub fn reproduce(&self) -> Result<Summary> {
        self.save_config()?;
        let c = &self.config;
        let mut sum = Summary::default();
        let p = Pipeline::Reproduce;
        for stage in p.stages(self) {
            let trials = stages::plan(self, &p, stage, &self.rows()?)?;
            let label = match stage {
                Stage::Rung(_) => "search".to_string(),
                Stage::FrontierTest => "frontier".to_string(),
                _ => stage.name(),
            };
            let r = runner::run(&trials, &self.kinds, stages::terrains(self, stage), &self.out, &label)?;
            match stage {
                Stage::Structure => sum.structure = r,
                Stage::Ridge => sum.ridge = r,
                Stage::Test => {
                    sum.final_ = r;
                    sum.selected = selection::selected(c, &self.rows()?)?;
                    let fig = sum.selected.iter().find(|m| m.name == c.figure_model()).expect("validated figure model");
                    self.write_spike_trace(fig)?;
                }
                Stage::Transfer => sum.transfer = r,
                Stage::Ladder => sum.ladder = r,
                Stage::Rung(_) => frontier::add(&mut sum.frontier.search, r),
                Stage::FrontierTest => sum.frontier.test = r,
                Stage::Grid => {}
            }
        }
        for (name, path) in &self.frontier_missing {
            eprintln!("note: frontier dataset `{name}` ({}) not found: skipped", path.display());
        }
        sum.frontier.skipped = self.frontier_missing.iter().map(|(n, _)| n.clone()).collect();
        Ok(sum)
    }

    /// 16 hex digits hashing the config text and every dataset's fingerprint: shards of one run
    /// carry it, so that a merge refuses shards of another config or other data.
    pub fn fingerprint(&self) -> String {
        let mut h = mix64(0x5EA4D5);
        for b in self.text.bytes() {
            h = mix64(h ^ b as u64);
        }
        for t in self.terrains.iter().chain(&self.frontier_terrains).chain(&self.transfers).chain(&self.ladder) {
            for b in t.name.bytes().chain(t.fingerprint.bytes()) {
                h = mix64(h ^ b as u64);
            }
        }
        format!("{h:016x}")
    }

    /// Figs. 6–7: if `fig` spikes, its recorded run on the fault terrain's clean test split at the
    /// figure seed (encoding fitted on the training part, as in the trial), keeping the first
    /// [`SPIKE_PATTERNS`] test patterns, written to `traces/spikes.csv`. Returns whether it spiked.
    pub fn write_spike_trace(&self, fig: &ModelRun) -> Result<bool> {
        let c = &self.config;
        let t = &self.terrains[plan::terrain_index(&self.terrains, &c.scenarios.terrain)];
        let sp = plan::split(c, t.data.len(), false)?;
        let torques = t.data.torques.view();
        let model = self.kinds.build(&fig.kind, &fig.params, torques.ncols(), c.figures.seed)?;
        if !model.spiking() {
            return Ok(false);
        }
        let inputs = model.encoding().fit_on(torques, sp.train.clone()).apply(torques);
        let keep = sp.test.start..(sp.test.start + SPIKE_PATTERNS).min(sp.test.end);
        match model.record_spikes(inputs.view(), keep)? {
            Some(trace) => {
                trace.write(&self.out.join("traces").join(SPIKES))?;
                Ok(true)
            }
            None => Ok(false),
        }
    }

    /// The frontier of the config: every search (or only `(model, budget)`), the references
    /// (unless `only`), then the test runs. Datasets whose file is missing are skipped with a note.
    pub fn run_frontier(&self, only: Option<(&str, usize)>) -> Result<FrontierRun> {
        for (name, path) in &self.frontier_missing {
            eprintln!("note: frontier dataset `{name}` ({}) not found: skipped", path.display());
        }
        let mut done = frontier::run(&self.config, &self.kinds, &self.frontier_terrains, &self.out, only)?;
        done.skipped = self.frontier_missing.iter().map(|(n, _)| n.clone()).collect();
        Ok(done)
    }
}

/// Refuse a results file in `out` with rows from a different version of one of `terrains`.
pub fn check_terrains(out: &Path, terrains: &[Terrain]) -> Result<()> {
    store::repair(&out.join(RESULTS))?;
    let rows = store::read(&out.join(RESULTS))?;
    for t in terrains {
        let mine = format!("|{}#{}|", t.name, t.fingerprint);
        let prefix = format!("|{}#", t.name);
        if let Some(r) = rows.iter().find(|r| r.key.contains(&prefix) && !r.key.contains(&mine)) {
            return Err(Error::data(
                out.join(RESULTS),
                format!(
                    "row `{}` was computed on a different `{}` dataset than {}; move the results away to start afresh",
                    r.key,
                    t.name,
                    t.data.source.display()
                ),
            ));
        }
    }
    Ok(())
}

/// Table IV's terrains: per `[[ladder]]` rung, run 1 with its chronological split, then the run 1
/// → run 2 sequence with its split (`config::ladder` names them; a run that is a Table I or
/// Table III dataset is that dataset). Each run's sidecar must say it is that rung.
fn load_ladder(config: &Config, terrains: &[Terrain], held_out: &[Terrain]) -> Result<(Vec<Terrain>, Vec<Split>)> {
    let (mut out, mut splits) = (vec![], vec![]);
    for (l, n) in config.ladder.iter().zip(config.ladder_names()) {
        let get = |name: &str, path: &Path| -> Result<Terrain> {
            let t = match terrains.iter().chain(held_out).find(|t| t.name == name) {
                Some(t) => t.clone(),
                None => Terrain::load(name, path)?,
            };
            let said = t.data.sidecar.as_ref().and_then(|s| s.get("ladder")).and_then(|v| v.get("name")).and_then(|v| v.as_str());
            if said != Some(l.rung.as_str()) {
                return Err(Error::data(
                    path,
                    format!("`[[ladder]] rung = \"{}\"` names this file, but its sidecar says {}", l.rung, said.map_or("no ladder rung".to_string(), |r| format!("rung `{r}`"))),
                ));
            }
            Ok(t)
        };
        let (a, b) = (get(&n.run1, &l.run1)?, get(&n.run2, &l.run2)?);
        splits.push(plan::split(config, a.data.len(), false)?);
        let (t, sp) = Terrain::transfer(config, &a, &b)?;
        out.push(a);
        out.push(t);
        splits.push(sp);
    }
    Ok((out, splits))
}
