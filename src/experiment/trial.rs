//! One trial, the protocol every model goes through identically (docs/protocol.md §5):
//!
//! 1. torques are copied and the scenario's faults applied in physical units (N·m);
//! 2. the model's encoding is fitted on the *fault-free* training torques and applied;
//! 3. a model that trains its own weights (`Reservoir::trains`, the GRU) is trained on the
//!    encoded inputs and scaled targets of the training rows only (`reservoir::trained`); then
//!    the reservoir (or the trained model) runs once over the whole sequence from a fresh state
//!    (train then test, as the paper's single NEST simulation);
//! 4. targets are min–max scaled per leg with training statistics;
//! 5. the readout (ridge, or RLS run once over the same rows in order) is fitted on the training
//!    states (washout dropped) and predicts every sample; metrics are computed on the train,
//!    validation and test parts;
//! 6. the contact readout (`readout::contact`: stance = GRF above 10 % of a leg's weight share)
//!    is a ridge classifier fitted on the same rows of the same states, scored on the test part.
//!
//! [`fit_trial`] returns, besides the outcome, what was fitted (encoding, target scaling,
//! readout weights): `crate::deploy` builds a trained estimator from exactly this protocol.

use std::time::Instant;

use ndarray::{s, Array2, ArrayView2};

use crate::data::channels::N_LEGS;
use crate::data::encoding::FittedEncoding;
use crate::data::normalise::MinMax;
use crate::data::split::Split;
use crate::data::Dataset;
use crate::error::{Error, Result};
use crate::metrics::{metrics, Metrics};
use crate::readout::contact::{self, ContactScore};
use crate::readout::{FittedRidge, Ridge, Rls, RlsState, Solver};
use crate::reservoir::{Epoch, Ops, Reservoir, Run, Supervision, Trained};
use crate::scenario::Fault;

/// What to run.
#[derive(Debug, Clone)]
pub struct TrialSpec<'a> {
    /// The data.
    pub dataset: &'a Dataset,
    /// Which samples train, validate and test.
    pub split: Split,
    /// The readout.
    pub ridge: Ridge,
    /// `Some`: the readout is RLS (run once over the training rows in order) instead of ridge.
    pub rls: Option<Rls>,
    /// Sensor faults (absolute sample indices of the dataset), applied to the inputs.
    pub faults: Vec<Fault>,
}

/// Wall-clock time of each stage, in seconds.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Timings {
    /// Encoding + reservoir run over all samples.
    pub run_s: f64,
    /// Ridge fit.
    pub fit_s: f64,
    /// Training of the model's own weights (models that train; 0 for a fixed reservoir).
    pub train_s: f64,
}

/// What one trial produced.
#[derive(Debug, Clone)]
pub struct TrialOutcome {
    /// Metrics on the training part ("learning" in the paper's Table I).
    pub train: Metrics,
    /// Metrics on the validation tail, if the split has one.
    pub val: Option<Metrics>,
    /// Metrics on the test part.
    pub test: Metrics,
    /// Scaled targets of every sample (n × 4).
    pub target: Array2<f64>,
    /// Readout predictions of every sample (n × 4), in target units.
    pub prediction: Array2<f64>,
    /// Reservoir states of every sample (n × state_dim).
    pub states: Array2<f64>,
    /// Work done by the reservoir run.
    pub ops: Ops,
    /// Trained parameters: the readout's weights (including bias) plus, for a model that trains
    /// its own weights, those (`Reservoir::trained_params`).
    pub trainable_params: usize,
    /// True when every state is zero (e.g. an entirely silent liquid): the readout can only
    /// predict its bias, and R is 0 by definition.
    pub silent: bool,
    /// Stage timings.
    pub timings: Timings,
    /// Contact detection on the test part: accuracy and F1 per leg (FR, HR, FL, HL).
    pub contact: [ContactScore; N_LEGS],
    /// The training curve of a model that trains its own weights (empty otherwise).
    pub curve: Vec<Epoch>,
}

/// A trial with what it fitted.
#[derive(Debug, Clone)]
pub struct FittedTrial {
    /// The outcome (metrics, states, predictions…).
    pub outcome: TrialOutcome,
    /// The input encoding fitted on the training torques.
    pub encoding: FittedEncoding,
    /// The per-leg target scaling fitted on the training GRFs.
    pub scaler: MinMax,
    /// The readout weights.
    pub readout: FittedRidge,
    /// The rows the readout was fitted on (training part minus the washout).
    pub fit_rows: std::ops::Range<usize>,
    /// The stance threshold θ (newtons) and the contact classifier.
    pub contact_threshold: f64,
    pub contact_readout: FittedRidge,
}

/// Run one trial: [`trial_inputs`], the reservoir run, [`finish_trial`].
pub fn run_trial(model: &dyn Reservoir, spec: &TrialSpec) -> Result<TrialOutcome> {
    fit_trial(model, spec).map(|f| f.outcome)
}

/// Run one trial and keep what it fitted.
pub fn fit_trial(model: &dyn Reservoir, spec: &TrialSpec) -> Result<FittedTrial> {
    let start = Instant::now();
    let (encoding, inputs) = encoded_inputs(model, spec)?;
    let encode_s = start.elapsed().as_secs_f64();
    let t0 = Instant::now();
    let trained = train_model(model, spec, inputs.view())?;
    let train_s = t0.elapsed().as_secs_f64();
    let m = trained.as_ref().map_or(model, |t| t.model.as_ref());
    let t1 = Instant::now();
    let run = m.run(inputs.view())?;
    let run_s = encode_s + t1.elapsed().as_secs_f64();
    let (mut outcome, r) = finish(m, spec, run, run_s, train_s)?;
    if let Some(t) = trained {
        outcome.curve = t.curve;
    }
    Ok(FittedTrial {
        outcome,
        encoding,
        scaler: r.scaler,
        readout: r.readout,
        fit_rows: r.fit_rows,
        contact_threshold: r.contact_threshold,
        contact_readout: r.contact_readout,
    })
}

/// Steps 1–2: the checked split and washout, and the encoded inputs with the scenario's faults.
/// They depend on the model only through its encoding and washout, not on the readout, so trials
/// that differ only in the ridge share them and the run.
pub fn trial_inputs(model: &dyn Reservoir, spec: &TrialSpec) -> Result<Array2<f64>> {
    encoded_inputs(model, spec).map(|(_, x)| x)
}

/// [`trial_inputs`] and the input encoding they were made with (fitted on the fault-free
/// training torques).
fn encoded_inputs(model: &dyn Reservoir, spec: &TrialSpec) -> Result<(FittedEncoding, Array2<f64>)> {
    let ds = spec.dataset;
    let n = ds.len();
    let split = &spec.split;
    if split.test.end > n {
        return Err(Error::param("split", format!("{:?}", split), &format!("ranges inside the {n} samples")));
    }
    let washout = model.washout();
    if washout + 2 > split.train.len() {
        return Err(Error::param(
            "washout",
            washout,
            &format!("fewer than the {} training samples (minus 2)", split.train.len()),
        ));
    }
    let enc = model.encoding().fit_on(ds.torques.view(), split.train.clone());
    let mut torques = ds.torques.clone();
    for f in &spec.faults {
        f.apply(torques.view_mut())?;
    }
    let inputs = enc.apply(torques.view());
    Ok((enc, inputs))
}

/// Step 3's training, for a model that trains its own weights (`Reservoir::trains`): trained
/// on the encoded `inputs` and the min–max scaled targets of `spec.split.train` only (scaled as
/// step 4 scales them), never a validation or test row. `None` for a fixed reservoir.
pub fn train_model(model: &dyn Reservoir, spec: &TrialSpec, inputs: ArrayView2<f64>) -> Result<Option<Trained>> {
    if !model.trains() {
        return Ok(None);
    }
    let rows = spec.split.train.clone();
    let grf = spec.dataset.grf.slice(s![rows.clone(), ..]);
    let targets = MinMax::fit(grf).apply(grf);
    let sup = Supervision { inputs: inputs.slice(s![rows, ..]), targets: targets.view() };
    model.train(&sup).map(Some)
}

/// Steps 4–6 on the `run` of [`trial_inputs`] by `model` (the trained model of
/// [`train_model`] for a model that trains), which took `run_s` seconds after `train_s` seconds
/// of training.
pub fn finish_trial(model: &dyn Reservoir, spec: &TrialSpec, run: Run, run_s: f64, train_s: f64) -> Result<TrialOutcome> {
    finish(model, spec, run, run_s, train_s).map(|(o, _)| o)
}

/// The readouts and scaler a trial fitted, beside its outcome.
struct Readouts {
    scaler: MinMax,
    readout: FittedRidge,
    fit_rows: std::ops::Range<usize>,
    contact_threshold: f64,
    contact_readout: FittedRidge,
}

/// As [`finish_trial`], keeping what was fitted.
fn finish(model: &dyn Reservoir, spec: &TrialSpec, run: Run, run_s: f64, train_s: f64) -> Result<(TrialOutcome, Readouts)> {
    let ds = spec.dataset;
    let n = ds.len();
    let split = &spec.split;
    let washout = model.washout();
    if run.states.nrows() != n || run.states.ncols() != model.state_dim() {
        return Err(Error::numerical(
            model.name(),
            format!("run returned {:?} states for {n} samples × {} features", run.states.dim(), model.state_dim()),
        ));
    }
    if run.states.iter().any(|v| !v.is_finite()) {
        return Err(Error::numerical(model.name(), "the reservoir produced non-finite states"));
    }

    let start = Instant::now();
    let scored = fit_and_score_with(run.states.view(), ds, split, spec.ridge, spec.rls, washout)?;
    let fit_s = start.elapsed().as_secs_f64();
    let outcome = TrialOutcome {
        train: scored.train,
        val: scored.val,
        test: scored.test,
        silent: run.states.iter().all(|v| *v == 0.0),
        trainable_params: scored.trainable_params + model.trained_params(),
        ops: run.ops,
        states: run.states,
        target: scored.target,
        prediction: scored.prediction,
        timings: Timings { run_s, fit_s, train_s },
        contact: scored.contact,
        curve: vec![],
    };
    let r = Readouts {
        scaler: scored.scaler,
        readout: scored.readout,
        fit_rows: scored.fit_rows,
        contact_threshold: scored.contact_threshold,
        contact_readout: scored.contact_readout,
    };
    Ok((outcome, r))
}

/// What the readout made of a trial's states.
#[derive(Debug, Clone)]
pub struct Scored {
    /// Metrics on the training part after the washout.
    pub train: Metrics,
    /// Metrics on the validation tail, if the split has one.
    pub val: Option<Metrics>,
    /// Metrics on the test part.
    pub test: Metrics,
    /// Scaled targets of every sample (n × 4).
    pub target: Array2<f64>,
    /// Readout predictions of every sample (n × 4).
    pub prediction: Array2<f64>,
    /// Trainable readout weights (including bias).
    pub trainable_params: usize,
    /// The target scaling, the readout and the rows it was fitted on.
    pub scaler: MinMax,
    pub readout: FittedRidge,
    pub fit_rows: std::ops::Range<usize>,
    /// Step 6: the stance threshold (N), the contact classifier and its test scores.
    pub contact_threshold: f64,
    pub contact_readout: FittedRidge,
    pub contact: [ContactScore; N_LEGS],
}

/// Steps 4–5 of the protocol on given states (n × features, one row per sample of `ds`): targets
/// min–max scaled per leg with training statistics, the ridge readout fitted on the training
/// part after `washout` samples, predictions and metrics of every part.
pub fn fit_and_score(states: ArrayView2<f64>, ds: &Dataset, split: &Split, ridge: Ridge, washout: usize) -> Result<Scored> {
    fit_and_score_with(states, ds, split, ridge, None, washout)
}

/// Steps 4–6 with the GRF readout ridge (`rls` = None) or RLS over the same rows in order.
pub fn fit_and_score_with(states: ArrayView2<f64>, ds: &Dataset, split: &Split, ridge: Ridge, rls: Option<Rls>, washout: usize) -> Result<Scored> {
    let scaler = MinMax::fit(ds.grf.slice(s![split.train.clone(), ..]));
    let target = scaler.apply(ds.grf.view());
    let fit_rows = split.train.start + washout..split.train.end;
    let (xs, ys) = (states.slice(s![fit_rows.clone(), ..]), target.slice(s![fit_rows.clone(), ..]));
    let readout = match &rls {
        None => ridge.fit(xs, ys)?,
        Some(rls) => {
            let (x, y): (Vec<f64>, Vec<f64>) = (xs.iter().copied().collect(), ys.iter().copied().collect());
            let w = RlsState::fit_rows(rls, &x, &y, xs.ncols(), ys.ncols())?;
            let weights = Array2::from_shape_vec((xs.ncols() + 1, ys.ncols()), w).expect("(p+1) × q weights");
            FittedRidge { weights, solver: Solver::Rls }
        }
    };
    let prediction = readout.predict(states);

    let contact_threshold = contact::stance_threshold(ds.grf.slice(s![split.train.clone(), ..]));
    let labels = contact::labels(ds.grf.slice(s![fit_rows.clone(), ..]), contact_threshold);
    let contact_readout = ridge.fit(xs, labels.view())?;
    let test_states = states.slice(s![split.test.clone(), ..]);
    let contact_scores =
        contact::scores(contact_readout.predict(test_states).view(), ds.grf.slice(s![split.test.clone(), ..]), contact_threshold);

    let part = |r: std::ops::Range<usize>| metrics(target.slice(s![r.clone(), ..]), prediction.slice(s![r, ..]));
    Ok(Scored {
        train: part(fit_rows.clone()),
        val: (!split.val.is_empty()).then(|| part(split.val.clone())),
        test: part(split.test.clone()),
        trainable_params: readout.trainable_params(),
        target,
        prediction,
        scaler,
        readout,
        fit_rows,
        contact_threshold,
        contact_readout,
        contact: contact_scores,
    })
}
