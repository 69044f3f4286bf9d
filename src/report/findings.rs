//! REPORT.md's "Answers": at most eight sentences generated from the tables, each with its
//! numbers — which model wins each dataset group and where the figure model (the paper's
//! network) stands, what the sensing ladder costs, what the frontier finds, and where models
//! that train their own weights stand. Nothing here names a model kind: models are known by
//! their config names and by what they say of themselves (spiking, trained).

use std::fmt::Write;

use super::context::Ctx;
use super::frontier::Frontier;
use super::rankings::Ranking;
use super::table4;
use crate::results::Role;

/// Three significant digits (`0.0159`, `0.000131`).
fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let d = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.d$}")
}

/// At most this many sentences.
pub const MAX: usize = 8;

fn listed(v: &[String]) -> String {
    match v.len() {
        0 => String::new(),
        1 => v[0].clone(),
        _ => format!("{} and {}", v[..v.len() - 1].join(", "), v[v.len() - 1]),
    }
}

/// One sentence per dataset group: who ranks first where, who is not separated from it, and
/// the figure model's place.
fn groups(ctx: &Ctx, rankings: &[Ranking]) -> Vec<String> {
    let fig = ctx.config.figure_model();
    let mut out = vec![];
    let mut names: Vec<&str> = vec![];
    for k in rankings {
        if !names.contains(&k.group.as_str()) {
            names.push(&k.group);
        }
    }
    for g in names {
        let ks: Vec<&Ranking> = rankings.iter().filter(|k| k.group == g).collect();
        let mut firsts: Vec<(String, Vec<String>)> = vec![];
        for k in &ks {
            let w = &k.rows[0].model;
            match firsts.iter_mut().find(|(m, _)| m == w) {
                Some((_, d)) => d.push(format!("`{}`", k.dataset)),
                None => firsts.push((w.clone(), vec![format!("`{}`", k.dataset)])),
            }
        }
        let wins: Vec<String> = firsts.iter().map(|(m, d)| format!("`{m}` on {}", listed(d))).collect();
        let ties: Vec<String> = ks
            .iter()
            .flat_map(|k| k.rows.iter().filter(|r| r.p_holm.is_some() && !r.separated()).map(move |r| format!("`{}` on `{}`", r.model, k.dataset)))
            .collect();
        let mut s = format!("**{g}**: first {}", listed(&wins));
        if !ties.is_empty() {
            let _ = write!(s, " (not separated from the first: {})", listed(&ties));
        }
        let mine: Vec<String> = ks
            .iter()
            .filter_map(|k| k.rows.iter().find(|r| r.model == fig).map(|r| format!("{} of {} on `{}` (MSE {}, R {:.3}, {:.1}× the best)", r.rank, k.rows.len(), k.dataset, sig(r.mse.0), r.r, r.ratio)))
            .collect();
        if !mine.is_empty() {
            let _ = write!(s, "; the figure model `{fig}` ranks {}", listed(&mine));
        }
        if let Some(first) = ks.first() {
            if let Some((_, v)) = super::report_md::PAPER_TABLE1.iter().find(|(n, _)| *n == first.dataset) {
                let _ = write!(s, " (the paper: MSE {} and R {} on `{}`)", v[1], v[5], first.dataset);
            }
        }
        s.push('.');
        out.push(s);
    }
    out
}

/// The sensing ladder: the step that costs most models most, and the figure model's.
fn ladder(ctx: &Ctx, t4: &[table4::Cell]) -> Option<String> {
    let models = table4::models(t4);
    let steps: Vec<(&str, String, f64)> = models.iter().filter_map(|m| table4::costliest_step(t4, m).map(|(c, _, r)| (*m, c.rung.clone(), r))).collect();
    let mut counts: Vec<(String, usize)> = vec![];
    for (_, rung, _) in &steps {
        match counts.iter_mut().find(|(r, _)| r == rung) {
            Some((_, n)) => *n += 1,
            None => counts.push((rung.clone(), 1)),
        }
    }
    let (rung, n) = counts.iter().max_by_key(|(_, n)| *n)?;
    let (lo, hi) = steps.iter().filter(|s| &s.1 == rung).fold((f64::INFINITY, 0.0f64), |(a, b), s| (a.min(s.2), b.max(s.2)));
    let fig = ctx.config.figure_model();
    let mut s = format!(
        "**Sensing ladder** (Table IV): the costliest one-effect step is `{rung}` for {n} of {} models (their test MSE ×{lo:.1}–×{hi:.1} over the rung before)",
        steps.len()
    );
    if let Some((_, r, x)) = steps.iter().find(|s| s.0 == fig) {
        let _ = write!(s, "; for `{fig}` it is `{r}` (×{x:.1})");
    }
    s.push('.');
    Some(s)
}

/// The frontier, per dataset: the best spiking point at the largest budget against the best
/// non-spiking point there.
fn frontier(f: &Frontier) -> Vec<String> {
    let mut datasets: Vec<&str> = f.points.iter().map(|p| p.dataset.as_str()).collect();
    datasets.dedup();
    let mut parts = vec![];
    for d in datasets {
        let pts: Vec<_> = f.points.iter().filter(|p| p.dataset == d && (p.role == Role::Search || p.role == Role::Sized)).collect();
        let Some(top) = pts.iter().map(|p| p.budget).max() else { continue };
        let at: Vec<_> = pts.iter().filter(|p| p.budget == top).collect();
        let best = |spiking: bool| at.iter().filter(|p| p.spiking == spiking).min_by(|a, b| a.test_mse.0.total_cmp(&b.test_mse.0));
        if let (Some(s), Some(r)) = (best(true), best(false)) {
            let mut p = format!(
                "on `{d}` at {top} neurons the best spiking liquid (`{}`) has test MSE {}, {:.1}× the best non-spiking model there (`{}`, {})",
                s.model,
                sig(s.test_mse.0),
                s.test_mse.0 / r.test_mse.0,
                r.model,
                sig(r.test_mse.0)
            );
            let base = f.points.iter().filter(|p| p.dataset == d && p.role == Role::Baseline).min_by(|a, b| a.test_mse.0.total_cmp(&b.test_mse.0));
            if let Some(b) = base {
                let _ = write!(p, ", and the best model without neurons (`{}`) has {}", b.model, sig(b.test_mse.0));
            }
            parts.push(p);
        }
    }
    if parts.is_empty() {
        return vec![];
    }
    vec![format!("**Frontier** (equal search budgets per model): {}.", parts.join("; "))]
}

/// Models that train their own weights: their rank on every dataset.
fn trained(ctx: &Ctx, rankings: &[Ranking]) -> Vec<String> {
    let mut out = vec![];
    for m in &ctx.selected {
        if !ctx.traits(m).is_some_and(|t| t.trains) {
            continue;
        }
        let ranks: Vec<usize> = rankings.iter().filter_map(|k| k.rows.iter().find(|r| r.model == m.name).map(|r| r.rank)).collect();
        if ranks.is_empty() {
            continue;
        }
        let firsts = ranks.iter().filter(|&&r| r == 1).count();
        let worst = ranks.iter().max().copied().unwrap_or(0);
        let best_ratio = rankings.iter().filter_map(|k| k.rows.iter().find(|r| r.model == m.name)).map(|r| r.ratio).fold(f64::INFINITY, f64::min);
        let worst_ratio = rankings.iter().filter_map(|k| k.rows.iter().find(|r| r.model == m.name)).map(|r| r.ratio).fold(0.0, f64::max);
        out.push(format!(
            "**Trained end to end**, `{}` is first on {firsts} of {} datasets and at worst rank {worst} ({best_ratio:.1}×–{worst_ratio:.1}× the best test MSE).",
            m.name,
            ranks.len()
        ));
    }
    out
}

/// The section.
pub fn markdown(ctx: &Ctx, rankings: &[Ranking], t4: &[table4::Cell], f: &Frontier) -> String {
    let mut v = groups(ctx, rankings);
    v.extend(ladder(ctx, t4));
    v.extend(frontier(f));
    v.extend(trained(ctx, rankings));
    v.truncate(MAX);
    let mut s = String::from("## Answers\n\n");
    for x in &v {
        let _ = writeln!(s, "- {x}");
    }
    s.push_str("\nThese are simulated datasets of this repository (docs/robot.md), not the paper's Lilibot recordings. Details: the rankings below, then every table.\n\n");
    s
}
