//! `--shard I/N` and `--stage S` shared by `reproduce`, `grid` and `search`: run one shard of
//! one stage into `<out>/shards/` (see `resbench slurm`, `resbench merge`).

use resbench::experiment::shard::{self, Shard};
use resbench::experiment::stages::{self, Pipeline};
use resbench::experiment::Harness;

#[derive(clap::Args, Debug, Clone, Default)]
pub struct ShardArgs {
    /// Run only shard I of N (0 ≤ I < N) of one stage, into <out>/shards/ (a job-array task;
    /// `resbench slurm` writes the scripts, `resbench merge` joins the shards).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// The stage of the shard: structure, ridge, test, rung-R, frontier-test (reproduce);
    /// grid (grid); rung-R, frontier-test (search). Each needs every shard of the earlier ones.
    #[arg(long, requires = "shard")]
    pub stage: Option<String>,
}

/// Run the shard if `--shard` was given; `Ok(false)` if not.
pub fn run(a: &ShardArgs, h: &Harness, p: &Pipeline) -> resbench::Result<bool> {
    let Some(sh) = a.shard else { return Ok(false) };
    let all = p.stages(h);
    let stage = match &a.stage {
        Some(s) => p.stage(h, s)?,
        None if all.len() == 1 => all[0],
        None => return Err(resbench::Error::param("--stage", "(none)", &format!("one of {} with --shard", stages::names(&all)))),
    };
    let r = shard::run(h, p, stage, sh)?;
    outln!(
        "{} shard {}/{}: {} trials: {} run, {} already in {}",
        stage.name(),
        sh.index,
        sh.count,
        r.planned,
        r.ran,
        r.skipped,
        h.out().join(shard::SHARDS).display()
    );
    Ok(true)
}
