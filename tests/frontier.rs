//! The accuracy–efficiency frontier (docs/protocol.md §11) on configs/quick.toml's `[frontier]`: same seed →
//! same search trajectory and frontier files whatever the thread count (and another seed → another
//! trajectory); `resbench report` redraws them from the results store alone; the search's best
//! LSM beats the paper's default LSM on validation, the latter computed here independently of the
//! store and the search code; a missing dataset is skipped with a note; config errors name keys.

use std::path::{Path, PathBuf};

use resbench::data::csv::read_dataset;
use resbench::experiment::plan;
use resbench::experiment::{run_trial, Harness, Kinds, TrialSpec};
use resbench::readout::Ridge;
use resbench::report;
use resbench::reservoir::{self, ParamMap};
use resbench::results::store as results_store;
use resbench::selection::frontier as search;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("resbench-frontier-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

const MISSING: &str = "\n[[frontier.datasets]]\nname = \"hard\"\npath = \"tests/fixtures/no_such_hard.csv\"\n";

fn quick(seed: u64) -> String {
    let t = std::fs::read_to_string(root().join("configs/quick.toml")).unwrap();
    let t = t.replace("trials = 6\nrungs = 2\neta = 3\nseed = 1\n", &format!("trials = 6\nrungs = 2\neta = 3\nseed = {seed}\n"));
    assert!(t.contains(&format!("seed = {seed}\ntest_seeds")), "quick.toml's [frontier] layout changed");
    // dataset paths made absolute, so that nothing depends on the process's working directory
    (t + MISSING).replace("path = \"tests/", &format!("path = \"{}/tests/", root().display()))
}

/// The frontier alone (no reproduction) in a pool of `threads`, then the report.
fn frontier(out: &Path, seed: u64, threads: usize) -> Harness {
    let h = Harness::from_text(&quick(seed), Path::new("configs/quick.toml"), out, Kinds::registry()).unwrap();
    h.save_config().unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let r = pool.install(|| h.run_frontier(None)).unwrap();
    assert_eq!(r.skipped, vec!["hard".to_string()]);
    assert!(r.search.ran > 0 && r.test.ran > 0);
    report::write_all(out).unwrap();
    h
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn same_seed_same_trajectory_report_from_store_and_search_beats_paper_lsm() {
    let a = fresh("a");
    let b = fresh("b");
    let h = frontier(&a, 1, 1);
    frontier(&b, 1, 2);
    for f in ["results.csv", "frontier.csv", "frontier_search.csv", "fig_frontier.svg"] {
        assert_eq!(read(&a.join(f)), read(&b.join(f)), "{f} differs between 1 and 2 threads");
    }
    // Every model × budget has a winner with test_seeds seeds, plus paper and baseline, plus the
    // sized GRU at both budgets.
    let fr = read(&a.join("frontier.csv"));
    assert_eq!(fr.lines().count(), 1 + 2 * 2 + 2 + 2, "{fr}");
    assert!(fr.lines().any(|l| l.starts_with("flat,paper,lsm_paper,lsm,18,")), "{fr}");
    let md = read(&a.join("REPORT.md"));
    assert!(md.contains("accuracy–efficiency frontier") && md.contains("no_such_hard.csv") && md.contains("file not found: skipped"), "{md}");
    assert!(read(&a.join("fig_frontier.svg")).contains("test MSE vs"));

    // Rung 0 scores all 6 candidates on 1 seed, rung 1 the best ⌈6/3⌉ = 2 on 3 seeds.
    let rows = results_store::read(&a.join("results.csv")).unwrap();
    let tr = search::trajectories(&h.config, h.kinds(), &rows).unwrap();
    let flat: Vec<_> = tr.iter().filter(|s| s.dataset == "flat").collect();
    assert_eq!(flat.len(), 4);
    for s in &flat {
        assert_eq!(s.rungs.len(), 2);
        assert_eq!((s.rungs[0].0, s.rungs[0].1.len()), (1, 6));
        assert_eq!((s.rungs[1].0, s.rungs[1].1.len()), (3, 2));
        let kept: Vec<f64> = s.rungs[0].1.iter().filter(|c| c.kept).map(|c| c.val_mse).collect();
        let dropped_min = s.rungs[0].1.iter().filter(|c| !c.kept).map(|c| c.val_mse).fold(f64::INFINITY, f64::min);
        assert!(kept.iter().all(|&k| k <= dropped_min), "kept the best third");
    }

    // Another seed: another trajectory.
    let c = fresh("c");
    frontier(&c, 2, 2);
    assert_ne!(read(&a.join("frontier_search.csv")), read(&c.join("frontier_search.csv")));

    // `resbench report` from the store alone (config copy + results.csv, no datasets read).
    let d = fresh("d");
    std::fs::create_dir_all(&d).unwrap();
    for f in ["config.toml", "results.csv"] {
        std::fs::copy(a.join(f), d.join(f)).unwrap();
    }
    report::write_all(&d).unwrap();
    for f in ["frontier.csv", "frontier_search.csv", "fig_frontier.svg"] {
        assert_eq!(read(&a.join(f)), read(&d.join(f)), "{f} not redrawn identically from the store");
    }

    // The search's best 18-neuron LSM against the paper's default LSM (14 E + 4 I, every other
    // parameter at its default), computed here with run_trial on the same validation split, at
    // the best of the protocol's ridges, over the same 3 seeds.
    let lsm = flat.iter().find(|s| s.kind == "lsm" && s.budget == 18).unwrap();
    let (_, best_val) = lsm.winner.clone().unwrap();
    let ds = read_dataset(&root().join("tests/fixtures/synthetic.csv"), 50).unwrap();
    let split = plan::split(&h.config, ds.len(), true).unwrap();
    let paper = |ridge: f64| -> f64 {
        (1..=3)
            .map(|seed| {
                let m = reservoir::build("lsm", &ParamMap::new(), seed).unwrap();
                let spec = TrialSpec { dataset: &ds, split: split.clone(), ridge: Ridge { ridge }, rls: None, faults: vec![] };
                run_trial(m.as_ref(), &spec).unwrap().val.unwrap().mean.mse
            })
            .sum::<f64>()
            / 3.0
    };
    let paper_best = h.config.protocol.ridges.iter().chain([&h.config.protocol.ridge]).map(|&r| paper(r)).fold(f64::INFINITY, f64::min);
    assert!(best_val < paper_best, "search best {best_val} vs paper default {paper_best}");
    for p in [a, b, c, d] {
        let _ = std::fs::remove_dir_all(p);
    }
}

#[test]
fn frontier_config_errors_name_the_key() {
    let base = quick(1);
    let err = |t: &str| Harness::from_text(t, Path::new("q.toml"), &fresh("cfg"), Kinds::registry()).err().expect("must fail").to_string();
    let e = err(&base.replace("test_seeds = 2", "test_seeds = 2\nbudgest = [3]"));
    assert!(e.contains("budgest"), "{e}");
    let e = err(&base.replace("models = [\"lsm_small\", \"esn\"]", "models = [\"lsm_small\", \"tdl\"]"));
    assert!(e.contains("frontier.models") && e.contains("tdl"), "{e}");
    let e = err(&base.replace("budgets = [8, 18]", "budgets = [1]"));
    assert!(e.contains("frontier.budgets"), "{e}");
    let e = err(&base.replace("rungs = 2", "rungs = 0"));
    assert!(e.contains("frontier.rungs"), "{e}");
}
