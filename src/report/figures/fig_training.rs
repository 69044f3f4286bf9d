//! The training curve of a model that trains its own weights (the GRU), from
//! `<out>/training.csv`: train and held-out MSE per epoch of one trial, the first clean final
//! (test-split) trial at the figure seed in results order. Drawn only when the run has curves.

use crate::error::Result;
use crate::report::context::Ctx;
use crate::report::plot::{line_panel, svg, Series, LEG_COLOURS};
use crate::results::store::read_curves;
use crate::results::TRAINING;

/// File name of the figure.
pub const FILE: &str = "fig_training.svg";

/// The trial a training-curve figure shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Shown {
    pub model: String,
    pub terrain: String,
    pub seed: u64,
    pub epochs: usize,
    /// The epoch whose weights were kept (lowest held-out MSE).
    pub best: usize,
}

/// Draw [`FILE`] into `ctx.out`; the trial it shows, or `None` (and no file) when the run has no
/// training curves.
pub fn draw(ctx: &Ctx) -> Result<Option<Shown>> {
    let curves = read_curves(&ctx.out.join(TRAINING))?;
    if curves.is_empty() {
        return Ok(None);
    }
    let seed = ctx.config.figures.seed;
    let has = |k: &str| curves.iter().any(|(c, _)| c == k);
    let row = ctx
        .rows
        .iter()
        .find(|r| has(&r.key) && r.n_val == 0 && r.scenario == "clean" && r.seed == seed)
        .or_else(|| ctx.rows.iter().find(|r| has(&r.key)));
    let Some(row) = row else { return Ok(None) };
    let epochs: Vec<_> = curves.iter().filter(|(k, _)| *k == row.key).map(|(_, e)| *e).collect();
    let best = epochs.iter().min_by(|a, b| a.val_mse.total_cmp(&b.val_mse)).map_or(0, |e| e.epoch);
    let series = [
        Series { name: "training rows (mean over the epoch's updates)".into(), colour: LEG_COLOURS[0], points: epochs.iter().map(|e| (e.epoch as f64, e.train_mse)).collect() },
        Series { name: "held-out tail of the training rows".into(), colour: LEG_COLOURS[1], points: epochs.iter().map(|e| (e.epoch as f64, e.val_mse)).collect() },
    ];
    let caption = format!("Training curve: {} on {}, seed {} (weights of epoch {best} kept)", row.model, row.terrain, row.seed);
    svg(&ctx.out.join(FILE), (1000, 500), |root| line_panel(root, &caption, "epoch", "MSE of the training head (scaled GRF²)", &series, None))?;
    Ok(Some(Shown { model: row.model.clone(), terrain: row.terrain.clone(), seed: row.seed, epochs: epochs.len(), best }))
}
