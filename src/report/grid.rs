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
use super::csv_table::{write as write_csv, Col};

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
    let rep = |s: &String| vec![s.clone(); c.len()];
    write_csv(
        path,
        vec![
            Col::Text("model", rep(&model)),
            Col::Text("x_param", rep(&xp)),
            Col::Int("x", c.iter().map(|g| g.x as u64).collect()),
            Col::Text("y_param", rep(&yp)),
            Col::Int("y", c.iter().map(|g| g.y as u64).collect()),
            Col::Int("seeds", c.iter().map(|g| g.seeds as u64).collect()),
            Col::Num("val_mse_mean", c.iter().map(|g| g.mse.0).collect()),
            Col::Num("val_mse_sd", c.iter().map(|g| g.mse.1).collect()),
            Col::Num("silent_frac", c.iter().map(|g| g.silent).collect()),
        ],
    )?;
    Ok(c)
}
