//! The explanation of Table IV's largest steps, from `<out>/ladder_diagnostics.csv`
//! ([`crate::diagnostics::ladder`], docs/protocol.md §14.1): for each model's costliest rung,
//! its memory of that rung's torques and (models with synapses) its input shares beside the
//! previous rung's, and the baselines' test MSE on both rungs (how much a memory-less or a
//! delay-line readout loses there: the task's own change).

use std::path::Path;

use polars::prelude::*;

use crate::diagnostics::ladder::{FILE, HEADER};
use crate::error::{Error, Result};

use super::context::Ctx;
use super::table4::{costliest_step, models, Cell};

/// One row of `ladder_diagnostics.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub model: String,
    pub rung: String,
    pub mc_lag0: f64,
    pub mc_lags_1_5: f64,
    pub mc_torque: f64,
    /// Pooled shares (liquid E, liquid I, encoders, noise), if the model has synapses.
    pub shares: Option<[f64; 4]>,
}

/// Read `<out>/ladder_diagnostics.csv` (polars); `Ok(None)` if it does not exist. Errors name
/// the file, the row and the column.
pub fn read(out: &Path) -> Result<Option<Vec<Row>>> {
    let path = out.join(FILE);
    if !path.exists() {
        return Ok(None);
    }
    let df = CsvReadOptions::default()
        .with_has_header(true)
        .with_infer_schema_length(Some(0))
        .try_into_reader_with_file_path(Some(path.clone()))
        .and_then(|r| r.finish())
        .map_err(|e| Error::data(&path, format!("cannot parse as CSV: {e}")))?;
    let names: Vec<String> = df.get_column_names().iter().map(|s| s.to_string()).collect();
    if names.join(",") != HEADER {
        return Err(Error::data(&path, format!("row 1: expected the header `{HEADER}`")));
    }
    let text = |name: &str| -> Result<Vec<Option<String>>> {
        let c = df.column(name).map_err(|e| Error::data(&path, e.to_string()))?;
        let ca = c.as_materialized_series().str().map_err(|e| Error::data(&path, e.to_string()))?.clone();
        Ok(ca.iter().map(|v| v.map(str::to_string)).collect())
    };
    let num = |name: &str, optional: bool| -> Result<Vec<Option<f64>>> {
        text(name)?
            .into_iter()
            .enumerate()
            .map(|(r, v)| match v.as_deref().map(str::trim) {
                None | Some("") if optional => Ok(None),
                Some(t) if !t.is_empty() => t.parse::<f64>().map(Some).map_err(|_| Error::Cell { file: path.clone(), row: r + 2, column: name.into(), msg: format!("`{t}` is not a number") }),
                _ => Err(Error::Cell { file: path.clone(), row: r + 2, column: name.into(), msg: "empty; expected a number".into() }),
            })
            .collect()
    };
    let (model, rung) = (text("model")?, text("rung")?);
    let (m0, m15, mt) = (num("mc_lag0", false)?, num("mc_lags_1_5", false)?, num("mc_torque", false)?);
    let sh: Vec<Vec<Option<f64>>> = ["share_liquid_e", "share_liquid_i", "share_encoders", "share_noise"].iter().map(|c| num(c, true)).collect::<Result<_>>()?;
    let mut rows = vec![];
    for i in 0..df.height() {
        let shares = match (sh[0][i], sh[1][i], sh[2][i], sh[3][i]) {
            (Some(a), Some(b), Some(c), Some(d)) => Some([a, b, c, d]),
            _ => None,
        };
        rows.push(Row {
            model: model[i].clone().unwrap_or_default(),
            rung: rung[i].clone().unwrap_or_default(),
            mc_lag0: m0[i].unwrap_or(f64::NAN),
            mc_lags_1_5: m15[i].unwrap_or(f64::NAN),
            mc_torque: mt[i].unwrap_or(f64::NAN),
            shares,
        });
    }
    Ok(Some(rows))
}

/// One sentence per model: its costliest step with the diagnostics on both rungs.
pub fn explanations(ctx: &Ctx, cells: &[Cell], rows: &[Row]) -> Vec<String> {
    let baselines: Vec<&str> = ctx.selected.iter().filter(|m| ctx.traits(m).is_some_and(|t| t.baseline)).map(|m| m.name.as_str()).collect();
    let mut out = vec![];
    for m in models(cells) {
        let Some((c, prev, ratio)) = costliest_step(cells, m) else { continue };
        let find = |rung: &str| rows.iter().find(|r| r.model == m && r.rung == rung);
        let (Some(a), Some(b)) = (find(&prev.rung), find(&c.rung)) else { continue };
        let mut s = format!(
            "`{m}` loses most at `{}` (×{ratio:.2}): its memory of the torques' leading component, lags 1–5, {:.2} → {:.2} (lag 0 {:.2} → {:.2})",
            c.rung, a.mc_lags_1_5, b.mc_lags_1_5, a.mc_lag0, b.mc_lag0
        );
        if let (Some(x), Some(y)) = (a.shares, b.shares) {
            s.push_str(&format!(
                "; input shares E/I/encoders/noise {:.2}/{:.2}/{:.2}/{:.2} → {:.2}/{:.2}/{:.2}/{:.2}",
                x[0], x[1], x[2], x[3], y[0], y[1], y[2], y[3]
            ));
        }
        let base: Vec<String> = baselines
            .iter()
            .filter_map(|bn| {
                let at = |r: &str| cells.iter().find(|x| x.model == *bn && x.rung == r).map(|x| x.test.mse.0);
                Some(format!("`{bn}` {:.4} → {:.4}", at(&prev.rung)?, at(&c.rung)?))
            })
            .collect();
        if !base.is_empty() {
            s.push_str(&format!("; on the same step the baselines go {}", base.join(", ")));
        }
        // the reading, not the reservoir: the model keeps as much of the torques as before
        // while models without a reservoir (whose states are the torques) lose too
        let ratios: Vec<f64> = baselines
            .iter()
            .filter(|bn| **bn != m)
            .filter_map(|bn| {
                let at = |r: &str| cells.iter().find(|x| x.model == *bn && x.rung == r).map(|x| x.test.mse.0);
                Some(at(&c.rung)? / at(&prev.rung)?)
            })
            .collect();
        let kept = (b.mc_lags_1_5 - a.mc_lags_1_5).abs() <= 0.1 * a.mc_lags_1_5.abs() && (b.mc_lag0 - a.mc_lag0).abs() <= 0.1 * a.mc_lag0.abs();
        if kept && !ratios.is_empty() && ratios.iter().all(|r| *r > 1.5) {
            let (lo, hi) = ratios.iter().fold((f64::INFINITY, 0.0f64), |(l, h), r| (l.min(*r), h.max(*r)));
            s.push_str(&format!(
                " — its memory of the torques changes by less than 10 % while the baselines lose ×{lo:.1}–×{hi:.1}: the new reading carries less about the force, rather than the reservoir keeping less of it"
            ));
        }
        s.push('.');
        out.push(s);
    }
    out
}
