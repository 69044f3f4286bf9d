//! Rendering, from `reports/` files alone (`crate::results` formats, the selection recomputed by
//! `crate::selection`): the CSV tables (one file each), the SVG figures (one file each), and
//! REPORT.md. Nothing here names a model kind: models describe themselves ([`context::Traits`]).

pub mod console;
pub mod contact;
pub mod context;
pub mod convergence;
pub mod csv_table;
pub mod diagnostics;
pub mod efficiency;
pub mod energy;
pub mod figures;
pub mod findings;
pub mod frontier;
pub mod grid;
pub mod ladder_diagnostics;
pub mod plot;
pub mod rankings;
pub mod report_md;
pub mod scaling;
pub mod stats;
pub mod table1;
pub mod table2;
pub mod table3;
pub mod table4;

use std::path::{Path, PathBuf};

use crate::data::channels::Leg;
use crate::error::Result;
use crate::reservoir::Kinds;
use crate::results::spikes::SpikeTrace;
use crate::results::traces::SPIKES;
use crate::scenario::Scenario;

/// Table files written by [`write_all`].
pub const TABLES: [&str; 7] = ["table1.csv", "table2.csv", "table3.csv", "table4.csv", "grid.csv", "efficiency.csv", "comparisons.csv"];

/// Redraw every table, figure and REPORT.md in `out` from `out/config.toml`, `out/results.csv`,
/// `out/timings.csv` and `out/traces/`, for the registered model kinds. Returns the path of
/// REPORT.md.
pub fn write_all(out: &Path) -> Result<PathBuf> {
    write_all_with(out, &Kinds::registry())
}

/// As [`write_all`], with kinds added through the API (`Kinds::add`) known to the report.
pub fn write_all_with(out: &Path, kinds: &Kinds) -> Result<PathBuf> {
    let ctx = context::Ctx::load(out, kinds)?;
    let t1 = table1::write(&ctx, &out.join("table1.csv"))?;
    let t2 = table2::write(&ctx, &out.join("table2.csv"))?;
    let t3 = table3::write(&ctx, &out.join("table3.csv"))?;
    let t4 = table4::write(&ctx, &out.join("table4.csv"))?;
    let g = grid::write(&ctx, &out.join("grid.csv"))?;
    let eff = efficiency::write(&ctx, &out.join("efficiency.csv"))?;
    write_figures(&ctx, &t2, &g)?;
    // the paper's Table I flat test MSE belongs on the first rung when that rung is the paper's
    let paper = (ctx.config.ladder.first().is_some_and(|l| l.rung == crate::sim::ladder::RUNGS[0].name))
        .then(|| report_md::PAPER_TABLE1.iter().find(|(t, _)| *t == "flat").map(|(_, v)| v[1]))
        .flatten();
    figures::fig_ladder::draw(&t4, paper, ctx.config.figure_model(), &out.join("fig_ladder.svg"))?;
    let training = figures::fig_training::draw(&ctx)?;
    let fr = frontier::write(&ctx, out)?;
    let rankings = rankings::write(&ctx, &out.join("comparisons.csv"))?;
    let models: Vec<String> = ctx.selected.iter().map(|m| m.name.clone()).collect();
    figures::fig_heatmap::draw(&rankings, &models, &out.join(figures::fig_heatmap::FILE))?;
    let mut front = findings::markdown(&ctx, &rankings, &t4, &fr);
    front.push_str(&rankings::markdown(&rankings));
    front.push_str(&format!(
        "## Heatmap\n\n![models × datasets]({})\n\nEvery model's clean test MSE over the best model's on each dataset (log colour scale; framed: the best; italic in a grey frame: not separated from the best).\n\n",
        figures::fig_heatmap::FILE
    ));
    let mut md = report_md::render(&ctx, &front, &t1, &t2, &g, &eff);
    md.push_str(&table3::markdown(&ctx, &t3));
    md.push_str(&table4::markdown(&ctx, &t4)?);
    md.push_str(&frontier::markdown(&ctx, &fr));
    if let Some(figures::fig_training::Shown { model, terrain, seed, epochs, best }) = training {
        md.push_str(&format!(
            "## Training curve (`{}`)\n\n![training curve]({})\n\n`{model}` on `{terrain}`, seed {seed}: {epochs} epochs, the weights of epoch {best} (lowest held-out MSE) kept. \
             Every trial's curve (train and held-out MSE and learning rate per epoch) is in `training.csv`; the held-out rows are the tail of the trial's training rows, never its validation or test rows.\n\n",
            figures::fig_training::FILE,
            figures::fig_training::FILE
        ));
    }
    md.push_str(&diagnostics::markdown(out, &ctx.config)?);
    let path = out.join("REPORT.md");
    crate::atomic_file::write(&path, md.as_bytes())?;
    Ok(path)
}

fn write_figures(ctx: &context::Ctx, t2: &[table2::FaultCell], g: &[grid::GridCell]) -> Result<()> {
    let out = &ctx.out;
    let c = &ctx.config;
    let (gm, xp, yp) = c.grid.as_ref().map(|g| (g.model.as_str(), g.x.param.as_str(), g.y.param.as_str())).unwrap_or(("", "x", "y"));
    figures::fig4::draw(g, gm, xp, yp, &out.join("fig4_grid.svg"))?;
    let spikes_path = out.join("traces").join(SPIKES);
    let spikes = if spikes_path.exists() { Some(SpikeTrace::read(&spikes_path)?) } else { None };
    figures::fig6::draw(spikes.as_ref(), &out.join("fig6_rates.svg"))?;
    figures::fig7::draw(spikes.as_ref(), &out.join("fig7_state.svg"))?;
    let fig = c.figure_model();
    let ft = &c.scenarios.terrain;
    figures::fig8::draw(out, fig, ft, &out.join("fig8_flat.svg"))?;
    let slopes: Vec<String> = ctx.terrains().into_iter().filter(|t| t != ft).collect();
    figures::fig9::draw(out, fig, &slopes, &out.join("fig9_slopes.svg"))?;
    let leg = c.scenarios.window.as_ref().and_then(|w| Leg::parse(&w.leg)).unwrap_or(Leg::FR);
    let sc = c.fault_run_name(&Scenario::Leg(leg));
    figures::fig10::draw(t2, fig, &sc, &out.join("fig10_fault.svg"))?;
    let window = c.window_scenario();
    figures::fig11::draw(out, fig, ft, window.as_ref(), &out.join("fig11_fault_window.svg"))?;
    Ok(())
}
