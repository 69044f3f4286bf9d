//! Diagnostics on the rungs of the sensing ladder (docs/protocol.md §14.1),
//! `<out>/ladder_diagnostics.csv`: each selected model at the figure seed, run on each rung's
//! run 1 (encoding fitted on its training part, as in a trial), with
//!
//! ```text
//! u(t)  = v₁ · z(t),   z = the 12 torques standardised on the training part,
//!         v₁ = the leading eigenvector of their training covariance (power iteration)
//! MC_k  = memory_capacity(states, u, washout, 10)     k = 0 … 10 (adjusted R², docs/models.md)
//! ```
//!
//! and, for models with synapses, the pooled input shares over the same run. Columns:
//! `model, params, seed, step, rung, mc_lag0, mc_lags_1_5, mc_torque, share_liquid_e,
//! share_liquid_i, share_encoders, share_noise, dataset` (shares empty for models without
//! synapses; `dataset`: the fingerprint of run 1's numbers, as in the trial keys).
//!
//! A row already in the file with the same model, params, seed, rung and dataset fingerprint is
//! kept as it is instead of recomputed (every row is a pure function of those), so a
//! reproduction whose models and datasets did not change rewrites the file in milliseconds.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use ndarray::{Array1, Array2, ArrayView2, Axis};

use super::memory_capacity;
use crate::config::{Config, ModelRun};
use crate::data::split::Split;
use crate::error::{Error, Result};
use crate::reservoir::Kinds;
use crate::results::canonical_params;

/// File name inside the output directory.
pub const FILE: &str = "ladder_diagnostics.csv";
/// Header of [`FILE`].
pub const HEADER: &str = "model,params,seed,step,rung,mc_lag0,mc_lags_1_5,mc_torque,share_liquid_e,share_liquid_i,share_encoders,share_noise,dataset";

/// One rung as the diagnostics see it: run 1's torques and split.
#[derive(Debug, Clone)]
pub struct Rung<'a> {
    pub step: usize,
    pub name: String,
    pub torques: ArrayView2<'a, f64>,
    pub split: Split,
    /// Fingerprint of run 1's numbers (`Terrain::fingerprint`).
    pub fingerprint: String,
}
/// Largest lag of the torque memory.
pub const MAX_LAG: usize = 10;
/// Power-iteration steps for the leading component (12 × 12: far more than it needs).
const POWER_STEPS: usize = 200;

/// The leading principal component of `torques` (standardised on rows `train`), per sample.
pub fn leading_component(torques: ArrayView2<f64>, train: std::ops::Range<usize>) -> Array1<f64> {
    let tr = torques.slice(ndarray::s![train, ..]);
    let mean = tr.mean_axis(Axis(0)).unwrap_or_else(|| Array1::zeros(torques.ncols()));
    let sd = tr.std_axis(Axis(0), 0.0).mapv(|s| if s > 0.0 { s } else { 1.0 });
    let z = |m: ArrayView2<f64>| -> Array2<f64> { (&m - &mean.view().insert_axis(Axis(0))) / &sd.view().insert_axis(Axis(0)) };
    let zt = z(tr);
    let cov = zt.t().dot(&zt) / zt.nrows().max(1) as f64;
    let mut v = Array1::from_elem(cov.nrows(), 1.0 / (cov.nrows().max(1) as f64).sqrt());
    for _ in 0..POWER_STEPS {
        let w = cov.dot(&v);
        let norm = w.dot(&w).sqrt();
        if norm <= 0.0 {
            break;
        }
        v = w / norm;
    }
    z(torques).dot(&v)
}

/// The identity of a row: its columns before the numbers, and the dataset fingerprint.
fn identity(m: &ModelRun, seed: u64, step: usize, rung: &str, fingerprint: &str) -> String {
    format!("{},{},{seed},{step},{rung}|{fingerprint}", m.name.replace(',', "_"), canonical_params(&m.params))
}

/// One rung's row of one model.
pub fn row(m: &ModelRun, seed: u64, step: usize, rung: &str, mc: &[f64], shares: Option<Vec<f64>>) -> String {
    let sum = |r: std::ops::Range<usize>| mc.get(r.start.min(mc.len())..r.end.min(mc.len())).map_or(0.0, |s| s.iter().sum::<f64>());
    let mut s = format!("{},{},{seed},{step},{rung},{:.6},{:.6},{:.6}", m.name.replace(',', "_"), canonical_params(&m.params), sum(0..1), sum(1..6), sum(0..mc.len()));
    match shares {
        Some(sh) => {
            for v in sh {
                let _ = write!(s, ",{v:.6}");
            }
        }
        None => s.push_str(",,,,"),
    }
    s
}

/// Diagnose every selected model on every rung (`rungs`: (step, name, run 1's torques, its
/// split)) at `config.figures.seed` and write `<out>/ladder_diagnostics.csv`.
pub fn write(config: &Config, kinds: &Kinds, selected: &[ModelRun], rungs: &[Rung], out: &Path) -> Result<PathBuf> {
    let seed = config.figures.seed;
    let path = out.join(FILE);
    let old = super::cache::rows(&path, HEADER, |c| format!("{}|{}", c[..5].join(","), c[c.len() - 1]));
    let mut text = format!("{HEADER}\n");
    for m in selected {
        for Rung { step, name: rung, torques, split, fingerprint } in rungs {
            if let Some(line) = old.get(&identity(m, seed, *step, rung, fingerprint)) {
                text.push_str(line);
                text.push('\n');
                continue;
            }
            let model = kinds.build(&m.kind, &m.params, torques.ncols(), seed)?;
            let inputs = model.encoding().fit_on(*torques, split.train.clone()).apply(*torques);
            let run = model.run(inputs.view())?;
            let u = leading_component(*torques, split.train.clone()).to_vec();
            let washout = model.washout().max(MAX_LAG);
            let what = || format!("ladder diagnostics of `{}` on `{rung}`", m.name);
            let mc = memory_capacity(run.states.view(), &u, washout, MAX_LAG).map_err(|e| Error::numerical(&what(), e.to_string()))?;
            let shares = model.input_shares(inputs.view())?.map(|s| s.pooled());
            text.push_str(&row(m, seed, *step, rung, &mc.per_lag, shares));
            text.push(',');
            text.push_str(fingerprint);
            text.push('\n');
        }
    }
    crate::atomic_file::write(&path, text.as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_leading_component_is_the_shared_direction() {
        // three channels driven by one signal s plus small independent parts: the component is
        // ±s (standardised), whatever the channels' scales and offsets
        let n = 2000;
        let s: Vec<f64> = (0..n).map(|t| (t as f64 * 0.07).sin()).collect();
        let e = |t: usize, k: usize| (((t * 7919 + k * 104_729) % 1000) as f64 / 1000.0 - 0.5) * 0.05;
        let x = Array2::from_shape_fn((n, 3), |(t, k)| [3.0, -0.5, 10.0][k] * s[t] + [1.0, 2.0, -4.0][k] + e(t, k));
        let u = leading_component(x.view(), 0..n);
        let mean = s.iter().sum::<f64>() / n as f64;
        let cov: f64 = u.iter().zip(&s).map(|(a, b)| a * (b - mean)).sum::<f64>();
        let (uu, ss): (f64, f64) = (u.dot(&u), s.iter().map(|b| (b - mean).powi(2)).sum());
        let r = cov / (uu * ss).sqrt();
        assert!(r.abs() > 0.999, "correlation with the shared signal {r}");
    }
}
