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
use super::csv_table::{write as write_csv, Col};
use super::table1::{aggregate, Cell};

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
    let text = |f: fn(&FaultCell) -> &String| c.iter().map(|x| f(x).clone()).collect::<Vec<_>>();
    let num = |f: fn(&FaultCell) -> f64| c.iter().map(f).collect::<Vec<_>>();
    write_csv(
        path,
        vec![
            Col::Text("model", text(|x| &x.cell.model)),
            Col::Text("terrain", text(|x| &x.cell.terrain)),
            Col::Text("scenario", text(|x| &x.scenario)),
            Col::Text("part", text(|x| &x.cell.part)),
            Col::Text("leg", text(|x| &x.cell.leg)),
            Col::Int("seeds", c.iter().map(|x| x.cell.seeds as u64).collect()),
            Col::Num("mse_mean", num(|x| x.cell.mse.0)),
            Col::Num("mse_sd", num(|x| x.cell.mse.1)),
            Col::Num("std_pct_mean", num(|x| x.cell.std_pct.0)),
            Col::Num("std_pct_sd", num(|x| x.cell.std_pct.1)),
            Col::Num("r_mean", num(|x| x.cell.r.0)),
            Col::Num("r_sd", num(|x| x.cell.r.1)),
        ],
    )?;
    Ok(c)
}
