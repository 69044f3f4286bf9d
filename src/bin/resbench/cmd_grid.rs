use std::path::PathBuf;

use resbench::experiment::stages::Pipeline;
use resbench::experiment::{Harness, Kinds};

use crate::shard_args::{self, ShardArgs};

#[derive(clap::Args)]
pub struct Args {
    /// Experiment config (TOML) with a [grid] section.
    #[arg(long, default_value = "configs/paper.toml")]
    config: PathBuf,
    /// Output directory.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    #[command(flatten)]
    shard: ShardArgs,
}

pub fn main(a: Args) -> resbench::Result<()> {
    let h = Harness::new(&a.config, &a.out, Kinds::registry())?;
    if h.config.grid.is_none() {
        return Err(resbench::Error::Config { file: a.config, msg: "no [grid] section".into() });
    }
    if shard_args::run(&a.shard, &h, &Pipeline::Grid)? {
        return Ok(());
    }
    let r = h.run_grid()?;
    outln!("grid: {} trials: {} run, {} already in results.csv", r.planned, r.ran, r.skipped);
    let report = resbench::report::write_all(&a.out)?;
    outln!("grid.csv and fig4_grid.svg in {}; report: {}", a.out.display(), report.display());
    Ok(())
}
