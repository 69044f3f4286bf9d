//! `resbench search --model NAME --budget N`: one frontier search (successive halving on the
//! validation tail, then the winner on test), resumable, through the harness runner.

use std::path::PathBuf;

use resbench::experiment::stages::Pipeline;
use resbench::experiment::{Harness, Kinds};

use crate::shard_args::{self, ShardArgs};
use resbench::Error;

#[derive(clap::Args)]
pub struct Args {
    /// Model to search: the name of one of the config's [[models]] (a kind with a search space).
    #[arg(long)]
    model: String,
    /// Neuron budget (LSM: n_exc + n_inh; ESN: units).
    #[arg(long)]
    budget: usize,
    /// Experiment config (TOML); its [frontier] section gives trials, rungs and datasets.
    #[arg(long, default_value = "configs/paper.toml")]
    config: PathBuf,
    /// Rung-0 candidates (overrides frontier.trials).
    #[arg(long)]
    trials: Option<usize>,
    /// Search seed (overrides frontier.seed).
    #[arg(long)]
    seed: Option<u64>,
    /// Output directory.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    #[command(flatten)]
    shard: ShardArgs,
}

/// The config text with the model and budget in `[frontier]` (created from the selection
/// terrain if absent) and the overrides applied, so the saved copy describes what ran.
fn edited(a: &Args) -> resbench::Result<String> {
    edited_text(&a.config, &a.model, a.budget, a.trials, a.seed)
}

/// [`edited`] from its parts (also for `resbench slurm`).
pub fn edited_text(config: &std::path::Path, model: &str, budget: usize, trials: Option<usize>, seed: Option<u64>) -> resbench::Result<String> {
    let text = std::fs::read_to_string(config).map_err(|e| Error::io(config, e))?;
    let cerr = |msg: String| Error::Config { file: config.to_path_buf(), msg };
    let mut doc: toml::Table = text.parse().map_err(|e: toml::de::Error| cerr(e.to_string()))?;
    let c = resbench::experiment::Config::parse(&text, config)?;
    let fr = doc.entry("frontier").or_insert_with(|| {
        let d = c.datasets.iter().find(|d| d.name == c.protocol.select_terrain).expect("validated select_terrain");
        let mut t = toml::Table::new();
        t.insert("models".into(), toml::Value::Array(vec![]));
        t.insert("budgets".into(), toml::Value::Array(vec![]));
        t.insert("trials".into(), toml::Value::Integer(12));
        let mut ds = toml::Table::new();
        ds.insert("name".into(), d.name.clone().into());
        ds.insert("path".into(), d.path.display().to_string().into());
        t.insert("datasets".into(), toml::Value::Array(vec![ds.into()]));
        toml::Value::Table(t)
    });
    let fr = fr.as_table_mut().ok_or_else(|| cerr("key `frontier`: expected a table".into()))?;
    let mut push = |key: &str, v: toml::Value| -> resbench::Result<()> {
        let arr = fr.entry(key).or_insert_with(|| toml::Value::Array(vec![]));
        let arr = arr.as_array_mut().ok_or_else(|| cerr(format!("key `frontier.{key}`: expected an array")))?;
        if !arr.contains(&v) {
            arr.push(v);
        }
        Ok(())
    };
    push("models", model.to_string().into())?;
    push("budgets", toml::Value::Integer(budget as i64))?;
    if let Some(t) = trials {
        fr.insert("trials".into(), toml::Value::Integer(t as i64));
    }
    if let Some(s) = seed {
        fr.insert("seed".into(), toml::Value::Integer(s as i64));
    }
    toml::to_string(&doc).map_err(|e| cerr(e.to_string()))
}

pub fn main(a: Args) -> resbench::Result<()> {
    let text = edited(&a)?;
    let h = Harness::from_text(&text, &a.config, &a.out, Kinds::registry())?;
    if shard_args::run(&a.shard, &h, &Pipeline::Search { model: a.model.clone(), budget: a.budget })? {
        return Ok(());
    }
    h.save_config()?;
    let r = h.run_frontier(Some((&a.model, a.budget)))?;
    outln!("search: {} trials: {} run, {} already in results.csv", r.search.planned, r.search.ran, r.search.skipped);
    outln!("test:   {} trials: {} run, {} already in results.csv", r.test.planned, r.test.ran, r.test.skipped);
    let report = resbench::report::write_all(&a.out)?;
    outln!("frontier.csv, frontier_search.csv and fig_frontier.svg in {}; report: {}", a.out.display(), report.display());
    Ok(())
}
