//! The diagnostics of a reproduction, `<out>/diagnostics.csv`: one row per selected model of
//! the config (at the figure seed), plus the grid model with its y parameter at both ends of the
//! grid (Fig. 4's flat direction), so the report can explain the results with these numbers.
//! A model that trains its own weights in every trial (the GRU) is diagnosed at its seeded
//! initial weights, and its row says so (`<model> (initial weights)`).
//!
//! Columns: `model, params, seed, neurons, state_dim, rank, mc, mc_lag0, mc_lags_1_5,
//! mc_lags_6_k, kq, gr, streams, stream_len, share_liquid_e, share_liquid_i, share_encoders,
//! share_noise, mc_by_lag` — shares pooled over the liquid neurons (empty for models without
//! synapses), `mc_by_lag` the MC_k separated by `;`. A row already in the file for the same
//! model name, params and seed is kept, not recomputed (`super::cache`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::{diagnose, Diagnosis, Options};
use crate::error::{Error, Result};
use crate::config::ModelRun;
use crate::results::canonical_params;
use crate::config::Config;
use crate::reservoir::Kinds;

/// File name inside the output directory.
pub const FILE: &str = "diagnostics.csv";
/// Header of [`FILE`].
pub const HEADER: &str = "model,params,seed,neurons,state_dim,rank,mc,mc_lag0,mc_lags_1_5,mc_lags_6_k,kq,gr,streams,stream_len,share_liquid_e,share_liquid_i,share_encoders,share_noise,mc_by_lag";

/// The models diagnosed for a config: the selected ones, then the grid model at the two ends of
/// the grid's y axis (named `<model> (<param>=<v>)`).
pub fn models(config: &Config, selected: &[ModelRun]) -> Vec<ModelRun> {
    let mut out: Vec<ModelRun> = selected.to_vec();
    if let Some(g) = &config.grid {
        if let Some(base) = selected.iter().find(|m| m.name == g.model) {
            for v in [g.y.from, g.y.to] {
                let mut m = base.clone();
                m.params.insert(g.y.param.clone(), toml::Value::Integer(v));
                if m.params != base.params && !out.iter().any(|o| o.params == m.params && o.kind == m.kind) {
                    m.name = format!("{} ({}={v})", g.model, g.y.param);
                    out.push(m);
                }
            }
        }
    }
    out
}

/// One CSV row.
pub fn row(m: &ModelRun, seed: u64, neurons: usize, state_dim: usize, d: &Diagnosis) -> String {
    let mc = &d.memory.per_lag;
    let sum = |r: std::ops::Range<usize>| mc.get(r.start.min(mc.len())..r.end.min(mc.len())).map_or(0.0, |s| s.iter().sum::<f64>());
    let mut s = format!(
        "{},{},{seed},{neurons},{state_dim},{},{:.6},{:.6},{:.6},{:.6},{},{},{},{}",
        m.name.replace(',', "_"),
        canonical_params(&m.params),
        d.memory.rank,
        d.memory.total,
        sum(0..1),
        sum(1..6),
        sum(6..mc.len()),
        d.ranks.kernel_quality,
        d.ranks.generalisation_rank,
        d.ranks.streams,
        d.ranks.stream_len,
    );
    match &d.shares {
        Some(sh) => {
            for v in sh.pooled() {
                let _ = write!(s, ",{v:.6}");
            }
        }
        None => s.push_str(",,,,"),
    }
    let lags: Vec<String> = mc.iter().map(|v| format!("{v:.6}")).collect();
    let _ = write!(s, ",{}", lags.join(";"));
    s
}

/// Diagnose every model of [`models`] at `config.figures.seed` and write `<out>/diagnostics.csv`.
pub fn write(config: &Config, kinds: &Kinds, selected: &[ModelRun], out: &Path) -> Result<PathBuf> {
    let seed = config.figures.seed;
    let opts = Options::default();
    let path = out.join(FILE);
    let old = super::cache::rows(&path, HEADER, |c| c[..3].join(","));
    let mut text = format!("{HEADER}\n");
    for m in models(config, selected) {
        let model = kinds.build(&m.kind, &m.params, crate::data::channels::N_TORQUES, seed)?;
        // a model that trains its own weights per trial is measured at its initial weights
        let m = if model.trains() { ModelRun { name: format!("{} (initial weights)", m.name), ..m } } else { m };
        if let Some(line) = old.get(&format!("{},{},{seed}", m.name.replace(',', "_"), canonical_params(&m.params))) {
            text.push_str(line);
            text.push('\n');
            continue;
        }
        let d = match diagnose(model.as_ref(), &opts, seed) {
            Ok(d) => d,
            // a decomposition that does not converge leaves the model out of the table, said
            // aloud (NVAR's states under the one-signal probe are rank 5 of 324: the order-fixed
            // Jacobi SVD cycles on such matrices; docs/protocol.md §14.1)
            Err(Error::Numerical { context, msg }) => {
                eprintln!("warning: `{}` left out of {FILE}: {context}: {msg}", m.name);
                continue;
            }
            Err(e) => return Err(e),
        };
        text.push_str(&row(&m, seed, model.neurons(), model.state_dim(), &d));
        text.push('\n');
    }
    crate::atomic_file::write(&path, text.as_bytes())?;
    Ok(path)
}
