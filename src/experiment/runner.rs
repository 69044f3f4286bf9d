//! The runner: trials in parallel (rayon), one progress bar, results appended to
//! `<out>/results.csv` as they finish, in plan order.
//!
//! Determinism: trials are computed in parallel in fixed-size chunks of the plan; each chunk's
//! rows are appended in plan order once the chunk is done (with their timings, and the training
//! curves of models that train their own weights in `training.csv`). Every trial is a pure function of its
//! spec (seeded streams, single-threaded BLAS), so `results.csv` is byte-identical whatever
//! `RAYON_NUM_THREADS`. Measured times go to `timings.csv`, outside the determinism contract.
//!
//! Resumption: trials whose key is already in `results.csv` are skipped (a figure trial whose
//! trace file is missing reruns to write the trace, without a second row).

use std::collections::HashSet;
use std::path::Path;

use indicatif::{ProgressBar, ProgressStyle};

use crate::error::{Error, Result};
use crate::readout::Ridge;
use crate::reservoir::{Epoch, Kinds, Reservoir};
use crate::results::store::{self, ResultRow, Timing, RESULTS, TIMINGS, TRAINING};
use crate::results::{Part, Trace, REFERENCE_KIND};

use super::plan::{Terrain, Trial};
use super::trial::{run_trial, TrialOutcome, TrialSpec};

/// Trials per chunk between two appends (fixed, so the flush pattern does not depend on the
/// thread count; the file content never does).
pub const CHUNK: usize = 16;

/// What a run did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RunStats {
    /// Distinct trials in the plan.
    pub planned: usize,
    /// Already in the results file.
    pub skipped: usize,
    /// Computed now.
    pub ran: usize,
}

struct Done {
    row: ResultRow,
    timing: Timing,
    trace: Option<Trace>,
    curve: Vec<Epoch>,
}

/// A trial's row, timing, trace and training curve (empty for a fixed reservoir).
pub type Executed = (ResultRow, Timing, Option<Trace>, Vec<Epoch>);

/// Run one trial and turn it into a results row (and a trace if asked for).
pub fn execute(t: &Trial, kinds: &Kinds, terrains: &[Terrain]) -> Result<Executed> {
    if t.model.kind == REFERENCE_KIND {
        let (row, timing) = super::reference::execute(t, &terrains[t.terrain].data).map_err(|e| wrap(t, e))?;
        return Ok((row, timing, None, vec![]));
    }
    let (model, spec) = prepare(t, kinds, terrains)?;
    let o = run_trial(model.as_ref(), &spec).map_err(|e| wrap(t, e))?;
    complete(t, model.as_ref(), &spec, o)
}

/// An error of trial `t`, naming its key.
pub(super) fn wrap(t: &Trial, e: Error) -> Error {
    Error::Trial { key: t.key.clone(), source: Box::new(e) }
}

/// The built model and the spec of trial `t`.
pub(super) fn prepare<'a>(t: &Trial, kinds: &Kinds, terrains: &'a [Terrain]) -> Result<(Box<dyn Reservoir>, TrialSpec<'a>)> {
    let ds = &terrains[t.terrain].data;
    let model = kinds.build(&t.model.kind, &t.model.params, ds.torques.ncols(), t.seed).map_err(|e| wrap(t, e))?;
    let faults = t.faults().map_err(|e| wrap(t, e))?;
    Ok((model, TrialSpec { dataset: ds, split: t.split.clone(), ridge: Ridge { ridge: t.model.ridge }, rls: t.model.rls, faults }))
}

/// The row, timing and trace of trial `t` from its outcome.
pub(super) fn complete(t: &Trial, model: &dyn Reservoir, spec: &TrialSpec, o: TrialOutcome) -> Result<Executed> {
    let ds = spec.dataset;
    let n = ds.len();
    let ops = o.ops.synaptic_events + o.ops.neuron_updates + o.ops.multiply_adds;
    let row = ResultRow {
        neurons: model.neurons(),
        state_dim: model.state_dim(),
        trainable_params: o.trainable_params,
        fixed_params: model.fixed_params(),
        synaptic_events: o.ops.synaptic_events,
        neuron_updates: o.ops.neuron_updates,
        multiply_adds: o.ops.multiply_adds,
        ops_per_sample: ops as f64 / n as f64,
        silent: o.silent,
        train: o.train,
        val: o.val,
        test: o.test,
        contact: Some(o.contact),
        ..t.row()
    };
    // fit_s on disk: every training of the trial, the model's own (models that train) and the readouts
    let timing = Timing { key: t.key.clone(), run_s: o.timings.run_s, fit_s: o.timings.fit_s + o.timings.train_s, samples: n };
    let trace = t.trace.as_ref().map(|_| {
        let washout = model.washout();
        let mut faulty = vec![false; n];
        for f in &spec.faults {
            for i in f.samples.clone() {
                faulty[i] = true;
            }
        }
        let part = (0..n)
            .map(|i| {
                let s = &t.split;
                if i < s.train.start + washout {
                    Part::Washout
                } else if s.train.contains(&i) {
                    Part::Train
                } else if s.val.contains(&i) {
                    Part::Val
                } else {
                    Part::Test
                }
            })
            .collect();
        Trace { t_s: ds.t_s.to_vec(), part, faulty, target: o.target.clone(), pred: o.prediction.clone() }
    });
    Ok((row, timing, trace, o.curve))
}

/// Keys already in the results file.
pub fn done_keys(out: &Path) -> Result<HashSet<String>> {
    Ok(store::read(&out.join(RESULTS))?.into_iter().map(|r| r.key).collect())
}

/// Run the trials not yet in `<out>/results.csv`, appending their rows in plan order.
pub fn run(trials: &[Trial], kinds: &Kinds, terrains: &[Terrain], out: &Path, label: &str) -> Result<RunStats> {
    store::repair(&out.join(RESULTS))?;
    store::repair(&out.join(TIMINGS))?;
    store::repair(&out.join(TRAINING))?;
    let done = done_keys(out)?;
    let mut seen = HashSet::new();
    let mut stats = RunStats::default();
    let mut todo: Vec<&Trial> = vec![];
    for t in trials {
        if !seen.insert(t.key.as_str()) {
            continue;
        }
        stats.planned += 1;
        let trace_missing = t.trace.as_ref().is_some_and(|f| !out.join("traces").join(f).exists());
        if done.contains(&t.key) && !trace_missing {
            stats.skipped += 1;
        } else {
            todo.push(t);
        }
    }
    let bar = ProgressBar::new(todo.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{msg:>10} [{elapsed_precise}] {wide_bar} {pos}/{len} trials (eta {eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(label.to_string());
    for chunk in todo.chunks(CHUNK) {
        let results: Vec<Result<Done>> = super::group::execute_chunk(chunk, kinds, terrains, &|n| bar.inc(n as u64))
            .into_iter()
            .map(|r| r.map(|(row, timing, trace, curve)| Done { row, timing, trace, curve }))
            .collect();
        let mut rows = vec![];
        let mut timings = vec![];
        let mut curves = vec![];
        let mut failure = None;
        for (t, r) in chunk.iter().zip(results) {
            match r {
                Ok(d) => {
                    if let (Some(f), Some(tr)) = (&t.trace, &d.trace) {
                        tr.write(&out.join("traces").join(f))?;
                    }
                    if !done.contains(&t.key) {
                        rows.push(d.row);
                        timings.push(d.timing);
                        curves.push((t.key.as_str(), d.curve));
                    }
                }
                Err(e) => {
                    failure = Some(e);
                    break;
                }
            }
        }
        store::append(&out.join(RESULTS), &rows)?;
        store::append_timings(&out.join(TIMINGS), &timings)?;
        let curves: Vec<(&str, &[Epoch])> = curves.iter().filter(|(_, c)| !c.is_empty()).map(|(k, c)| (*k, c.as_slice())).collect();
        store::append_curves(&out.join(TRAINING), &curves)?;
        stats.ran += rows.len();
        if let Some(e) = failure {
            bar.abandon();
            return Err(e);
        }
    }
    bar.finish_and_clear();
    Ok(stats)
}
