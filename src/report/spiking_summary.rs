//! REPORT.md's paragraph on the spiking reservoirs beside the figure model (e.g. Maass's LIF
//! liquid beside the paper's LSM): for each selected model that spikes and is not the figure
//! model, its clean test MSE (four-leg mean) on every terrain against every other selected model,
//! and its test MSE under one leg's sensor faults (mean over the faulty-leg scenarios and the four
//! legs) against the others; then against each selected model of the same kind listed before it
//! (a variant, e.g. another input form), the parameters that differ and the clean test MSE per
//! terrain with the ratio. Stated from the committed rows alone; the verdict rule is that of
//! [`super::report_md::summary`] (better or worse by more than one combined std and 1 %).

use std::fmt::Write;

use super::context::Ctx;
use super::table1::Cell;
use super::table2::FaultCell;

fn verdict(me: (f64, f64), o: (f64, f64)) -> (&'static str, i32) {
    let spread = (me.1.powi(2) + o.1.powi(2)).sqrt().max(0.01 * o.0);
    let d = me.0 - o.0;
    if d < -spread {
        ("better than", 1)
    } else if d > spread {
        ("worse than", -1)
    } else {
        ("on par with", 0)
    }
}

/// Mean fault-test MSE (and mean of the per-cell stds) of a model over the faulty-leg scenarios.
fn leg_fault_mse(t2: &[FaultCell], model: &str) -> Option<(f64, f64)> {
    let v: Vec<&FaultCell> = t2.iter().filter(|c| c.cell.model == model && c.scenario.starts_with("leg_") && c.cell.part == "fault" && c.cell.leg == "mean").collect();
    (!v.is_empty()).then(|| {
        let n = v.len() as f64;
        (v.iter().map(|c| c.cell.mse.0).sum::<f64>() / n, v.iter().map(|c| c.cell.mse.1).sum::<f64>() / n)
    })
}

/// The paragraph (empty if no such spiking model was selected).
pub fn paragraph(ctx: &Ctx, t1: &[Cell], t2: &[FaultCell]) -> String {
    let fig = ctx.config.figure_model().to_string();
    let mut out = String::new();
    for s in ctx.selected.iter().filter(|m| m.name != fig && ctx.traits(m).is_some_and(|t| t.spiking)) {
        let neurons = ctx.traits(s).map_or(0, |t| t.liquid_neurons);
        let _ = write!(out, "**`{}`** (kind `{}`, {neurons} liquid neurons) against the other models on clean test data: ", s.name, s.kind);
        let (mut wins, mut losses, mut n) = (0, 0, 0);
        let mut terr = vec![];
        for t in ctx.terrains() {
            let cell = |m: &str| t1.iter().find(|c| c.model == m && c.terrain == t && c.part == "test" && c.leg == "mean");
            let Some(me) = cell(&s.name) else { continue };
            let mut parts = vec![];
            for o in ctx.selected.iter().filter(|o| o.name != s.name) {
                let Some(oc) = cell(&o.name) else { continue };
                let (v, k) = verdict(me.mse, oc.mse);
                n += 1;
                wins += (k > 0) as i32;
                losses += (k < 0) as i32;
                parts.push(format!("{v} `{}` ({:.4})", o.name, oc.mse.0));
            }
            terr.push(format!("on `{t}` MSE {:.4} ± {:.4}, {}", me.mse.0, me.mse.1, parts.join(", ")));
        }
        let _ = write!(out, "{}. It is clearly better in {wins}, clearly worse in {losses} of {n} model×terrain comparisons. ", terr.join("; "));
        if let Some(me) = leg_fault_mse(t2, &s.name) {
            let parts: Vec<String> = ctx
                .selected
                .iter()
                .filter(|o| o.name != s.name)
                .filter_map(|o| leg_fault_mse(t2, &o.name).map(|oc| format!("{} `{}` ({:.4})", verdict(me, oc).0, o.name, oc.0)))
                .collect();
            let _ = write!(out, "With one leg's sensors faulty (`{}`, mean over the faulty-leg scenarios and legs) its test MSE is {:.4}: {}. ", ctx.config.scenarios.terrain, me.0, parts.join(", "));
        }
        variants(&mut out, ctx, t1, s);
        out.push_str("\n\n");
    }
    out
}

/// The parameters in which two entries differ, `key = a` (of `s`) `vs b` (of `o`).
fn param_diff(s: &crate::config::ModelRun, o: &crate::config::ModelRun) -> Vec<String> {
    let mut keys: Vec<&String> = s.params.keys().chain(o.params.keys()).collect();
    keys.sort();
    keys.dedup();
    let show = |v: Option<&toml::Value>| v.map_or("default".to_string(), |v| v.to_string());
    keys.into_iter().filter(|k| s.params.get(*k) != o.params.get(*k)).map(|k| format!("`{k}` {} vs {}", show(s.params.get(k)), show(o.params.get(k)))).collect()
}

/// How `s` compares with the same-kind models listed before it, terrain by terrain.
fn variants(out: &mut String, ctx: &Ctx, t1: &[Cell], s: &crate::config::ModelRun) {
    let pos = ctx.selected.iter().position(|m| m.name == s.name).unwrap_or(0);
    for o in ctx.selected[..pos].iter().filter(|o| o.kind == s.kind && o.rls.is_none() && s.rls.is_none()) {
        let (mut ratios, mut parts, mut better, mut worse) = (vec![], vec![], 0, 0);
        for t in ctx.terrains() {
            let cell = |m: &str| t1.iter().find(|c| c.model == m && c.terrain == t && c.part == "test" && c.leg == "mean");
            let (Some(me), Some(oc)) = (cell(&s.name), cell(&o.name)) else { continue };
            let (_, k) = verdict(me.mse, oc.mse);
            better += (k > 0) as i32;
            worse += (k < 0) as i32;
            ratios.push(me.mse.0 / oc.mse.0);
            parts.push(format!("`{t}` {:.4} vs {:.4}", me.mse.0, oc.mse.0));
        }
        if ratios.is_empty() {
            continue;
        }
        let geo = (ratios.iter().map(|r| r.ln()).sum::<f64>() / ratios.len() as f64).exp();
        let diff = param_diff(s, o);
        let _ = write!(
            out,
            "Against `{}`, the same kind with {}: clean test MSE {} — {:.2}× its MSE (geometric mean over {} terrains), clearly better on {better}, clearly worse on {worse}. ",
            o.name,
            if diff.is_empty() { "the same parameters".to_string() } else { diff.join(", ") },
            parts.join(", "),
            geo,
            ratios.len()
        );
    }
}
