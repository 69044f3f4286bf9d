//! Table IV, the sensing ladder (docs/protocol.md §14, docs/robot.md §8): `[[ladder]]` entries
//! name a rung of the simulator's ladder (`sim::ladder`) and its two runs (other seeds). Every
//! selected model of Table I is tested on run 1's test part (its chronological split, as Table
//! I) and on run 2's test part after training on run 1's training part (an unseen run, as Table
//! III), over every seed.
//!
//! Terrain names (part of every trial key): a run whose path is already a `[[datasets]]` or
//! `[[held_out]]` entry keeps that entry's name, so that the rung shares its trials with Tables
//! I and III; otherwise run 1 is named after the rung and run 2 `<rung>_run2`.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::entries::{bad, DatasetConfig};
use crate::error::Result;
use crate::sim::ladder;

/// One rung: `{ rung = "backlash", run1 = "datasets/…_run1.csv", run2 = "datasets/…_run2.csv" }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LadderConfig {
    /// The simulator rung (`sim::ladder::RUNGS` name: paper, servo, …, rough_ground).
    pub rung: String,
    /// The run whose chronological split gives the rung's test column (and trains the unseen-run test).
    pub run1: PathBuf,
    /// Another run of the same rung (another seed): the unseen-run test set.
    pub run2: PathBuf,
}

/// The terrain names of one rung: run 1, run 2, and the run 1 → run 2 sequence.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RungNames {
    /// The rung.
    pub rung: String,
    /// Run 1's terrain name.
    pub run1: String,
    /// Run 2's terrain name.
    pub run2: String,
    /// The run 1 → run 2 sequence's terrain name (`run1>run2`, `plan::Terrain::transfer`).
    pub unseen: String,
}

/// The names of every rung of `ladder` (module docs), given the config's datasets.
pub fn names(ladder: &[LadderConfig], datasets: &[DatasetConfig], held_out: &[DatasetConfig]) -> Vec<RungNames> {
    let known = |p: &Path| datasets.iter().chain(held_out).find(|d| d.path == p).map(|d| d.name.clone());
    ladder
        .iter()
        .map(|l| {
            let run1 = known(&l.run1).unwrap_or_else(|| l.rung.clone());
            let run2 = known(&l.run2).unwrap_or_else(|| format!("{}_run2", l.rung));
            RungNames { rung: l.rung.clone(), unseen: format!("{run1}>{run2}"), run1, run2 }
        })
        .collect()
}

/// Check the entries: known rungs, in the simulator's order, each once, two distinct runs,
/// names that clash with no other dataset.
pub fn validate(ladder: &[LadderConfig], datasets: &[DatasetConfig], held_out: &[DatasetConfig], f: &Path) -> Result<()> {
    let mut last = None;
    for l in ladder {
        let k = ladder::index(&l.rung).map_err(|e| bad(f, "ladder.rung", &l.rung, &e.to_string()))?;
        if last.is_some_and(|p| k <= p) {
            return Err(bad(f, "ladder.rung", &l.rung, "rungs in the simulator's order, each once (sim::ladder: paper, servo, …, rough_ground)"));
        }
        last = Some(k);
        if l.run1 == l.run2 {
            return Err(bad(f, "ladder.run2", l.run2.display(), "another run than run1 (another seed)"));
        }
    }
    let all = names(ladder, datasets, held_out);
    for (i, n) in all.iter().enumerate() {
        let own = |name: &str, path: &Path| datasets.iter().chain(held_out).any(|d| d.name == name && d.path != path);
        if own(&n.run1, &ladder[i].run1) || own(&n.run2, &ladder[i].run2) {
            return Err(bad(f, "ladder.rung", &n.rung, "a rung whose name (and `<rung>_run2`) is not another dataset's name"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn d(name: &str, path: &str) -> DatasetConfig {
        DatasetConfig { name: name.into(), path: path.into(), group: None }
    }

    fn l(rung: &str, a: &str, b: &str) -> LadderConfig {
        LadderConfig { rung: rung.into(), run1: a.into(), run2: b.into() }
    }

    #[test]
    fn names_reuse_table_datasets_and_bad_entries_name_the_key() {
        let ds = [d("flat", "f.csv")];
        let ho = [d("flat_run2", "f2.csv")];
        let lad = [l("paper", "f.csv", "p2.csv"), l("servo", "s1.csv", "s2.csv"), l("friction_patches", "x.csv", "f2.csv")];
        let n = names(&lad, &ds, &ho);
        assert_eq!((n[0].run1.as_str(), n[0].run2.as_str(), n[0].unseen.as_str()), ("flat", "paper_run2", "flat>paper_run2"));
        assert_eq!((n[1].run1.as_str(), n[1].unseen.as_str()), ("servo", "servo>servo_run2"));
        assert_eq!(n[2].run2, "flat_run2");
        let f = Path::new("c.toml");
        validate(&lad, &ds, &ho, f).unwrap();
        let e = validate(&[l("servo", "a", "b"), l("paper", "c", "d")], &ds, &ho, f).unwrap_err().to_string();
        assert!(e.contains("ladder.rung") && e.contains("order"), "{e}");
        let e = validate(&[l("sideways", "a", "b")], &ds, &ho, f).unwrap_err().to_string();
        assert!(e.contains("ladder.rung") && e.contains("rough_ground"), "{e}");
        let e = validate(&[l("servo", "a", "a")], &ds, &ho, f).unwrap_err().to_string();
        assert!(e.contains("ladder.run2"), "{e}");
        let e = validate(&[l("servo", "a", "b")], &[d("servo", "other.csv")], &ho, f).unwrap_err().to_string();
        assert!(e.contains("not another dataset"), "{e}");
    }
}
