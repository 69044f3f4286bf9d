//! The stages of a run, as pure functions of the results so far: the trials of a stage are
//! planned from the rows of the stages before it, so a stage is one step of a job array and the
//! step after it may start once every shard of it is done.
//!
//! ```text
//! reproduce:  structure → ridge → test → transfer → [ladder] → rung-0 → … → rung-(R−1) → frontier-test
//! grid:       grid
//! search:     rung-0 → … → rung-(R−1) → frontier-test      (one model at one budget)
//! ```
//!
//! `R` is `frontier.rungs`; the frontier stages exist only with a `[frontier]` section. Rung `r`
//! runs every search whose next rung is `r` (successive halving advances every search by one rung
//! per stage) and, at `r = 0`, the references' ridge candidates. A one-machine run executes the
//! same stages in the same order (`Harness::reproduce`), which is what makes a merge of shards
//! byte-identical to it (`super::merge`).

use crate::error::{Error, Result};
use crate::results::ResultRow;
use crate::selection::stages as selection;

use super::frontier;
use super::harness::Harness;
use super::plan::{self, Terrain, Trial};
use super::reference;

/// Which command's run: `reproduce`, `grid` or `search --model M --budget B`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Pipeline {
    Reproduce,
    Grid,
    Search { model: String, budget: usize },
}

/// One stage of a pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// The Fig. 4 grid alone (`resbench grid`).
    Grid,
    /// Structure selection: the grid and the search of the selection models, the others as given.
    Structure,
    /// Readout ridge selection on the chosen structures.
    Ridge,
    /// The selected models on test: every terrain clean, then the fault scenarios (and the
    /// gait-phase-only reference per terrain).
    Test,
    /// Table III: the selected models (and the reference) on the train → test sequences.
    Transfer,
    /// Table IV: the selected models (and the reference) on every ladder rung and its unseen run.
    Ladder,
    /// Frontier rung `r` of successive halving (rung 0 with the references' ridges).
    Rung(usize),
    /// The frontier's winners and references on test.
    FrontierTest,
}

impl Stage {
    /// The name on the command line and in shard folder names.
    pub fn name(&self) -> String {
        match self {
            Stage::Grid => "grid".into(),
            Stage::Structure => "structure".into(),
            Stage::Ridge => "ridge".into(),
            Stage::Test => "test".into(),
            Stage::Transfer => "transfer".into(),
            Stage::Ladder => "ladder".into(),
            Stage::Rung(r) => format!("rung-{r}"),
            Stage::FrontierTest => "frontier-test".into(),
        }
    }

    /// Parse a stage name (as [`Stage::name`] writes it).
    pub fn parse(s: &str) -> Option<Stage> {
        Some(match s {
            "grid" => Stage::Grid,
            "structure" => Stage::Structure,
            "ridge" => Stage::Ridge,
            "test" => Stage::Test,
            "transfer" => Stage::Transfer,
            "ladder" => Stage::Ladder,
            "frontier-test" => Stage::FrontierTest,
            _ => Stage::Rung(s.strip_prefix("rung-")?.parse().ok()?),
        })
    }

    /// Frontier stages run on the frontier's datasets.
    pub fn is_frontier(&self) -> bool {
        matches!(self, Stage::Rung(_) | Stage::FrontierTest)
    }
}

impl Pipeline {
    /// The tag stored with every shard (`reproduce`, `grid`, `search:MODEL@BUDGET`).
    pub fn tag(&self) -> String {
        match self {
            Pipeline::Reproduce => "reproduce".into(),
            Pipeline::Grid => "grid".into(),
            Pipeline::Search { model, budget } => format!("search:{model}@{budget}"),
        }
    }

    /// Parse a tag written by [`Pipeline::tag`].
    pub fn parse_tag(s: &str) -> Option<Pipeline> {
        match s {
            "reproduce" => Some(Pipeline::Reproduce),
            "grid" => Some(Pipeline::Grid),
            _ => {
                let (model, budget) = s.strip_prefix("search:")?.rsplit_once('@')?;
                Some(Pipeline::Search { model: model.into(), budget: budget.parse().ok()? })
            }
        }
    }

    /// The `(model, budget)` a search pipeline is restricted to.
    pub fn only(&self) -> Option<(&str, usize)> {
        match self {
            Pipeline::Search { model, budget } => Some((model.as_str(), *budget)),
            _ => None,
        }
    }

    /// The stages of this pipeline for the harness's config, in run order.
    pub fn stages(&self, h: &Harness) -> Vec<Stage> {
        let rungs = h.config.frontier.as_ref().map(|f| f.rungs);
        let frontier = |v: &mut Vec<Stage>| {
            if let Some(r) = rungs {
                v.extend((0..r).map(Stage::Rung));
                v.push(Stage::FrontierTest);
            }
        };
        match self {
            Pipeline::Grid => vec![Stage::Grid],
            Pipeline::Reproduce => {
                let mut v = vec![Stage::Structure, Stage::Ridge, Stage::Test, Stage::Transfer];
                if !h.config.ladder.is_empty() {
                    v.push(Stage::Ladder);
                }
                frontier(&mut v);
                v
            }
            Pipeline::Search { .. } => {
                let mut v = vec![];
                frontier(&mut v);
                v
            }
        }
    }

    /// The stage called `name`, or an error listing the pipeline's stages.
    pub fn stage(&self, h: &Harness, name: &str) -> Result<Stage> {
        let stages = self.stages(h);
        Stage::parse(name).filter(|s| stages.contains(s)).ok_or_else(|| {
            Error::param("--stage", name, &format!("one of {} (the stages of `{}` for this config)", names(&stages), self.tag()))
        })
    }
}

/// Stage names joined for messages.
pub fn names(stages: &[Stage]) -> String {
    stages.iter().map(Stage::name).collect::<Vec<_>>().join(", ")
}

/// The terrains a stage's trials index into.
pub fn terrains(h: &Harness, stage: Stage) -> &[Terrain] {
    match stage {
        _ if stage.is_frontier() => h.frontier_terrains().0,
        Stage::Transfer => h.transfers().0,
        Stage::Ladder => h.ladder().0,
        _ => h.terrains(),
    }
}

/// The trials of `stage` given the rows of the stages before it, in plan order (keys may repeat
/// and may already be in `rows`: the runner skips those).
pub fn plan(h: &Harness, p: &Pipeline, stage: Stage, rows: &[ResultRow]) -> Result<Vec<Trial>> {
    let c = &h.config;
    let t = terrains(h, stage);
    match stage {
        Stage::Grid => {
            let cells: Vec<_> = selection::grid_cells(c).into_iter().map(|c| c.2).collect();
            plan::selection_trials(c, t, &cells)
        }
        Stage::Structure => {
            let cands: Vec<_> = c.models.iter().flat_map(|m| selection::structural_candidates(c, &m.name)).collect();
            plan::selection_trials(c, t, &cands)
        }
        Stage::Ridge => {
            let cands: Vec<_> = selection::structures(c, rows)?.iter().flat_map(|m| selection::ridge_candidates(c, m)).collect();
            plan::selection_trials(c, t, &cands)
        }
        Stage::Test => {
            let mut trials = plan::final_trials(c, t, &selection::selected(c, rows)?)?;
            let splits = t.iter().map(|x| plan::split(c, x.data.len(), false)).collect::<Result<Vec<_>>>()?;
            trials.extend(reference::trials(c, t, &splits));
            Ok(trials)
        }
        Stage::Transfer => {
            let splits = h.transfers().1;
            let mut trials = plan::transfer_trials(c, t, splits, &selection::selected(c, rows)?);
            trials.extend(reference::trials(c, t, splits));
            Ok(trials)
        }
        Stage::Ladder => {
            let splits = h.ladder().1;
            let mut trials = plan::transfer_trials(c, t, splits, &selection::selected(c, rows)?);
            trials.extend(reference::trials(c, t, splits));
            Ok(trials)
        }
        Stage::Rung(r) => frontier::search_trials(c, h.kinds(), t, rows, p.only(), Some(r)),
        Stage::FrontierTest => frontier::test_trials(c, h.kinds(), t, rows, p.only()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stage_and_pipeline_names_parse_back() {
        for s in [Stage::Grid, Stage::Structure, Stage::Ridge, Stage::Test, Stage::Transfer, Stage::Ladder, Stage::Rung(0), Stage::Rung(12), Stage::FrontierTest] {
            assert_eq!(Stage::parse(&s.name()), Some(s));
        }
        assert_eq!(Stage::parse("rung-x"), None);
        assert_eq!(Stage::parse("selection"), None);
        for p in [Pipeline::Reproduce, Pipeline::Grid, Pipeline::Search { model: "a@b".into(), budget: 18 }] {
            assert_eq!(Pipeline::parse_tag(&p.tag()), Some(p));
        }
        assert_eq!(Pipeline::parse_tag("search:m@x"), None);
    }
}
