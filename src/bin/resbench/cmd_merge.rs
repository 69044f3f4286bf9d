//! `resbench merge [--out DIR] [SHARD_DIRS…]`: join the shards of a run into `results.csv`
//! (byte-identical to a one-machine run of the same config), then finish what the one-machine
//! command does after its trials: the spike trace and diagnostics (`reproduce`) and the report.

use std::path::PathBuf;

use resbench::experiment::merge;
use resbench::experiment::shard;
use resbench::experiment::stages::Pipeline;
use resbench::experiment::{Harness, Kinds};
use resbench::results::store::{self, RESULTS};
use resbench::results::CONFIG_COPY;
use resbench::Error;

#[derive(clap::Args)]
pub struct Args {
    /// Output directory: results.csv, timings.csv, traces and the report are written here.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    /// The run's config; default: <out>/config.toml, else the first folder's (every shard saves it).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Do not write the report (results.csv, timings.csv and traces only).
    #[arg(long)]
    no_report: bool,
    /// Folders with shards: output directories of shard runs, or their shards/ folders.
    /// Default: <out>.
    dirs: Vec<PathBuf>,
}

pub fn main(a: Args) -> resbench::Result<()> {
    let dirs = if a.dirs.is_empty() { vec![a.out.clone()] } else { a.dirs.clone() };
    let mut found = vec![];
    for d in &dirs {
        found.extend(shard::find(d)?);
    }
    let config = match &a.config {
        Some(c) => c.clone(),
        None => std::iter::once(&a.out)
            .chain(&dirs)
            .map(|d| d.join(CONFIG_COPY))
            .find(|p| p.exists())
            .ok_or_else(|| Error::data(a.out.join(CONFIG_COPY), "no config copy next to the shards: pass --config"))?,
    };
    let text = std::fs::read_to_string(&config).map_err(|e| Error::io(&config, e))?;
    let h = Harness::from_text(&text, &config, &a.out, Kinds::registry())?;
    let m = merge::merge(&h, &found)?;
    h.save_config()?;
    outln!(
        "merged {} rows of `{}` from {} shard folders into {} ({} trace files)",
        m.rows,
        m.pipeline,
        m.shards,
        a.out.join(RESULTS).display(),
        m.traces
    );
    if a.no_report {
        return Ok(());
    }
    if merge::pipeline_of(&found)? == Pipeline::Reproduce {
        let rows = store::read(&a.out.join(RESULTS))?;
        let selected = resbench::selection::stages::selected(&h.config, &rows)?;
        let fig = selected.iter().find(|m| m.name == h.config.figure_model()).expect("validated figure model");
        h.write_spike_trace(fig)?;
        resbench::diagnostics::suite::write(&h.config, h.kinds(), &selected, &a.out)?;
    }
    let report = resbench::report::write_all(&a.out)?;
    outln!("report: {}", report.display());
    Ok(())
}
