//! Table IV, the sensing ladder (docs/protocol.md §14, docs/robot.md §8): every selected model of
//! Table I (and the gait-phase-only reference) on every `[[ladder]]` rung, from the paper's
//! simulator to the realistic robot, each rung adding one physical effect. Per rung and model:
//! test MSE and R on run 1's test part, and the unseen-run MSE (trained on run 1, tested on
//! run 2). `table4.csv` columns:
//!
//! ```text
//! step, rung, model, seeds, test_mse_mean, test_mse_sd, test_mse_min, test_mse_max, test_r_mean,
//! test_r_sd, unseen_mse_mean, unseen_mse_sd, unseen_mse_min, unseen_mse_max, unseen_r_mean
//! ```
//!
//! The generated text says, per model, which rung costs it most (the largest ratio of its test
//! MSE to the previous rung's) and, per rung, where the figure model (the paper's network)
//! stands among the models.

use std::fmt::Write;
use std::path::Path;

use crate::error::Result;
use crate::results::{Part, ResultRow, PHASE_ONLY};
use crate::sim::ladder;

use super::context::Ctx;
use super::csv_table::Table;
use super::stats::mean_sd;
use super::table3::reference_rows;

/// Summary of one set of test metrics over the seeds.
#[derive(Debug, Clone, Copy, Default)]
pub struct Scores {
    /// Seeds with a row.
    pub seeds: usize,
    /// Test MSE mean, sd, min, max over the seeds.
    pub mse: (f64, f64),
    pub mse_range: (f64, f64),
    /// Test R mean, sd.
    pub r: (f64, f64),
}

/// One model on one rung.
#[derive(Debug, Clone)]
pub struct Cell {
    /// The rung's position in the simulator's ladder (`sim::ladder::RUNGS`).
    pub step: usize,
    pub rung: String,
    pub model: String,
    /// Run 1's test part (its own chronological split).
    pub test: Scores,
    /// Run 2's test part after training on run 1 (the unseen run).
    pub unseen: Scores,
}

fn scores(rows: &[&ResultRow]) -> Option<Scores> {
    let ms: Vec<_> = rows.iter().filter_map(|r| r.part(Part::Test)).collect();
    let mse: Vec<f64> = ms.iter().map(|m| m.mean.mse).collect();
    (!ms.is_empty()).then(|| Scores {
        seeds: ms.len(),
        mse: mean_sd(&mse),
        mse_range: mse.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v))),
        r: mean_sd(&ms.iter().map(|m| m.mean.r).collect::<Vec<_>>()),
    })
}

/// Every cell: rungs in config order × (selected models, then the reference).
pub fn cells(ctx: &Ctx) -> Vec<Cell> {
    let mut out = vec![];
    for n in ctx.config.ladder_names() {
        let step = ladder::index(&n.rung).unwrap_or(usize::MAX);
        let mut push = |model: &str, a: &[&ResultRow], b: &[&ResultRow]| {
            if let Some(test) = scores(a) {
                out.push(Cell { step, rung: n.rung.clone(), model: model.to_string(), test, unseen: scores(b).unwrap_or_default() });
            }
        };
        for m in &ctx.selected {
            push(&m.name, &ctx.final_rows(&m.name, Some(&n.run1), "clean"), &ctx.final_rows(&m.name, Some(&n.unseen), "clean"));
        }
        let (a, b) = (reference_rows(ctx, &n.run1), reference_rows(ctx, &n.unseen));
        push(PHASE_ONLY, &a.into_iter().filter(|r| r.model == PHASE_ONLY).collect::<Vec<_>>(), &b.into_iter().filter(|r| r.model == PHASE_ONLY).collect::<Vec<_>>());
    }
    out
}

/// Write `table4.csv`.
pub fn write(ctx: &Ctx, path: &Path) -> Result<Vec<Cell>> {
    let c = cells(ctx);
    Table::of(&c)
        .int("step", |x| x.step as u64)
        .text("rung", |x| &x.rung)
        .text("model", |x| &x.model)
        .int("seeds", |x| x.test.seeds as u64)
        .num("test_mse_mean", |x| x.test.mse.0)
        .num("test_mse_sd", |x| x.test.mse.1)
        .num("test_mse_min", |x| x.test.mse_range.0)
        .num("test_mse_max", |x| x.test.mse_range.1)
        .num("test_r_mean", |x| x.test.r.0)
        .num("test_r_sd", |x| x.test.r.1)
        .num("unseen_mse_mean", |x| x.unseen.mse.0)
        .num("unseen_mse_sd", |x| x.unseen.mse.1)
        .num("unseen_mse_min", |x| x.unseen.mse_range.0)
        .num("unseen_mse_max", |x| x.unseen.mse_range.1)
        .num("unseen_r_mean", |x| x.unseen.r.0)
        .write(path)?;
    Ok(c)
}

/// The models of the cells in first-seen order.
pub fn models(cells: &[Cell]) -> Vec<&str> {
    let mut out: Vec<&str> = vec![];
    for c in cells {
        if !out.contains(&c.model.as_str()) {
            out.push(&c.model);
        }
    }
    out
}

/// The rungs of the cells in order.
pub fn rungs(cells: &[Cell]) -> Vec<(usize, &str)> {
    let mut out: Vec<(usize, &str)> = vec![];
    for c in cells {
        if !out.iter().any(|(_, r)| *r == c.rung) {
            out.push((c.step, &c.rung));
        }
    }
    out
}

/// The rung that costs `model` most: (rung, previous rung, ratio of test MSEs), over
/// consecutive rungs of the table.
pub fn costliest_step<'a>(cells: &'a [Cell], model: &str) -> Option<(&'a Cell, &'a Cell, f64)> {
    let mine: Vec<&Cell> = cells.iter().filter(|c| c.model == model).collect();
    mine.windows(2).map(|w| (w[1], w[0], w[1].test.mse.0 / w[0].test.mse.0)).filter(|x| x.2.is_finite()).max_by(|a, b| a.2.total_cmp(&b.2))
}

/// REPORT.md's Table IV section (with the explanation from `ladder_diagnostics.csv` when it
/// exists; a malformed one is an error naming the file, row and column).
pub fn markdown(ctx: &Ctx, cells: &[Cell]) -> Result<String> {
    let mut s = String::new();
    if cells.is_empty() {
        return Ok(s);
    }
    let models = models(cells);
    let _ = writeln!(s, "## Table IV — the sensing ladder: from the paper's simulator to the realistic robot (`table4.csv`, `fig_ladder.svg`)\n");
    let _ = writeln!(
        s,
        "Flat ground at the paper's constant command; each rung adds one physical effect to the one above it (docs/robot.md §8), the last two are the realistic sets. \
         Test MSE ± std over the seeds on run 1's test part, then in brackets the unseen-run MSE (readout trained on run 1, tested on run 2, another seed of the same rung). \
         Models selected as for Table I; `{PHASE_ONLY}` uses no torque at all.\n"
    );
    let _ = writeln!(s, "![sensing ladder](fig_ladder.svg)\n");
    let _ = writeln!(s, "| rung | adds | {} |\n|---|---|{}", models.join(" | "), "---|".repeat(models.len()));
    for (step, rung) in rungs(cells) {
        let adds = ladder::RUNGS.get(step).map_or("", |r| r.adds);
        let text: Vec<String> = models
            .iter()
            .map(|m| {
                cells
                    .iter()
                    .find(|c| c.rung == rung && c.model == *m)
                    .map(|c| format!("{} ({:.4})", super::report_md::pm(c.test.mse, 4), c.unseen.mse.0))
                    .unwrap_or_default()
            })
            .collect();
        let _ = writeln!(s, "| {step} `{rung}` | {adds} | {} |", text.join(" | "));
    }
    let _ = writeln!(s, "\n{}\n", findings(ctx, cells).join(" "));
    if let Some(rows) = super::ladder_diagnostics::read(&ctx.out)? {
        let why = super::ladder_diagnostics::explanations(ctx, cells, &rows);
        if !why.is_empty() {
            let _ = writeln!(
                s,
                "**Why** (`ladder_diagnostics.csv`, docs/protocol.md §14.1: each model at the figure seed on run 1 of the rung and of the rung before it): {}\n",
                why.join(" ")
            );
        }
    }
    Ok(s)
}

/// The generated sentences: per model its costliest step and its total change; per rung the
/// figure model's rank.
pub fn findings(ctx: &Ctx, cells: &[Cell]) -> Vec<String> {
    let mut out = vec![];
    let models = models(cells);
    let mut steps = vec![];
    for m in &models {
        let mine: Vec<&Cell> = cells.iter().filter(|c| c.model == *m).collect();
        if let (Some((c, prev, ratio)), Some(first), Some(last)) = (costliest_step(cells, m), mine.first(), mine.last()) {
            steps.push(format!(
                "`{m}` {:.4} → {:.4} (×{:.1}), most at `{}` (×{ratio:.2} over `{}`)",
                first.test.mse.0,
                last.test.mse.0,
                last.test.mse.0 / first.test.mse.0,
                c.rung,
                prev.rung
            ));
        }
    }
    if !steps.is_empty() {
        out.push(format!("From the first rung to the last, and the step that costs each model most: {}.", steps.join("; ")));
    }
    let fig = ctx.config.figure_model();
    let mut ranks = vec![];
    for (_, rung) in rungs(cells) {
        let mut row: Vec<&Cell> = cells.iter().filter(|c| c.rung == rung && c.model != PHASE_ONLY).collect();
        row.sort_by(|a, b| a.test.mse.0.total_cmp(&b.test.mse.0));
        if let Some(pos) = row.iter().position(|c| c.model == fig) {
            let best = row[0];
            let ahead: Vec<String> = row[..pos].iter().map(|c| format!("`{}`", c.model)).collect();
            ranks.push(if pos == 0 {
                format!("`{rung}`: 1st of {}", row.len())
            } else {
                format!("`{rung}`: {} of {}, ×{:.1} the best `{}` (behind {})", ordinal(pos + 1), row.len(), row[pos].test.mse.0 / best.test.mse.0, best.model, ahead.join(", "))
            });
        }
    }
    if !ranks.is_empty() {
        out.push(format!("Where the paper's network `{fig}` stands by test MSE: {}.", ranks.join("; ")));
    }
    out
}

fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (1, 11) | (2, 12) | (3, 13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(step: usize, model: &str, mse: f64) -> Cell {
        let s = Scores { seeds: 10, mse: (mse, 0.0), mse_range: (mse, mse), r: (0.9, 0.0) };
        Cell { step, rung: format!("r{step}"), model: model.into(), test: s, unseen: s }
    }

    #[test]
    fn the_costliest_step_is_the_largest_ratio_not_the_largest_difference() {
        // a: 0.01 → 0.03 (×3) → 0.05 (×1.67, but the larger difference)
        let cells = [cell(0, "a", 0.01), cell(1, "a", 0.03), cell(2, "a", 0.05), cell(0, "b", 0.02), cell(1, "b", 0.02), cell(2, "b", 0.08)];
        let (c, prev, ratio) = costliest_step(&cells, "a").unwrap();
        assert_eq!((c.rung.as_str(), prev.rung.as_str()), ("r1", "r0"));
        assert!((ratio - 3.0).abs() < 1e-12);
        assert_eq!(costliest_step(&cells, "b").unwrap().0.rung, "r2");
        assert!(costliest_step(&cells, "none").is_none());
        assert_eq!(models(&cells), ["a", "b"]);
        assert_eq!(rungs(&cells), [(0, "r0"), (1, "r1"), (2, "r2")]);
        assert_eq!([ordinal(1), ordinal(2), ordinal(3), ordinal(11), ordinal(22)], ["1st", "2nd", "3rd", "11th", "22nd"]);
    }
}
