//! The frontier search's convergence (`frontier_convergence.csv`): per search (dataset, model,
//! budget), the best rung-0 validation MSE among the first k candidates, k = 1 … n, in draw
//! order, so a reader sees whether more candidates would still help. Rung 0 scores every
//! candidate on the same seeds, so these are comparable; later rungs re-score only the kept.
//!
//! Columns: `dataset, model, budget, candidates, best_val_mse`.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::Result;
use crate::selection::frontier::Search;

use super::csv_table::Table;

/// Running minimum of rung 0's validation MSE in candidate order (non-finite scores skipped).
pub fn curve(s: &Search) -> Vec<f64> {
    let Some((_, scored)) = s.rungs.first() else { return vec![] };
    let mut c: Vec<_> = scored.iter().collect();
    c.sort_by_key(|x| x.index);
    let mut best = f64::INFINITY;
    c.iter()
        .map(|x| {
            if x.val_mse.is_finite() && x.val_mse < best {
                best = x.val_mse;
            }
            best
        })
        .collect()
}

/// Write `frontier_convergence.csv`.
pub fn write(searches: &[Search], path: &Path) -> Result<()> {
    let rows: Vec<(&Search, usize, f64)> = searches.iter().flat_map(|s| curve(s).into_iter().enumerate().map(move |(k, b)| (s, k + 1, b))).collect();
    Table::of(&rows)
        .text("dataset", |r| &r.0.dataset)
        .text("model", |r| &r.0.model)
        .int("budget", |r| r.0.budget as u64)
        .int("candidates", |r| r.1 as u64)
        .num("best_val_mse", |r| r.2)
        .write(path)
}

/// REPORT.md lines: per search, the best rung-0 score after half and after all candidates.
pub fn markdown(searches: &[Search]) -> String {
    let mut s = String::from("Search convergence (`frontier_convergence.csv`: best rung-0 validation MSE vs candidates drawn):\n\n| dataset | model | budget | candidates | best after half | best after all | gain of the second half |\n|---|---|---|---|---|---|---|\n");
    for x in searches {
        let c = curve(x);
        let (Some(&all), Some(&half)) = (c.last(), c.get(c.len().div_ceil(2).saturating_sub(1))) else { continue };
        let _ = writeln!(s, "| {} | {} | {} | {} | {:.5} | {:.5} | {:.1} % |", x.dataset, x.model, x.budget, c.len(), half, all, 100.0 * (half - all) / half);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ModelRun;
    use crate::selection::frontier::Scored;

    #[test]
    fn curve_is_the_running_minimum_in_draw_order() {
        let m = ModelRun { name: "m".into(), kind: "k".into(), params: Default::default(), ridge: 1e-3, rls: None };
        let sc = |index, val_mse| Scored { index, model: m.clone(), val_mse, kept: false };
        // stored out of draw order, one failed (NaN) candidate
        let s = Search {
            model: "m".into(),
            kind: "k".into(),
            budget: 18,
            dataset: "flat".into(),
            rungs: vec![(1, vec![sc(2, 0.5), sc(0, 0.9), sc(1, f64::NAN), sc(3, 0.7)])],
            pending: None,
            winner: None,
        };
        assert_eq!(curve(&s), vec![0.9, 0.9, 0.5, 0.5]);
        assert!(markdown(&[s]).contains("| flat | m | 18 | 4 | 0.90000 | 0.50000 | 44.4 % |"));
    }
}
