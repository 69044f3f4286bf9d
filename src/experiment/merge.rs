//! Merge shards (`super::shard`) into the `results.csv` a one-machine run writes, byte for byte.
//!
//! A one-machine run appends, stage by stage, the trials of the stage's plan that are not yet
//! in the file, in plan order (`super::runner`). [`replay`] does the same with the shards' rows
//! as the source instead of computing them: for every stage of the pipeline it plans the stage
//! from the rows replayed so far (`super::stages::plan`), and takes each pending trial's row
//! from the pool of shard rows. Rows are pure functions of their trial, so the result equals the
//! one-machine file. A trial missing from the pool stops the replay with the stage, the shard
//! that should have run it and its key; a key in two shard folders, a row no stage asks for, and
//! shards of another version or config are refused.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::reservoir::Epoch;
use crate::results::store::{self, ResultRow, Timing, RESULTS, TIMINGS, TRAINING};

use super::harness::Harness;
use super::shard::{self, Found};
use super::stages::{self, Pipeline, Stage};

/// Keys listed in full in an error before "… and N more".
const SHOWN: usize = 12;

/// The rows of a set of shard folders, by key.
#[derive(Debug, Default)]
pub struct Pool {
    rows: HashMap<String, (ResultRow, usize)>,
    timings: HashMap<String, Timing>,
    /// Training curves of models that train their own weights, by key.
    curves: HashMap<String, Vec<Epoch>>,
    dirs: Vec<PathBuf>,
}

impl Pool {
    /// Read the rows and timings of `found` (a torn last line of a killed shard is dropped; its
    /// trial counts as missing). A key in two folders is an error naming both.
    pub fn read(found: &[Found]) -> Result<Pool> {
        Pool::read_dirs(&found.iter().map(|f| f.dir.clone()).collect::<Vec<_>>())
    }

    /// As [`Pool::read`], from result folders (shard folders or a whole run's `--out`).
    pub fn read_dirs(dirs: &[PathBuf]) -> Result<Pool> {
        let mut pool = Pool::default();
        let mut dups = vec![];
        for (i, dir) in dirs.iter().enumerate() {
            let (res, tim) = (dir.join(RESULTS), dir.join(TIMINGS));
            store::repair(&res)?;
            store::repair(&tim)?;
            for r in store::read(&res)? {
                match pool.rows.get(&r.key) {
                    Some((_, j)) => dups.push(format!("{}\n    in {} and {}", r.key, dirs[*j].display(), dir.display())),
                    None => {
                        pool.rows.insert(r.key.clone(), (r, i));
                    }
                }
            }
            for t in store::read_timings(&tim)? {
                pool.timings.insert(t.key.clone(), t);
            }
            let cur = dir.join(TRAINING);
            store::repair(&cur)?;
            let mut mine: HashMap<String, Vec<Epoch>> = HashMap::new();
            for (k, e) in store::read_curves(&cur)? {
                mine.entry(k).or_default().push(e);
            }
            pool.curves.extend(mine);
            pool.dirs.push(dir.clone());
        }
        if !dups.is_empty() {
            return Err(Error::data(
                dirs[0].parent().unwrap_or(&dirs[0]),
                format!("{} trials are in two shard folders (shards of two runs with different N?); keep one set:\n  {}", dups.len(), listed(&dups)),
            ));
        }
        Ok(pool)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// No rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
}

fn listed(items: &[String]) -> String {
    let mut s = items.iter().take(SHOWN).cloned().collect::<Vec<_>>().join("\n  ");
    if items.len() > SHOWN {
        s.push_str(&format!("\n  … and {} more", items.len() - SHOWN));
    }
    s
}

/// The shard count of each step among `found` (where all its folders agree).
fn counts(found: &[Found]) -> HashMap<usize, usize> {
    let mut n: HashMap<usize, Option<usize>> = HashMap::new();
    for f in found {
        let e = n.entry(f.meta.step).or_insert(Some(f.meta.shards));
        if *e != Some(f.meta.shards) {
            *e = None;
        }
    }
    n.into_iter().filter_map(|(s, c)| Some((s, c?))).collect()
}

/// The rows a one-machine run has after `stages` (module doc), from the pool of the shard
/// folders `found`; an incomplete stage names the shard that should have run each missing key.
pub fn replay(h: &Harness, p: &Pipeline, stages: &[Stage], pool: &Pool, found: &[Found]) -> Result<Vec<ResultRow>> {
    let counts = counts(found);
    let mut out: Vec<ResultRow> = vec![];
    let mut have: HashSet<String> = HashSet::new();
    for (step, &stage) in stages.iter().enumerate() {
        let trials = stages::plan(h, p, stage, &out)?;
        let todo = shard::pending(&trials, &have);
        let mut missing = vec![];
        for (i, t) in todo.iter().enumerate() {
            match pool.rows.get(&t.key) {
                Some((r, _)) => {
                    have.insert(t.key.clone());
                    out.push(r.clone());
                }
                None => missing.push(i),
            }
        }
        if missing.is_empty() {
            continue;
        }
        let owner = match counts.get(&step) {
            Some(&n) => Some((shard::owners(h, stage, &todo, n)?, n)),
            None => None,
        };
        let lines: Vec<String> = missing
            .iter()
            .map(|&i| match &owner {
                Some((o, n)) => format!("{} (shard {} of {n}: {})", todo[i].key, o[i], shard::dir_name(step, stage, shard::Shard { index: o[i], count: *n })),
                None => format!("{} (no shard folders of this stage, or of several shard counts)", todo[i].key),
            })
            .collect();
        return Err(Error::data(
            h.out().join(shard::SHARDS),
            format!(
                "stage `{}` is incomplete: {} of its {} trials are missing (rerun those shards; they resume):\n  {}",
                stage.name(),
                missing.len(),
                todo.len(),
                listed(&lines)
            ),
        ));
    }
    Ok(out)
}

/// What [`prune`] kept and dropped.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Pruned {
    pub kept: usize,
    pub dropped: usize,
}

/// Keep only the rows of `<out>/results.csv` that a stage of `p` plans for this config, with
/// their timings and training curves, in the order a one-machine run writes them; drop the rest
/// (trials of models, datasets or searches removed from the config). Every planned trial must be
/// in the file (run the pipeline first). Rows are pure functions of their trial, so the file is
/// then the one a run from scratch writes. Traces are left alone.
pub fn prune(h: &Harness, p: &Pipeline) -> Result<Pruned> {
    let results = h.out().join(RESULTS);
    let pool = Pool::read_dirs(&[h.out().to_path_buf()])?;
    let rows = replay(h, p, &p.stages(h), &pool, &[]).map_err(|e| Error::data(&results, format!("cannot prune before every planned trial is in the file: {e}")))?;
    let dropped = pool.len() - rows.len();
    if dropped > 0 {
        write_run(h.out(), &rows, &pool)?;
    }
    Ok(Pruned { kept: rows.len(), dropped })
}

/// Write `rows` (in order) with their timings and training curves from `pool` into `out`.
fn write_run(out: &Path, rows: &[ResultRow], pool: &Pool) -> Result<()> {
    let results = out.join(RESULTS);
    crate::atomic_file::write(&results, &store::file_bytes(&results, rows)?)?;
    let timings = out.join(TIMINGS);
    let tim: Vec<&Timing> = rows.iter().filter_map(|r| pool.timings.get(&r.key)).collect();
    crate::atomic_file::write(&timings, &store::timings_bytes(&timings, &tim)?)?;
    let curves: Vec<(&str, &[Epoch])> = rows.iter().filter_map(|r| pool.curves.get(&r.key).map(|c| (r.key.as_str(), c.as_slice()))).collect();
    let training = out.join(TRAINING);
    if !curves.is_empty() {
        crate::atomic_file::write(&training, &store::curves_bytes(&training, &curves)?)?;
    } else if training.exists() {
        std::fs::remove_file(&training).map_err(|e| Error::io(&training, e))?;
    }
    Ok(())
}

/// What a merge wrote.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Merged {
    /// Rows in the merged `results.csv`.
    pub rows: usize,
    /// Shard folders read.
    pub shards: usize,
    /// Trace files copied into `<out>/traces/`.
    pub traces: usize,
    /// The pipeline the shards belong to.
    pub pipeline: String,
}

/// The pipeline of a set of shard folders (all the same, else an error naming two that differ).
pub fn pipeline_of(found: &[Found]) -> Result<Pipeline> {
    let first = found.first().ok_or_else(|| Error::data("shards", "no shard folders found"))?;
    if let Some(f) = found.iter().find(|f| f.meta.pipeline != first.meta.pipeline) {
        return Err(Error::data(
            f.dir.join(shard::META),
            format!("a shard of `{}`, but {} is one of `{}`: merge one run at a time", f.meta.pipeline, first.dir.display(), first.meta.pipeline),
        ));
    }
    Pipeline::parse_tag(&first.meta.pipeline)
        .ok_or_else(|| Error::data(first.dir.join(shard::META), format!("unknown pipeline `{}`", first.meta.pipeline)))
}

/// Merge `found` into `<out>/results.csv` and `timings.csv`, and copy their traces into
/// `<out>/traces/`. An existing `results.csv` must agree with the merge row for row.
pub fn merge(h: &Harness, found: &[Found]) -> Result<Merged> {
    let p = pipeline_of(found)?;
    for f in found {
        shard::check(f, h, &p)?;
    }
    let pool = Pool::read(found)?;
    let rows = replay(h, &p, &p.stages(h), &pool, found)?;
    let used: HashSet<&str> = rows.iter().map(|r| r.key.as_str()).collect();
    let mut extra: Vec<String> = pool
        .rows
        .iter()
        .filter(|(k, _)| !used.contains(k.as_str()))
        .map(|(k, (_, i))| format!("{k}\n    in {}", pool.dirs[*i].display()))
        .collect();
    if !extra.is_empty() {
        extra.sort();
        return Err(Error::data(
            h.out().join(shard::SHARDS),
            format!("{} rows belong to no stage of this config (stale shards of an earlier run?):\n  {}", extra.len(), listed(&extra)),
        ));
    }
    let results = h.out().join(RESULTS);
    store::repair(&results)?;
    let lines: Vec<String> = rows.iter().map(ResultRow::to_line).collect();
    let mine: HashMap<&str, &str> = rows.iter().zip(&lines).map(|(r, l)| (r.key.as_str(), l.as_str())).collect();
    for r in store::read(&results)? {
        if mine.get(r.key.as_str()) != Some(&r.to_line().as_str()) {
            return Err(Error::data(&results, format!("row `{}` is not the shards' row for that trial; move the file away to merge", r.key)));
        }
    }
    write_run(h.out(), &rows, &pool)?;
    let traces = copy_traces(found, &h.out().join("traces"))?;
    Ok(Merged { rows: rows.len(), shards: found.len(), traces, pipeline: p.tag() })
}

fn copy_traces(found: &[Found], to: &Path) -> Result<usize> {
    let mut n = 0;
    for f in found {
        let dir = f.dir.join("traces");
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        let mut files: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.is_file() && !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.'))).collect();
        files.sort();
        for src in files {
            let bytes = std::fs::read(&src).map_err(|e| Error::io(&src, e))?;
            crate::atomic_file::write(&to.join(src.file_name().expect("a file")), &bytes)?;
            n += 1;
        }
    }
    Ok(n)
}
