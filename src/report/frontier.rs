//! The accuracy–efficiency frontier (docs/protocol.md §11), from the results store alone: the search
//! trajectories (`frontier_search.csv`), the winners and references on test (`frontier.csv`),
//! `fig_frontier.svg` and the REPORT.md section.
//!
//! `frontier.csv` columns:
//!
//! ```text
//! dataset, role, model, kind, budget, params, ridge, neurons, state_dim, trainable_params,
//! fixed_params, ops_per_sample, energy_per_estimate_nj, val_mse, test_seeds, test_mse_mean, test_mse_sd, test_r_mean, test_r_sd
//! ```
//!
//! `role` is `search` (the winner of a model's search at a budget), `paper`, `baseline` or
//! `sized` (a `[frontier] sized` model at a budget, only its ridge chosen);
//! `val_mse` is the winner's last-rung score (references: at the chosen ridge); test metrics are
//! the four-leg means, mean ± population std over seeds 1..=test_seeds.
//!
//! `frontier_search.csv` columns: `dataset, model, budget, rung, seeds, candidate, val_mse, kept,
//! ridge, params` — every scored candidate of every rung.

use std::fmt::Write;
use std::path::Path;

use crate::config::ModelRun;
use crate::error::Result;
use crate::results::{canonical_params, Role};
use crate::selection::frontier::{self as search, Reference, Search};
use crate::selection::RowIndex;

use super::context::Ctx;
use super::csv_table::Table;
use super::stats::mean_sd;

/// One point of the frontier.
#[derive(Debug, Clone)]
pub struct Point {
    pub dataset: String,
    pub role: Role,
    /// The model spikes (it says so itself).
    pub spiking: bool,
    /// Config model name (search) or reference name.
    pub model: String,
    pub kind: String,
    /// Neuron budget (search), the model's neurons (references).
    pub budget: usize,
    pub run: ModelRun,
    pub neurons: u64,
    pub state_dim: u64,
    pub trainable: u64,
    pub fixed: u64,
    pub ops_per_sample: f64,
    /// Estimated energy per estimate (nJ, [`super::energy`]), mean over the test seeds.
    pub energy_nj: f64,
    pub val_mse: f64,
    pub seeds: u64,
    pub test_mse: (f64, f64),
    pub test_r: (f64, f64),
}

/// Everything the frontier outputs are drawn from.
#[derive(Debug, Clone, Default)]
pub struct Frontier {
    pub points: Vec<Point>,
    pub searches: Vec<Search>,
    pub references: Vec<Reference>,
    /// Datasets without results, and why.
    pub notes: Vec<String>,
}

#[allow(clippy::too_many_arguments)]
fn point(ctx: &Ctx, idx: &RowIndex, m: &ModelRun, dataset: &str, role: Role, model: &str, budget: Option<usize>, val: f64, seeds: u64) -> Option<Point> {
    let rows = idx.rows(m, dataset, false, seeds)?;
    let r0 = rows[0];
    let traits = ctx.traits(m);
    let mse: Vec<f64> = rows.iter().map(|r| r.test.mean.mse).collect();
    let r: Vec<f64> = rows.iter().map(|r| r.test.mean.r).collect();
    Some(Point {
        dataset: dataset.into(),
        role,
        spiking: traits.is_some_and(|t| t.spiking),
        model: model.into(),
        kind: m.kind.clone(),
        // references: the neurons a budget counts (an LSM's liquid, without its encoders)
        budget: budget.unwrap_or_else(|| traits.map_or(r0.neurons, |t| t.liquid_neurons)),
        run: m.clone(),
        neurons: r0.neurons as u64,
        state_dim: r0.state_dim as u64,
        trainable: r0.trainable_params as u64,
        fixed: r0.fixed_params as u64,
        ops_per_sample: mean_sd(&rows.iter().map(|r| r.ops_per_sample).collect::<Vec<_>>()).0,
        energy_nj: mean_sd(&rows.iter().map(|r| super::energy::of_row(r)).collect::<Vec<_>>()).0,
        val_mse: val,
        seeds,
        test_mse: mean_sd(&mse),
        test_r: mean_sd(&r),
    })
}

/// Recompute the frontier from the context's config and rows.
pub fn compute(ctx: &Ctx) -> Result<Frontier> {
    let Some(fr) = &ctx.config.frontier else { return Ok(Frontier::default()) };
    let idx = RowIndex::new(&ctx.rows);
    let searches = search::trajectories(&ctx.config, &ctx.kinds, &ctx.rows)?;
    let references = search::references(&ctx.config, &ctx.kinds, &ctx.rows)?;
    let mut points = vec![];
    let mut notes = vec![];
    for d in &fr.datasets {
        let before = points.len();
        for s in searches.iter().filter(|s| s.dataset == d.name) {
            if let Some((w, v)) = &s.winner {
                points.extend(point(ctx, &idx, w, &d.name, Role::Search, &s.model, Some(s.budget), *v, fr.test_seeds));
            }
        }
        for r in references.iter().filter(|r| r.dataset == d.name) {
            if let Some((m, v)) = &r.chosen {
                points.extend(point(ctx, &idx, m, &d.name, r.role, &r.model, r.budget, *v, fr.test_seeds));
            }
        }
        if points.len() == before {
            let why = if d.path.exists() { "no frontier results yet (run `resbench reproduce` or `resbench search`)" } else { "file not found: skipped" };
            notes.push(format!("`{}` ({}): {why}", d.name, d.path.display()));
        }
    }
    Ok(Frontier { points, searches, references, notes })
}

/// Write `frontier.csv`, `frontier_search.csv` and `fig_frontier.svg` into `out`.
pub fn write(ctx: &Ctx, out: &Path) -> Result<Frontier> {
    let f = compute(ctx)?;
    let p = &f.points;
    Table::of(p)
        .text("dataset", |x| &x.dataset)
        .text("role", |x| x.role.as_str())
        .text("model", |x| &x.model)
        .text("kind", |x| &x.kind)
        .int("budget", |x| x.budget as u64)
        .string("params", |x| canonical_params(&x.run.params))
        .num("ridge", |x| x.run.ridge)
        .int("neurons", |x| x.neurons)
        .int("state_dim", |x| x.state_dim)
        .int("trainable_params", |x| x.trainable)
        .int("fixed_params", |x| x.fixed)
        .num("ops_per_sample", |x| x.ops_per_sample)
        .num("energy_per_estimate_nj", |x| x.energy_nj)
        .num("val_mse", |x| x.val_mse)
        .int("test_seeds", |x| x.seeds)
        .num("test_mse_mean", |x| x.test_mse.0)
        .num("test_mse_sd", |x| x.test_mse.1)
        .num("test_r_mean", |x| x.test_r.0)
        .num("test_r_sd", |x| x.test_r.1)
        .write(&out.join("frontier.csv"))?;
    let rows: Vec<(&Search, usize, u64, &search::Scored)> =
        f.searches.iter().flat_map(|s| s.rungs.iter().enumerate().flat_map(move |(r, (seeds, c))| c.iter().map(move |c| (s, r, *seeds, c)))).collect();
    Table::of(&rows)
        .text("dataset", |x| &x.0.dataset)
        .text("model", |x| &x.0.model)
        .int("budget", |x| x.0.budget as u64)
        .int("rung", |x| x.1 as u64)
        .int("seeds", |x| x.2)
        .int("candidate", |x| x.3.index as u64)
        .num("val_mse", |x| x.3.val_mse)
        .string("kept", |x| x.3.kept.to_string())
        .num("ridge", |x| x.3.model.ridge)
        .string("params", |x| canonical_params(&x.3.model.params))
        .write(&out.join("frontier_search.csv"))?;
    super::convergence::write(&f.searches, &out.join("frontier_convergence.csv"))?;
    super::figures::fig_frontier::draw(&f, &out.join("fig_frontier.svg"))?;
    Ok(f)
}

fn find<'a>(f: &'a Frontier, dataset: &str, role: Role, model: &str, budget: Option<usize>) -> Option<&'a Point> {
    f.points.iter().find(|p| p.dataset == dataset && p.role == role && p.model == model && budget.is_none_or(|b| p.budget == b))
}

fn reference<'a>(f: &'a Frontier, dataset: &str, role: Role) -> Option<&'a Point> {
    f.points.iter().find(|p| p.dataset == dataset && p.role == role)
}

/// The best spiking search winner at a budget: lowest validation MSE (the selection's rule; ties
/// to the earlier point).
fn best_spiking<'a>(f: &'a Frontier, dataset: &str, budget: usize) -> Option<&'a Point> {
    let c: Vec<&Point> = f.points.iter().filter(|p| p.dataset == dataset && p.role == Role::Search && p.spiking && p.budget == budget).collect();
    let order = crate::selection::ranking(&c.iter().map(|p| p.val_mse).collect::<Vec<_>>());
    order.first().map(|&i| c[i])
}

/// A model kind as named in prose (`LSM`, `ESN`).
fn shout(kind: &str) -> String {
    kind.to_uppercase()
}

fn cell(p: Option<&Point>) -> String {
    p.map(|p| format!("{:.5} ± {:.5} (R {:.4})", p.test_mse.0, p.test_mse.1, p.test_r.0)).unwrap_or_else(|| "—".into())
}

/// The REPORT.md section.
pub fn markdown(ctx: &Ctx, f: &Frontier) -> String {
    let mut s = String::new();
    let Some(fr) = &ctx.config.frontier else { return s };
    let kinds: Vec<String> = {
        let mut k: Vec<String> = vec![];
        for m in fr.models.iter().filter_map(|m| ctx.config.model(m)) {
            if !k.contains(&m.kind) {
                k.push(m.kind.clone());
            }
        }
        k
    };
    let budget_rules: Vec<&str> = kinds.iter().filter_map(|k| ctx.kinds.search_space(k)).map(|sp| sp.budget).collect();
    let paper_kind = fr.paper.as_ref().map_or_else(|| "model".to_string(), |p| shout(&p.kind));
    let _ = writeln!(s, "## Beyond the paper: accuracy–efficiency frontier (`frontier.csv`, `fig_frontier.svg`)\n");
    let _ = writeln!(
        s,
        "Random search with successive halving per model and neuron budget ({} candidates per model, budget and dataset; {} rung(s), keep 1/{} per rung, seeds 1, {}, …; seed {}), \
         selection on the validation tail only, then the winner on test over {} seeds (mean ± std of the four-leg mean MSE, R in brackets). \
         {}. {fixed} keep their configured parameters; only their ridge is chosen on validation. \
         Every scored candidate: `frontier_search.csv`.\n",
        fr.trials,
        fr.rungs,
        fr.eta,
        fr.rung_seeds(1),
        fr.seed,
        fr.test_seeds,
        budget_rules.join("; "),
        fixed = if fr.sized.is_empty() {
            format!("The paper's {paper_kind} and the baselines")
        } else {
            format!("The paper's {paper_kind}, the baselines and {} (run at every budget, not searched)", fr.sized.iter().map(|m| format!("`{m}`")).collect::<Vec<_>>().join(", "))
        }
    );
    let _ = writeln!(s, "{}", super::convergence::markdown(&f.searches));
    for n in &f.notes {
        let _ = writeln!(s, "- Note: dataset {n}.");
    }
    if !f.notes.is_empty() {
        s.push('\n');
    }
    for d in &fr.datasets {
        if !f.points.iter().any(|p| p.dataset == d.name) {
            continue;
        }
        let _ = writeln!(s, "### `{}` ({})\n", d.name, d.path.display());
        let paper = reference(f, &d.name, Role::Paper);
        let bases: Vec<&Point> = f.points.iter().filter(|p| p.dataset == d.name && p.role == Role::Baseline).collect();
        let _ = write!(s, "| budget |");
        for m in &fr.models {
            let _ = write!(s, " `{m}` (best) test MSE |");
        }
        for m in &fr.sized {
            let _ = write!(s, " `{m}` (not searched) test MSE |");
        }
        for b in &bases {
            let _ = write!(s, " {} test MSE |", b.model);
        }
        s.push('\n');
        let _ = writeln!(s, "|---|{}", "---|".repeat(fr.models.len() + fr.sized.len() + bases.len()));
        for &b in &fr.budgets {
            let _ = write!(s, "| {b} |");
            for m in &fr.models {
                let _ = write!(s, " {} |", cell(find(f, &d.name, Role::Search, m, Some(b))));
            }
            for m in &fr.sized {
                let p = f.points.iter().find(|p| p.dataset == d.name && p.role == Role::Sized && p.model == *m && p.budget == b);
                let _ = write!(s, " {} |", cell(p));
            }
            for b in &bases {
                let _ = write!(s, " {} |", cell(Some(b)));
            }
            s.push('\n');
        }
        if let Some(p) = paper {
            let _ = writeln!(s, "| paper {} ({} liquid neurons) | {} |{}", shout(&p.kind), p.budget, cell(Some(p)), " |".repeat((fr.models.len() + fr.sized.len() + bases.len()).saturating_sub(1)));
        }
        let _ = writeln!(s, "\nBest spiking configuration per budget (`{}`):\n", d.name);
        let _ = writeln!(s, "| budget | val MSE | test MSE | trainable | ops / sample | energy / estimate (nJ) | ridge | params |\n|---|---|---|---|---|---|---|---|");
        for &b in &fr.budgets {
            if let Some(p) = best_spiking(f, &d.name, b) {
                let _ = writeln!(s, "| {b} | {:.5} | {:.5} | {} | {:.0} | {:.1} | {:.2e} | `{}` |", p.val_mse, p.test_mse.0, p.trainable, p.ops_per_sample, p.energy_nj, p.run.ridge, canonical_params(&p.run.params));
            }
        }
        let _ = writeln!(s, "\nEnergy per estimate of every point (`frontier.csv`):\n\n| role | model | budget | energy / estimate (nJ) | test MSE |\n|---|---|---|---|---|");
        for p in f.points.iter().filter(|p| p.dataset == d.name) {
            let _ = writeln!(s, "| {} | {} | {} | {:.1} | {:.5} |", p.role.as_str(), p.model, p.budget, p.energy_nj, p.test_mse.0);
        }
        let _ = writeln!(s, "\n{}", super::energy::CAPTION);
        let _ = writeln!(s, "\n{}\n", verdict(f, &d.name, &fr.budgets, paper, &bases));
    }
    let _ = writeln!(s, "![accuracy–efficiency frontier](fig_frontier.svg)\n");
    s
}

/// Test MSE ratios of the best spiking configuration against every non-spiking search winner,
/// the baseline and the paper's configuration, per budget.
fn verdict(f: &Frontier, dataset: &str, budgets: &[usize], paper: Option<&Point>, bases: &[&Point]) -> String {
    let mut v = vec![];
    for &b in budgets {
        let Some(l) = best_spiking(f, dataset, b) else { continue };
        let mut parts = vec![];
        for e in f.points.iter().filter(|p| p.dataset == dataset && p.role == Role::Search && !p.spiking && p.budget == b) {
            parts.push(format!("{:.1}× the {}'s MSE", l.test_mse.0 / e.test_mse.0, shout(&e.kind)));
        }
        for e in f.points.iter().filter(|p| p.dataset == dataset && p.role == Role::Sized && p.budget == b) {
            parts.push(format!("{:.1}× the {}'s (not searched)", l.test_mse.0 / e.test_mse.0, shout(&e.kind)));
        }
        for t in bases {
            parts.push(format!("{:.2}× `{}`'s", l.test_mse.0 / t.test_mse.0, t.model));
        }
        if let Some(p) = paper {
            parts.push(format!("{:.2}× the paper {}'s", l.test_mse.0 / p.test_mse.0, shout(&p.kind)));
        }
        v.push(format!("at {b} neurons the best spiking configuration has {}", parts.join(", ")));
    }
    if v.is_empty() {
        return "No spiking search finished on this dataset.".into();
    }
    format!("Test MSE ratios (below 1 = the spiking configuration is better): {}.", v.join("; "))
}
