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
use super::csv_table::{write as write_csv, Col};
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

/// Write `table1.csv`.
pub fn write(ctx: &Ctx, path: &Path) -> Result<Vec<Cell>> {
    let c = cells(ctx);
    let text = |f: fn(&Cell) -> &String| c.iter().map(|x| f(x).clone()).collect::<Vec<_>>();
    let num = |f: fn(&Cell) -> f64| c.iter().map(f).collect::<Vec<_>>();
    write_csv(
        path,
        vec![
            Col::Text("model", text(|x| &x.model)),
            Col::Text("terrain", text(|x| &x.terrain)),
            Col::Text("part", text(|x| &x.part)),
            Col::Text("leg", text(|x| &x.leg)),
            Col::Int("seeds", c.iter().map(|x| x.seeds as u64).collect()),
            Col::Num("mse_mean", num(|x| x.mse.0)),
            Col::Num("mse_sd", num(|x| x.mse.1)),
            Col::Num("std_pct_mean", num(|x| x.std_pct.0)),
            Col::Num("std_pct_sd", num(|x| x.std_pct.1)),
            Col::Num("r_mean", num(|x| x.r.0)),
            Col::Num("r_sd", num(|x| x.r.1)),
        ],
    )?;
    Ok(c)
}
