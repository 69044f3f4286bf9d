//! The "fewer neurons and parameters" claim: per selected model, on its clean final runs.
//! `efficiency.csv` columns:
//!
//! ```text
//! model, kind, params, ridge, neurons, state_dim, trainable_params, fixed_params,
//! synaptic_events_per_sample, neuron_updates_per_sample, multiply_adds_per_sample,
//! ops_per_sample, energy_per_estimate_nj, time_per_sample_us, train_time_s
//! ```
//!
//! Operations are `Run::ops` divided by the samples run (synaptic events + neuron updates for
//! spiking models, multiply-adds for rate models); energy per estimate is [`super::energy`]'s
//! estimate from those counts and the readout, mean over the seeds; time is the measured reservoir-run time
//! (encoding + run, `timings.csv`) per sample, mean over the seeds; training time is the measured
//! `fit_s` of a trial (the model's own training, for models that train, and the readout fits),
//! mean over the seeds — the two non-deterministic columns of the report.

use std::collections::HashMap;
use std::path::Path;

use crate::error::Result;

use super::context::Ctx;
use super::csv_table::Table;
use super::stats::mean_sd;

/// One model's costs.
#[derive(Debug, Clone)]
pub struct Cost {
    pub model: String,
    pub kind: String,
    pub params: String,
    pub ridge: f64,
    pub neurons: u64,
    pub state_dim: u64,
    pub trainable: u64,
    pub fixed: u64,
    pub syn_per_sample: f64,
    pub upd_per_sample: f64,
    pub mac_per_sample: f64,
    pub ops_per_sample: f64,
    /// Estimated energy per estimate (nJ), [`super::energy`].
    pub energy_nj: f64,
    pub time_us: f64,
    /// Measured training seconds per trial (model and readouts).
    pub train_s: f64,
}

/// Costs of every selected model with clean final rows.
pub fn costs(ctx: &Ctx) -> Vec<Cost> {
    let times: HashMap<&str, f64> = ctx.timings.iter().map(|t| (t.key.as_str(), 1e6 * t.run_s / t.samples.max(1) as f64)).collect();
    let fits: HashMap<&str, f64> = ctx.timings.iter().map(|t| (t.key.as_str(), t.fit_s)).collect();
    ctx.selected
        .iter()
        .filter_map(|m| {
            let rows = ctx.final_rows(&m.name, None, "clean");
            let r = rows.first()?;
            let n = |r: &&crate::results::ResultRow| (r.n_train + r.n_val + r.n_test) as f64;
            let per = |f: fn(&crate::results::ResultRow) -> u64| mean_sd(&rows.iter().map(|r| f(r) as f64 / n(r)).collect::<Vec<_>>()).0;
            let t: Vec<f64> = rows.iter().filter_map(|r| times.get(r.key.as_str()).copied()).collect();
            let f: Vec<f64> = rows.iter().filter_map(|r| fits.get(r.key.as_str()).copied()).collect();
            Some(Cost {
                model: m.name.clone(),
                kind: m.kind.clone(),
                params: r.params.clone(),
                ridge: m.ridge,
                neurons: r.neurons as u64,
                state_dim: r.state_dim as u64,
                trainable: r.trainable_params as u64,
                fixed: r.fixed_params as u64,
                syn_per_sample: per(|r| r.synaptic_events),
                upd_per_sample: per(|r| r.neuron_updates),
                mac_per_sample: per(|r| r.multiply_adds),
                ops_per_sample: mean_sd(&rows.iter().map(|r| r.ops_per_sample).collect::<Vec<_>>()).0,
                energy_nj: mean_sd(&rows.iter().map(|r| super::energy::of_row(r)).collect::<Vec<_>>()).0,
                time_us: mean_sd(&t).0,
                train_s: mean_sd(&f).0,
            })
        })
        .collect()
}

/// Write `efficiency.csv`.
pub fn write(ctx: &Ctx, path: &Path) -> Result<Vec<Cost>> {
    let c = costs(ctx);
    Table::of(&c)
        .text("model", |x| &x.model)
        .text("kind", |x| &x.kind)
        .text("params", |x| &x.params)
        .num("ridge", |x| x.ridge)
        .int("neurons", |x| x.neurons)
        .int("state_dim", |x| x.state_dim)
        .int("trainable_params", |x| x.trainable)
        .int("fixed_params", |x| x.fixed)
        .num("synaptic_events_per_sample", |x| x.syn_per_sample)
        .num("neuron_updates_per_sample", |x| x.upd_per_sample)
        .num("multiply_adds_per_sample", |x| x.mac_per_sample)
        .num("ops_per_sample", |x| x.ops_per_sample)
        .num("energy_per_estimate_nj", |x| x.energy_nj)
        .num("time_per_sample_us", |x| x.time_us)
        .num("train_time_s", |x| x.train_s)
        .write(path)?;
    Ok(c)
}
