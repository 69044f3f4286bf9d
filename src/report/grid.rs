//! Fig. 4's table: validation MSE (four-leg mean, mean ± std over the selection seeds) of every
//! cell of the topology grid. `grid.csv` columns:
//!
//! ```text
//! model, x_param, x, y_param, y, seeds, val_mse_mean, val_mse_sd, silent_frac
//! ```
//!
//! Cells whose trials are missing (an interrupted run) are left out.

use std::path::Path;

use crate::error::Result;
use crate::selection::stages::{grid_cells, score};
use crate::selection::RowIndex;

use super::context::Ctx;
use super::csv_table::Table;

/// One grid cell.
#[derive(Debug, Clone)]
pub struct GridCell {
    pub x: i64,
    pub y: i64,
    pub seeds: usize,
    pub mse: (f64, f64),
    pub silent: f64,
}

/// The cells with results.
pub fn cells(ctx: &Ctx) -> Vec<GridCell> {
    let idx = RowIndex::new(&ctx.rows);
    grid_cells(&ctx.config)
        .into_iter()
        .filter_map(|(x, y, m)| score(&ctx.config, &idx, &m).map(|s| GridCell { x, y, seeds: s.n, mse: (s.mean, s.sd), silent: s.silent }))
        .collect()
}

/// Write `grid.csv`.
pub fn write(ctx: &Ctx, path: &Path) -> Result<Vec<GridCell>> {
    let c = cells(ctx);
    let (model, xp, yp) = match &ctx.config.grid {
        Some(g) => (g.model.clone(), g.x.param.clone(), g.y.param.clone()),
        None => Default::default(),
    };
    Table::of(&c)
        .string("model", |_| model.clone())
        .string("x_param", |_| xp.clone())
        .int("x", |g| g.x as u64)
        .string("y_param", |_| yp.clone())
        .int("y", |g| g.y as u64)
        .int("seeds", |g| g.seeds as u64)
        .num("val_mse_mean", |g| g.mse.0)
        .num("val_mse_sd", |g| g.mse.1)
        .num("silent_frac", |g| g.silent)
        .write(path)?;
    Ok(c)
}
