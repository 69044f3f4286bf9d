//! Table I: MSE, STD (%) and R per leg and four-leg mean, in learning (train) and test, clean,
//! on every terrain; mean ± std over the seeds. `table1.csv` columns:
//!
//! ```text
//! model, terrain, part (learning|test), leg (FR|HR|FL|HL|mean), seeds,
//! mse_mean, mse_sd, std_pct_mean, std_pct_sd, r_mean, r_sd
//! ```

use std::path::Path;

use crate::data::channels::LEGS;
use crate::error::Result;
use crate::metrics::{LegMetrics, Metrics};

use super::context::Ctx;
use super::csv_table::Table;
use crate::results::{Part, ResultRow};
use super::stats::mean_sd;

/// One aggregated cell group.
#[derive(Debug, Clone)]
pub struct Cell {
    pub model: String,
    pub terrain: String,
    pub part: String,
    pub leg: String,
    pub seeds: usize,
    pub mse: (f64, f64),
    pub std_pct: (f64, f64),
    pub r: (f64, f64),
}

/// Leg names plus `mean`.
pub fn legs_and_mean() -> [&'static str; 5] {
    [LEGS[0], LEGS[1], LEGS[2], LEGS[3], "mean"]
}

fn leg_of(m: &Metrics, l: usize) -> &LegMetrics {
    if l < 4 { &m.legs[l] } else { &m.mean }
}

/// Aggregate a part of a set of rows into 5 cells (4 legs and mean).
pub fn aggregate(rows: &[&ResultRow], part: Part, model: &str, terrain: &str, label: &str) -> Vec<Cell> {
    let ms: Vec<&Metrics> = rows.iter().filter_map(|r| r.part(part)).collect();
    (0..5)
        .map(|l| {
            let f = |g: fn(&LegMetrics) -> f64| mean_sd(&ms.iter().map(|m| g(leg_of(m, l))).collect::<Vec<_>>());
            Cell {
                model: model.into(),
                terrain: terrain.into(),
                part: label.into(),
                leg: legs_and_mean()[l].into(),
                seeds: ms.len(),
                mse: f(|x| x.mse),
                std_pct: f(|x| x.std_pct),
                r: f(|x| x.r),
            }
        })
        .collect()
}

/// All Table I cells, model × terrain × part × leg.
pub fn cells(ctx: &Ctx) -> Vec<Cell> {
    let mut out = vec![];
    for m in &ctx.selected {
        for t in ctx.terrains() {
            let rows = ctx.final_rows(&m.name, Some(&t), "clean");
            if rows.is_empty() {
                continue;
            }
            out.extend(aggregate(&rows, Part::Train, &m.name, &t, "learning"));
            out.extend(aggregate(&rows, Part::Test, &m.name, &t, "test"));
        }
    }
    out
}

/// The columns every Table I–II cell carries after its identity: seeds and mean ± std of MSE,
/// STD (%) and R.
pub fn metric_columns<'a, T>(t: Table<'a, T>, cell: fn(&T) -> &Cell) -> Table<'a, T> {
    t.int("seeds", move |x| cell(x).seeds as u64)
        .num("mse_mean", move |x| cell(x).mse.0)
        .num("mse_sd", move |x| cell(x).mse.1)
        .num("std_pct_mean", move |x| cell(x).std_pct.0)
        .num("std_pct_sd", move |x| cell(x).std_pct.1)
        .num("r_mean", move |x| cell(x).r.0)
        .num("r_sd", move |x| cell(x).r.1)
}

/// Write `table1.csv`.
pub fn write(ctx: &Ctx, path: &Path) -> Result<Vec<Cell>> {
    let c = cells(ctx);
    Table::of(&c)
        .text("model", |x| &x.model)
        .text("terrain", |x| &x.terrain)
        .text("part", |x| &x.part)
        .text("leg", |x| &x.leg)
        .with(|t| metric_columns(t, |x| x))
        .write(path)?;
    Ok(c)
}
