//! Training an estimator: the benchmark's trial protocol (`experiment::fit_trial`, so `train` and
//! `run` fit the very same GRF and contact readouts), its scores on the test split, and the probe.

use super::format::{Bits, Body, Contact, DatasetInfo, EncodingPart, Linear, Probe, Scaling, TestScores};
use super::{probe, Estimator};
use crate::data::split::Split;
use crate::data::Dataset;
use crate::error::{Error, Result};
use crate::experiment::plan::Terrain;
use crate::experiment::{fit_trial, TrialSpec};
use crate::metrics::{LegMetrics, Metrics};
use crate::readout::contact::ContactScore;
use crate::readout::{Ridge, Rls};
use crate::reservoir::{self, ParamMap};

/// What to train.
#[derive(Debug, Clone)]
pub struct TrainSpec<'a> {
    pub dataset: &'a Dataset,
    /// Registered model kind.
    pub kind: &'a str,
    pub params: &'a ParamMap,
    pub seed: u64,
    /// Fraction of samples (from the start) that train; the rest is the test split.
    pub train_frac: f64,
    /// Ridge k of the GRF and contact readouts.
    pub ridge: Ridge,
    /// `Some`: the GRF readout is trained by RLS instead of ridge.
    pub rls: Option<Rls>,
}

/// `x` to 12 significant digits: informational decimals that read back as the same f64 whatever
/// the JSON parser's float algorithm (12 digits and a small exponent are an exact conversion), so
/// load ∘ save is the identity.
pub fn sig12(x: f64) -> f64 {
    if x.is_finite() { format!("{x:.11e}").parse().unwrap_or(x) } else { x }
}

fn round_metrics(m: Metrics) -> Metrics {
    let r = |l: LegMetrics| LegMetrics { mse: sig12(l.mse), std_pct: sig12(l.std_pct), signed_std: sig12(l.signed_std), r: sig12(l.r) };
    Metrics { legs: m.legs.map(r), mean: r(m.mean) }
}

/// Train an estimator (the split is `Split::chronological(n, train_frac, 0, 10)`, as `run`'s).
pub fn train(spec: &TrainSpec) -> Result<Estimator> {
    let ds = spec.dataset;
    let model = reservoir::build(spec.kind, spec.params, spec.seed)?;
    if model.trains() {
        // the estimator file rebuilds the reservoir from (kind, params, seed) and stores only the
        // readouts: a model whose own weights are trained per trial cannot be rebuilt from it
        return Err(Error::param(
            "model",
            spec.kind,
            "a model with fixed dynamics: this one trains its own weights, which the estimator file does not store",
        ));
    }
    let split = Split::chronological(ds.len(), spec.train_frac, 0.0, 10)?;
    let trial = TrialSpec { dataset: ds, split: split.clone(), ridge: spec.ridge, rls: spec.rls, faults: vec![] };
    let fitted = fit_trial(model.as_ref(), &trial)?;
    let threshold = fitted.contact_threshold;
    let classifier = &fitted.contact_readout;
    let scores = fitted.outcome.contact;

    let linear = |solver: &str, rls: Option<Rls>, w: &ndarray::Array2<f64>| Linear {
        solver: solver.to_string(),
        ridge: rls.map_or(spec.ridge.ridge, |r| 1.0 / r.delta),
        rls,
        weights: Bits(w.iter().copied().collect()),
    };
    let body = Body {
        kind: spec.kind.to_string(),
        params: spec.params.clone(),
        seed: spec.seed,
        input_dim: model.input_dim(),
        state_dim: model.state_dim(),
        washout: model.washout(),
        encoding: EncodingPart { encoding: fitted.encoding.encoding, scale: Bits(fitted.encoding.scale.to_vec()) },
        grf_scaling: Scaling { min: Bits(fitted.scaler.min.to_vec()), span: Bits(fitted.scaler.span.to_vec()) },
        grf: linear(if spec.rls.is_some() { "rls" } else { "ridge" }, spec.rls, &fitted.readout.weights),
        contact: Contact { threshold_n: Bits(vec![threshold]), readout: linear("ridge", None, &classifier.weights) },
        dataset: DatasetInfo {
            source: ds.source.display().to_string(),
            fingerprint: Terrain::new("train", ds.clone()).fingerprint,
            samples: ds.len(),
            split,
            sample_period_s: Some(sig12(ds.sample_period())).filter(|p| *p > 0.0),
        },
        test: TestScores { grf: round_metrics(fitted.outcome.test), contact: scores.iter().map(|c| ContactScore { accuracy: sig12(c.accuracy), f1: sig12(c.f1) }).collect() },
        probe: Probe { samples: probe::PROBE_SAMPLES, states_hash: probe::probe_hash(model.as_ref())? },
    };
    let source = ds.source.clone();
    Estimator::new(body, model, &source, super::format::RESBENCH_VERSION)
}
