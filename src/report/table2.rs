//! Table II and Fig. 10: test MSE and R per leg with sensors faulty, beside the clean train and
//! test metrics, on the fault terrain; mean ± std over the seeds. `table2.csv` columns:
//!
//! ```text
//! model, terrain, scenario (clean|leg_FR|joint_FR_k|window_FR_200_800|…), part (train|test|fault),
//! leg (FR|HR|FL|HL|mean), seeds, mse_mean, mse_sd, std_pct_mean, std_pct_sd, r_mean, r_sd
//! ```
//!
//! `part = fault` is the test set of a fault scenario; `train` / `test` come from the clean runs.

use std::path::Path;

use crate::error::Result;
use crate::results::Part;

use super::context::Ctx;
use super::csv_table::Table;
use super::table1::{aggregate, metric_columns, Cell};

/// A Table II cell: a Table I cell plus its scenario.
#[derive(Debug, Clone)]
pub struct FaultCell {
    pub scenario: String,
    pub cell: Cell,
}

/// All cells, model × scenario × part × leg.
pub fn cells(ctx: &Ctx) -> Vec<FaultCell> {
    let t = ctx.config.scenarios.terrain.clone();
    let mut out = vec![];
    for m in &ctx.selected {
        let clean = ctx.final_rows(&m.name, Some(&t), "clean");
        for (part, label) in [(Part::Train, "train"), (Part::Test, "test")] {
            if !clean.is_empty() {
                out.extend(aggregate(&clean, part, &m.name, &t, label).into_iter().map(|cell| FaultCell { scenario: "clean".into(), cell }));
            }
        }
        for s in ctx.config.fault_scenarios() {
            let name = ctx.config.fault_run_name(&s);
            let rows = ctx.final_rows(&m.name, Some(&t), &name);
            if !rows.is_empty() {
                out.extend(aggregate(&rows, Part::Test, &m.name, &t, "fault").into_iter().map(|cell| FaultCell { scenario: name.clone(), cell }));
            }
        }
    }
    out
}

/// Write `table2.csv`.
pub fn write(ctx: &Ctx, path: &Path) -> Result<Vec<FaultCell>> {
    let c = cells(ctx);
    Table::of(&c)
        .text("model", |x| &x.cell.model)
        .text("terrain", |x| &x.cell.terrain)
        .text("scenario", |x| &x.scenario)
        .text("part", |x| &x.cell.part)
        .text("leg", |x| &x.cell.leg)
        .with(|t| metric_columns(t, |x| &x.cell))
        .write(path)?;
    Ok(c)
}
