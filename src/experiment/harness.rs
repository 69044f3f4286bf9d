//! The harness API: a validated config, its datasets and the model kinds, and the stages of a
//! reproduction (`resbench reproduce`, `resbench grid`, `examples/custom_reservoir.rs`):
//!
//! ```text
//! Harness::new ─ validate config, load datasets, build every model once (bad params fail here)
//!   ├─ stage 1: grid + search trials (validation tail)      → results.csv
//!   ├─ stage 2: ridge trials of the chosen structures       → results.csv
//!   ├─ stage 3: final trials, ≥ 10 seeds, test set, faults  → results.csv, traces/*.csv
//!   └─ spike hook (Figs. 6–7), when a spiking model is connected → traces/spikes.csv
//! ```
//!
//! The config is copied to `<out>/config.toml` so that `resbench report` needs `<out>` alone.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::data::split::Split;
use crate::error::{Error, Result};
use crate::report::results_store::{self, RESULTS};
use crate::report::spikes::SpikeTrace;

use super::config::Config;
use super::kinds::Kinds;
use super::plan::{self, ModelRun, Terrain};
use super::runner::{self, RunStats};
use super::selection;

/// File name of the config copy inside the output directory.
pub const CONFIG_COPY: &str = "config.toml";
/// File name of the spike trace (Figs. 6, 7) inside `<out>/traces/`.
pub const SPIKES: &str = "spikes.csv";

/// Records the spikes of one run of a spiking model: (selected model, terrain, split, seed) →
/// spike times per neuron and readout times, or `None` if the model does not spike. This is the
/// hook for the LSM's recorded-run API (Figs. 6 and 7); see [`Harness::with_spike_hook`].
pub type SpikeHook = Arc<dyn Fn(&ModelRun, &Terrain, &Split, u64) -> Result<Option<SpikeTrace>> + Send + Sync>;

/// A validated experiment ready to run.
pub struct Harness {
    /// The config.
    pub config: Config,
    text: String,
    file: PathBuf,
    kinds: Kinds,
    terrains: Vec<Terrain>,
    out: PathBuf,
    spike_hook: Option<SpikeHook>,
}

/// What a reproduction ran, stage by stage.
#[derive(Debug, Clone, Default)]
pub struct Summary {
    pub structure: RunStats,
    pub ridge: RunStats,
    pub final_: RunStats,
    /// The selected models, in config order.
    pub selected: Vec<ModelRun>,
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
                let e = kinds.build(&m.kind, &m.params, 1).err().map(|e| e.to_string()).unwrap_or_default();
                return Err(cerr(format!("key `models.kind` = \"{}\" (model `{}`): {e}", m.kind, m.name)));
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
        let h = Harness { config, text: text.to_string(), file: file.to_path_buf(), kinds, terrains, out: out.to_path_buf(), spike_hook: None };
        h.check_models()?;
        h.check_store()?;
        Ok(h)
    }

    /// Connect the spike recorder for Figs. 6 and 7.
    pub fn with_spike_hook(mut self, hook: SpikeHook) -> Self {
        self.spike_hook = Some(hook);
        self
    }

    /// The loaded terrains, in config order.
    pub fn terrains(&self) -> &[Terrain] {
        &self.terrains
    }

    /// The output directory.
    pub fn out(&self) -> &Path {
        &self.out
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
            self.kinds.build(&m.kind, &m.params, 1).map_err(|e| Error::Config {
                file: self.file.clone(),
                msg: format!("model `{}` (kind `{}`), params {{{}}}: {e}", m.name, m.kind, plan::canonical_params(&m.params)),
            })?;
        }
        Ok(())
    }

    /// Refuse a results file with rows from a different version of a terrain's dataset.
    fn check_store(&self) -> Result<()> {
        results_store::repair(&self.out.join(RESULTS))?;
        let rows = results_store::read(&self.out.join(RESULTS))?;
        for t in &self.terrains {
            let mine = format!("|{}#{}|", t.name, t.fingerprint);
            let prefix = format!("|{}#", t.name);
            if let Some(r) = rows.iter().find(|r| r.key.contains(&prefix) && !r.key.contains(&mine)) {
                return Err(Error::data(
                    self.out.join(RESULTS),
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

    fn rows(&self) -> Result<Vec<results_store::ResultRow>> {
        results_store::read(&self.out.join(RESULTS))
    }

    fn save_config(&self) -> Result<()> {
        crate::atomic_file::write(&self.out.join(CONFIG_COPY), self.text.as_bytes())
    }

    /// Fig. 4 alone: the grid model's topology grid on the validation tail.
    pub fn run_grid(&self) -> Result<RunStats> {
        self.save_config()?;
        let cells: Vec<ModelRun> = selection::grid_cells(&self.config).into_iter().map(|c| c.2).collect();
        let trials = plan::selection_trials(&self.config, &self.terrains, &cells)?;
        runner::run(&trials, &self.kinds, &self.terrains, &self.out, "grid")
    }

    /// Everything: selection, the final trials and the spike trace.
    pub fn reproduce(&self) -> Result<Summary> {
        self.save_config()?;
        let c = &self.config;
        let mut sum = Summary::default();
        let cands: Vec<ModelRun> = c.models.iter().flat_map(|m| selection::structural_candidates(c, &m.name)).collect();
        let trials = plan::selection_trials(c, &self.terrains, &cands)?;
        sum.structure = runner::run(&trials, &self.kinds, &self.terrains, &self.out, "structure")?;

        let structures = selection::structures(c, &self.rows()?)?;
        let cands: Vec<ModelRun> = structures.iter().flat_map(|m| selection::ridge_candidates(c, m)).collect();
        let trials = plan::selection_trials(c, &self.terrains, &cands)?;
        sum.ridge = runner::run(&trials, &self.kinds, &self.terrains, &self.out, "ridge")?;

        sum.selected = selection::selected(c, &self.rows()?)?;
        let trials = plan::final_trials(c, &self.terrains, &sum.selected)?;
        sum.final_ = runner::run(&trials, &self.kinds, &self.terrains, &self.out, "test")?;

        if let Some(hook) = &self.spike_hook {
            let fig = sum.selected.iter().find(|m| m.name == c.figure_model()).expect("validated figure model");
            let t = &self.terrains[plan::terrain_index(&self.terrains, &c.scenarios.terrain)];
            let sp = plan::split(c, t.data.len(), false)?;
            if let Some(trace) = hook(fig, t, &sp, c.figures.seed)? {
                trace.write(&self.out.join("traces").join(SPIKES))?;
            }
        }
        Ok(sum)
    }
}
