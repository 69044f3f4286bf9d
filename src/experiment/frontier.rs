//! The frontier stages of the harness: ask the (pure) search of `crate::selection::frontier`
//! what is pending, run those trials, and ask again, rung by rung; then the winners and the
//! references on test with `test_seeds` seeds.
//!
//! Every trial goes through the runner (`runner::run`), so it is appended to the results store,
//! skipped when already there (resumable), computed in parallel and deterministic whatever the
//! thread count.

use std::path::Path;

use crate::config::{Config, ModelRun};
use crate::error::{Error, Result};
use crate::reservoir::Kinds;
use crate::results::store::{self, RESULTS};
use crate::results::ResultRow;
use crate::scenario::Scenario;
use crate::selection::frontier::{references, trajectories, Search};

use super::plan::{self, Terrain, Trial};
use super::runner::{self, RunStats};

/// What the frontier run did.
#[derive(Debug, Clone, Default)]
pub struct FrontierRun {
    /// Search and reference-ridge trials (validation tail).
    pub search: RunStats,
    /// Test trials of the winners and references.
    pub test: RunStats,
    /// Datasets skipped because their file is missing.
    pub skipped: Vec<String>,
}

/// Add `b`'s counts to `a`.
pub fn add(a: &mut RunStats, b: RunStats) {
    a.planned += b.planned;
    a.skipped += b.skipped;
    a.ran += b.ran;
}

/// The pending search trials given `rows`: every search's next rung (or only `(model, budget)`'s)
/// and, unless `only`, the references' ridge candidates. With `rung = Some(r)`, only searches
/// whose next rung is `r` (and the references for `r = 0`): one array step of a sharded run.
pub fn search_trials(
    config: &Config,
    kinds: &Kinds,
    terrains: &[Terrain],
    rows: &[ResultRow],
    only: Option<(&str, usize)>,
    rung: Option<usize>,
) -> Result<Vec<Trial>> {
    let wanted = |s: &Search| only.is_none_or(|(m, b)| s.model == m && s.budget == b) && rung.is_none_or(|r| s.rungs.len() == r);
    let ti_of = |name: &str| terrains.iter().position(|t| t.name == name);
    let mut trials = vec![];
    for s in trajectories(config, kinds, rows)?.iter().filter(|s| wanted(s)) {
        let (Some(ti), Some((cands, seeds))) = (ti_of(&s.dataset), &s.pending) else { continue };
        for c in cands {
            for seed in 1..=*seeds {
                trials.push(clean(config, terrains, c, ti, seed, true)?);
            }
        }
    }
    if only.is_none() && rung.is_none_or(|r| r == 0) {
        for r in references(config, kinds, rows)? {
            let Some(ti) = ti_of(&r.dataset) else { continue };
            for c in &r.pending {
                for seed in 1..=config.protocol.selection_seeds {
                    trials.push(clean(config, terrains, c, ti, seed, true)?);
                }
            }
        }
    }
    Ok(trials)
}

fn clean(config: &Config, terrains: &[Terrain], m: &ModelRun, ti: usize, seed: u64, val: bool) -> Result<Trial> {
    let sp = plan::split(config, terrains[ti].data.len(), val)?;
    Ok(plan::trial(m, terrains, ti, Scenario::Clean, false, seed, sp, None))
}

/// The test trials of the winners (and, unless `only`, of the references) given `rows`; an
/// error if a search on an existing dataset did not finish.
pub fn test_trials(config: &Config, kinds: &Kinds, terrains: &[Terrain], rows: &[ResultRow], only: Option<(&str, usize)>) -> Result<Vec<Trial>> {
    let Some(fr) = &config.frontier else { return Ok(vec![]) };
    let wanted = |s: &Search| only.is_none_or(|(m, b)| s.model == m && s.budget == b);
    let ti_of = |name: &str| terrains.iter().position(|t| t.name == name);
    let mut finals: Vec<(ModelRun, usize)> = vec![];
    for s in trajectories(config, kinds, rows)?.iter().filter(|s| wanted(s)) {
        if let (Some(ti), Some((w, _))) = (ti_of(&s.dataset), &s.winner) {
            finals.push((w.clone(), ti));
        } else if ti_of(&s.dataset).is_some() {
            return Err(Error::numerical("frontier search", format!("`{}` at budget {} on `{}` did not finish", s.model, s.budget, s.dataset)));
        }
    }
    if only.is_none() {
        for r in references(config, kinds, rows)? {
            if let (Some(ti), Some((m, _))) = (ti_of(&r.dataset), &r.chosen) {
                finals.push((m.clone(), ti));
            }
        }
    }
    let mut trials = vec![];
    for (m, ti) in &finals {
        for seed in 1..=fr.test_seeds {
            trials.push(clean(config, terrains, m, *ti, seed, false)?);
        }
    }
    Ok(trials)
}

/// Run the frontier of `config` on `terrains` (the frontier datasets that exist): every search
/// (or only `(model, budget)`), the references (unless `only`), then the test runs.
pub fn run(config: &Config, kinds: &Kinds, terrains: &[Terrain], out: &Path, only: Option<(&str, usize)>) -> Result<FrontierRun> {
    let mut done = FrontierRun::default();
    let Some(fr) = &config.frontier else { return Ok(done) };
    for _ in 0..fr.rungs + 2 {
        let rows = store::read(&out.join(RESULTS))?;
        let trials = search_trials(config, kinds, terrains, &rows, only, None)?;
        if trials.is_empty() {
            break;
        }
        add(&mut done.search, runner::run(&trials, kinds, terrains, out, "search")?);
    }
    let rows = store::read(&out.join(RESULTS))?;
    let trials = test_trials(config, kinds, terrains, &rows, only)?;
    done.test = runner::run(&trials, kinds, terrains, out, "frontier")?;
    Ok(done)
}
