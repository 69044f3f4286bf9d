//! Table III, generalisation (docs/protocol.md §12): test MSE and R (four-leg mean, mean ± std
//! over the seeds) of every selected model, and of the gait-phase-only reference
//! (docs/protocol.md §13), trained on one dataset and tested on another's test part. Each
//! `[[transfer]]` group starts with its in-distribution row (train → train, Table I's test
//! column) so that the drop is visible. `table3.csv` columns:
//!
//! ```text
//! model, train, test, seeds, mse_mean, mse_sd, r_mean, r_sd
//! ```

use std::path::Path;

use crate::error::Result;
use crate::results::{Part, ResultRow, REFERENCE_KIND};

use super::context::Ctx;
use super::csv_table::Table;
use super::stats::mean_sd;

/// One cell.
#[derive(Debug, Clone)]
pub struct Cell {
    pub model: String,
    pub train: String,
    pub test: String,
    pub seeds: usize,
    pub mse: (f64, f64),
    pub r: (f64, f64),
}

/// The (train, test) rows of the table in order: per `[[transfer]]` group its own
/// train → train row, then its pairs.
pub fn pairs(ctx: &Ctx) -> Vec<(String, String)> {
    let mut out = vec![];
    for t in &ctx.config.transfer {
        out.push((t.train.clone(), t.train.clone()));
        out.extend(t.test.iter().map(|x| (t.train.clone(), x.clone())));
    }
    out
}

/// The terrain name of a pair's rows (`train>test`, or `train` for the in-distribution row).
pub fn terrain_of(train: &str, test: &str) -> String {
    if train == test { train.to_string() } else { format!("{train}>{test}") }
}

fn cell(model: &str, train: &str, test: &str, rows: &[&ResultRow]) -> Option<Cell> {
    let ms: Vec<_> = rows.iter().filter_map(|r| r.part(Part::Test)).collect();
    (!ms.is_empty()).then(|| Cell {
        model: model.into(),
        train: train.into(),
        test: test.into(),
        seeds: ms.len(),
        mse: mean_sd(&ms.iter().map(|m| m.mean.mse).collect::<Vec<_>>()),
        r: mean_sd(&ms.iter().map(|m| m.mean.r).collect::<Vec<_>>()),
    })
}

/// The reference rows of a terrain (the test-split row, no validation tail).
pub fn reference_rows<'a>(ctx: &'a Ctx, terrain: &str) -> Vec<&'a ResultRow> {
    ctx.rows.iter().filter(|r| r.kind == REFERENCE_KIND && r.terrain == terrain && r.n_val == 0).collect()
}

/// Every cell: pairs × (selected models, then each reference).
pub fn cells(ctx: &Ctx) -> Vec<Cell> {
    let mut out = vec![];
    for (a, b) in pairs(ctx) {
        let terrain = terrain_of(&a, &b);
        for m in &ctx.selected {
            out.extend(cell(&m.name, &a, &b, &ctx.final_rows(&m.name, Some(&terrain), "clean")));
        }
        let refs = reference_rows(ctx, &terrain);
        let mut names: Vec<&str> = refs.iter().map(|r| r.model.as_str()).collect();
        names.dedup();
        for n in names {
            let rows: Vec<&ResultRow> = refs.iter().copied().filter(|r| r.model == n).collect();
            out.extend(cell(n, &a, &b, &rows));
        }
    }
    out
}

/// Write `table3.csv`.
pub fn write(ctx: &Ctx, path: &Path) -> Result<Vec<Cell>> {
    let c = cells(ctx);
    Table::of(&c)
        .text("model", |x| &x.model)
        .text("train", |x| &x.train)
        .text("test", |x| &x.test)
        .int("seeds", |x| x.seeds as u64)
        .num("mse_mean", |x| x.mse.0)
        .num("mse_sd", |x| x.mse.1)
        .num("r_mean", |x| x.r.0)
        .num("r_sd", |x| x.r.1)
        .write(path)?;
    Ok(c)
}

/// REPORT.md's Table III section, with a generated paragraph per row: which model is best, by
/// how much over the runner-up (more than one combined std and 1 % counts as separated), and
/// how it compares with the gait-phase-only reference.
pub fn markdown(ctx: &Ctx, cells: &[Cell]) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    if cells.is_empty() {
        return s;
    }
    let mut models: Vec<&str> = vec![];
    for c in cells {
        if !models.contains(&c.model.as_str()) {
            models.push(&c.model);
        }
    }
    let _ = writeln!(s, "## Table III — generalisation: train on one dataset, test on another (`table3.csv`)\n");
    let _ = writeln!(
        s,
        "Test MSE ± std over the seeds (R in brackets), four-leg mean. Each model is trained (readout fitted) on the training part of the first dataset and tested on the test part of the second; \
         `A → A` is Table I's test column. Runs of one condition (`…_run2`) are unseen trajectories of the same terrain (another seed of the command schedule and ground). \
         `{}` is a ridge on a Fourier basis of the commanded gait phase, no torques (docs/protocol.md §13).\n",
        crate::results::PHASE_ONLY
    );
    let _ = writeln!(s, "| train → test | {} |\n|---|{}", models.join(" | "), "---|".repeat(models.len()));
    let mut notes = vec![];
    for (a, b) in pairs(ctx) {
        let row: Vec<&Cell> = cells.iter().filter(|c| c.train == a && c.test == b).collect();
        if row.is_empty() {
            continue;
        }
        let text: Vec<String> = models
            .iter()
            .map(|m| row.iter().find(|c| c.model == *m).map(|c| format!("{} ({})", super::report_md::pm(c.mse, 4), super::report_md::pm((c.r.0, 0.0), 3).split(' ').next().unwrap_or_default())).unwrap_or_default())
            .collect();
        let _ = writeln!(s, "| {a} → {b} | {} |", text.join(" | "));
        notes.push(verdict(&a, &b, &row));
    }
    let _ = writeln!(s, "\n{}\n", notes.join(" "));
    s
}

fn verdict(a: &str, b: &str, row: &[&Cell]) -> String {
    let phase = crate::results::PHASE_ONLY;
    let mut models: Vec<&&Cell> = row.iter().filter(|c| c.model != phase).collect();
    models.sort_by(|x, y| x.mse.0.total_cmp(&y.mse.0));
    let Some(best) = models.first() else { return String::new() };
    let mut out = format!("`{a} → {b}`: best `{}` ({:.4})", best.model, best.mse.0);
    if let Some(second) = models.get(1) {
        let spread = (best.mse.1.powi(2) + second.mse.1.powi(2)).sqrt().max(0.01 * second.mse.0);
        let sep = second.mse.0 - best.mse.0 > spread;
        let _ = std::fmt::Write::write_fmt(
            &mut out,
            format_args!(", {} `{}` ({:.4})", if sep { "separated from the runner-up" } else { "not separated from the runner-up" }, second.model, second.mse.0),
        );
    }
    if let Some(p) = row.iter().find(|c| c.model == phase) {
        let how = if p.mse.0 < best.mse.0 { "better than every model: the torques add nothing the gait cycle does not say".to_string() } else { format!("{:.1}× the best", p.mse.0 / best.mse.0) };
        let _ = std::fmt::Write::write_fmt(&mut out, format_args!("; gait phase only {:.4} ({how})", p.mse.0));
    }
    out.push('.');
    out
}
