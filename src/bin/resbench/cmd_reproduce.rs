use std::path::PathBuf;
use std::time::Instant;

use resbench::experiment::regenerate::regenerate_datasets;
use resbench::experiment::stages::Pipeline;
use resbench::experiment::{Config, Harness, Kinds};

use crate::shard_args::{self, ShardArgs};

#[derive(clap::Args)]
pub struct Args {
    /// Experiment config (TOML).
    #[arg(long, default_value = "configs/paper.toml")]
    config: PathBuf,
    /// Output directory (results, tables, figures, REPORT.md).
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    /// Regenerate the datasets with the simulator first.
    #[arg(long)]
    regenerate_datasets: bool,
    /// Recompute every trial from scratch into a scratch directory and compare with the results
    /// in --out (trial by trial, byte for byte; tables without their measured time columns);
    /// --out is not touched. Fails if anything differs.
    #[arg(long, conflicts_with = "regenerate_datasets")]
    check: bool,
    /// Scratch directory of --check (default: a new directory under the system temp dir; kept
    /// when something differs, removed otherwise).
    #[arg(long, requires = "check")]
    check_dir: Option<PathBuf>,
    /// After the run, drop the rows of results.csv (and timings.csv, training.csv) that no stage
    /// of this config plans any more (a model, dataset or search taken out of the config) and
    /// write the rest in the order a run from scratch writes them.
    #[arg(long, conflicts_with = "check")]
    prune: bool,
    #[command(flatten)]
    shard: ShardArgs,
}

pub fn main(a: Args) -> resbench::Result<()> {
    let start = Instant::now();
    if a.regenerate_datasets && a.shard.shard.is_some() {
        return Err(resbench::Error::param("--regenerate-datasets", "with --shard", "no regeneration in a shard (regenerate once, before the array)"));
    }
    if a.regenerate_datasets {
        regenerate_datasets(&Config::load(&a.config)?)?;
    }
    if a.check {
        return check(&a, start);
    }
    let h = Harness::new(&a.config, &a.out, Kinds::registry())?;
    if shard_args::run(&a.shard, &h, &Pipeline::Reproduce)? {
        return Ok(());
    }
    if a.prune && a.shard.shard.is_some() {
        return Err(resbench::Error::param("--prune", "with --shard", "prune after `resbench merge`, on the whole run"));
    }
    let s = h.reproduce()?;
    if a.prune {
        let p = resbench::experiment::merge::prune(&h, &Pipeline::Reproduce)?;
        outln!("pruned: {} rows kept, {} rows no stage plans dropped", p.kept, p.dropped);
    }
    for (stage, r) in [("selection (structure)", s.structure), ("selection (ridge)", s.ridge), ("test", s.final_), ("transfer (Table III)", s.transfer), ("ladder (Table IV)", s.ladder), ("frontier (search)", s.frontier.search), ("frontier (test)", s.frontier.test)] {
        outln!("{stage:<22} {} trials: {} run, {} already in results.csv", r.planned, r.ran, r.skipped);
    }
    resbench::diagnostics::suite::write(&h.config, h.kinds(), &s.selected, &a.out)?;
    if !h.config.ladder.is_empty() {
        resbench::diagnostics::ladder::write(&h.config, h.kinds(), &s.selected, &h.ladder_runs(), &a.out)?;
    }
    let report = resbench::report::write_all(&a.out)?;
    outln!("report: {} ({:.1} s)", report.display(), start.elapsed().as_secs_f64());
    Ok(())
}

/// `reproduce --check`: everything recomputed into a scratch directory, then compared.
fn check(a: &Args, start: Instant) -> resbench::Result<()> {
    use resbench::results::compare;
    let committed = a.out.join(resbench::results::RESULTS);
    if !committed.exists() {
        return Err(resbench::Error::data(&committed, "no results to check against; run `resbench reproduce` first (or pass --out DIR)"));
    }
    let dir = a.check_dir.clone().unwrap_or_else(|| std::env::temp_dir().join(format!("resbench-check-{}", std::process::id())));
    if dir.join(resbench::results::RESULTS).exists() {
        return Err(resbench::Error::data(&dir, "already holds results; --check recomputes from scratch: give an empty --check-dir"));
    }
    outln!("recomputing every trial of {} into {} …", a.config.display(), dir.display());
    let h = Harness::new(&a.config, &dir, Kinds::registry())?;
    let s = h.reproduce()?;
    resbench::diagnostics::suite::write(&h.config, h.kinds(), &s.selected, &dir)?;
    if !h.config.ladder.is_empty() {
        resbench::diagnostics::ladder::write(&h.config, h.kinds(), &s.selected, &h.ladder_runs(), &dir)?;
    }
    resbench::report::write_all(&dir)?;
    let c = compare::results(&committed, &dir.join(resbench::results::RESULTS))?;
    let total = c.matched + c.differing.len() + c.only_reference.len();
    outln!("{}: {} of {} trials match byte for byte", committed.display(), c.matched, total);
    for (k, cols) in c.differing.iter().take(10) {
        outln!("  differs: {k} (columns {})", cols.join(", "));
    }
    for k in c.only_reference.iter().take(10) {
        outln!("  only in {}: {k}", committed.display());
    }
    for k in c.only_recomputed.iter().take(10) {
        outln!("  not in {}: {k}", committed.display());
    }
    let mut tables_ok = true;
    let tables = resbench::report::TABLES.iter().copied().chain(["frontier.csv", "frontier_search.csv", resbench::diagnostics::suite::FILE, resbench::diagnostics::ladder::FILE]);
    for t in tables {
        let (x, y) = (a.out.join(t), dir.join(t));
        let verdict = match (x.exists(), y.exists()) {
            (true, true) if compare::same_table(&x, &y)? => "identical",
            (true, true) => "DIFFERS",
            (false, false) => continue,
            (true, false) => "only in --out",
            (false, true) => "missing in --out",
        };
        tables_ok &= verdict == "identical";
        outln!("  {t:<22} {verdict}");
    }
    outln!("check took {:.1} s", start.elapsed().as_secs_f64());
    if c.all_match() && tables_ok {
        let _ = std::fs::remove_dir_all(&dir);
        outln!("the results in {} are what this code computes", a.out.display());
        Ok(())
    } else {
        Err(resbench::Error::data(&a.out, format!("differs from a fresh computation (kept in {} for inspection)", dir.display())))
    }
}
