//! The grouping step between the plan and the runner: the trials of one runner chunk are
//! grouped so that work is shared, without changing a single result.
//!
//! 1. **One run per distinct run.** Trials that differ only in the readout ridge (the ridge
//!    stage; a grid cell that is also a ridge candidate) have the same model (kind, params,
//!    seed), dataset, scenario and split, hence the same inputs and the same states
//!    (`run_trial` step 3 does not see the ridge): the reservoir runs once and each trial fits
//!    its own readout on those states.
//! 2. **One prefix per model.** Runs that differ only in their scenario (a seed's test-time
//!    sensor faults) have the same model and dataset, and their inputs agree up to the first
//!    faulted sample: they form one pass, and [`run_shared`] simulates the shared prefix once
//!    ([`crate::reservoir::Reservoir::run_forked`]; the paper's faults start at the first test
//!    sample, so 80 % of each fault run is shared). The plan lists a seed's fault scenarios
//!    together so that they meet in one chunk.
//! 3. **Runs of one kind in one pass** (with `RESBENCH_BATCH` > 1, instead of 2). Up to
//!    [`BATCH`] distinct runs of the same kind go to [`run_all`] together, which uses the
//!    kind's one-pass path ([`Reservoir::run_batch`], e.g. the LSM's lockstep engine) when it
//!    has one. Every run's states are bit for bit its single
//!    run's, so `results.csv` is the same whatever the grouping (`tests/batch.rs`,
//!    `tests/determinism.rs`).
//!
//! 4. **Models that train their own weights** (the GRU, `Reservoir::trains`) are trained once
//!    per distinct run, before the pass runs them (never through a shared prefix: each run has
//!    its trained model). The GRU remembers its trainings (`reservoir::gru::memo`), so a seed's
//!    fault runs and transfers, whose training rows are the clean run's, cost one training.
//!
//! Groups run in parallel (rayon); the results come back in chunk order, so the runner appends
//! rows in plan order as before. A group's measured run time is shared evenly by its trials
//! (`timings.csv`, outside the determinism contract).

use std::sync::OnceLock;
use std::time::Instant;

use ndarray::Array2;
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::reservoir::{run_all, run_shared, Kinds, Reservoir, Trained};
use crate::results::{canonical_params, REFERENCE_KIND};

use super::plan::{Terrain, Trial};
use super::runner::{complete, execute, prepare, wrap, Executed};
use super::trial::{finish_trial, train_model, trial_inputs, TrialSpec};
use crate::readout::Ridge;

/// Distinct runs of one kind per pass, unless `RESBENCH_BATCH` (an integer 1–64) says otherwise.
/// Measured on the paper LSM (`cargo bench --bench lsm_batch`, and CPU time of the same work) on
/// the shared 2-core machine: the structure-of-arrays batch makes the neuron update
/// throughput-bound, but a step of the paper network is dominated by its events (spike ring,
/// deliveries, tsodyks exponentials, trains), which stay per network, and K networks' event state
/// no longer fits the first-level cache: K = 4 ran at 0.90× and K = 16 at 0.54× of one network
/// at a time. So the harness runs one network per pass by default; set `RESBENCH_BATCH` where
/// the bench shows a gain. The results are the same bits either way (`tests/batch.rs`;
/// `results.csv` of `configs/quick.toml` compared byte for byte with 1 and 16).
pub const BATCH: usize = 1;

/// [`BATCH`] or the value of `RESBENCH_BATCH` (read once).
pub fn batch_size() -> Result<usize> {
    static SIZE: OnceLock<std::result::Result<usize, String>> = OnceLock::new();
    let v = SIZE.get_or_init(|| match std::env::var("RESBENCH_BATCH") {
        Err(_) => Ok(BATCH),
        Ok(s) => s.trim().parse::<usize>().ok().filter(|k| (1..=64).contains(k)).ok_or(s),
    });
    v.clone().map_err(|s| Error::param("RESBENCH_BATCH", s, "an integer from 1 to 64 (networks per pass)"))
}

/// What makes two trials' reservoir runs identical: everything of the key but the ridge.
fn run_identity(t: &Trial) -> String {
    format!("{}|{}", model_identity(t), t.scenario_name())
}

/// What makes two trials' models and datasets identical: everything of the key but the ridge
/// and the scenario. Runs of one model identity differ only in their faults, so their inputs
/// agree up to the first faulted sample and [`run_shared`] simulates that prefix once.
fn model_identity(t: &Trial) -> String {
    let s = &t.split;
    format!(
        "{}|{}|{}|{}|{}-{}-{}",
        t.model.kind,
        canonical_params(&t.model.params),
        t.terrain,
        t.seed,
        s.train.end,
        s.val.end,
        s.test.end
    )
}

/// Execute the trials of `chunk` (grouped as above, groups in parallel); `done(n)` is called as
/// n trials finish. Results are in chunk order.
pub fn execute_chunk(chunk: &[&Trial], kinds: &Kinds, terrains: &[Terrain], done: &(dyn Fn(usize) + Sync)) -> Vec<Result<Executed>> {
    // runs: distinct run identities, each with the chunk positions of its trials
    let mut runs: Vec<(String, Vec<usize>)> = vec![];
    for (i, t) in chunk.iter().enumerate() {
        // a reference row has no reservoir run: its own run of one (the single path)
        let id = if t.model.kind == REFERENCE_KIND { format!("{i}|{REFERENCE_KIND}") } else { run_identity(t) };
        match runs.iter_mut().find(|(r, _)| *r == id) {
            Some((_, members)) => members.push(i),
            None => runs.push((id, vec![i])),
        }
    }
    // passes: up to `batch` runs of one kind, in order of first appearance
    let batch = match batch_size() {
        Ok(k) => k,
        Err(_) => return chunk.iter().map(|t| Err(wrap(t, batch_size().expect_err("the setting is read once")))).collect(),
    };
    let mut passes: Vec<Vec<usize>> = vec![];
    for (r, (_, members)) in runs.iter().enumerate() {
        let t = chunk[members[0]];
        let joins = |p: &Vec<usize>| {
            let first = chunk[runs[p[0]].1[0]];
            if batch == 1 {
                t.model.kind != REFERENCE_KIND && model_identity(first) == model_identity(t)
            } else {
                p.len() < batch && first.model.kind == t.model.kind
            }
        };
        match passes.iter_mut().find(|p| joins(p)) {
            Some(p) => p.push(r),
            None => passes.push(vec![r]),
        }
    }
    let per_pass: Vec<Vec<(usize, Result<Executed>)>> = passes
        .par_iter()
        .map(|pass| {
            let members: Vec<&[usize]> = pass.iter().map(|&r| runs[r].1.as_slice()).collect();
            let out = execute_pass(chunk, &members, kinds, terrains);
            done(out.len());
            out
        })
        .collect();
    let mut results: Vec<Option<Result<Executed>>> = (0..chunk.len()).map(|_| None).collect();
    for (i, r) in per_pass.into_iter().flatten() {
        results[i] = Some(r);
    }
    results.into_iter().map(|r| r.expect("every trial of the chunk is in one pass")).collect()
}

/// A pass's prepared runs: the trials sharing the run, the model, the spec and the inputs.
type Ready<'a, 'b> = Vec<(&'a [usize], (Box<dyn Reservoir>, TrialSpec<'b>, Array2<f64>))>;

/// Train the pass's models that train their own weights (`Reservoir::trains`): for each run its
/// trained model and the seconds it took (`None` for a fixed reservoir), and the runs whose
/// training failed (redone alone, so that each trial reports its error).
fn train_pass(ready: &Ready) -> (Vec<Option<(Trained, f64)>>, Vec<usize>) {
    let mut trained = vec![];
    let mut failed = vec![];
    for (j, (_, (model, spec, x))) in ready.iter().enumerate() {
        let t0 = Instant::now();
        match train_model(model.as_ref(), spec, x.view()) {
            Ok(t) => trained.push(t.map(|t| (t, t0.elapsed().as_secs_f64()))),
            Err(_) => {
                failed.push(j);
                trained.push(None);
            }
        }
    }
    (trained, failed)
}

/// One pass: `runs[j]` lists the chunk positions of the trials sharing run j. A run whose
/// preparation or run fails is redone trial by trial on the single path ([`execute`]), so that
/// each trial reports exactly the error it reports alone.
fn execute_pass(chunk: &[&Trial], runs: &[&[usize]], kinds: &Kinds, terrains: &[Terrain]) -> Vec<(usize, Result<Executed>)> {
    let start = Instant::now();
    let alone = |members: &[usize]| members.iter().map(|&i| (i, execute(chunk[i], kinds, terrains))).collect::<Vec<_>>();
    if chunk[runs[0][0]].model.kind == REFERENCE_KIND {
        return runs.iter().flat_map(|m| alone(m)).collect();
    }
    let mut out = vec![];
    // the first trial of each run builds the model and the inputs
    let mut ready = vec![];
    for members in runs {
        let t = chunk[members[0]];
        let prepared = prepare(t, kinds, terrains).and_then(|(model, spec)| {
            let x = trial_inputs(model.as_ref(), &spec).map_err(|e| wrap(t, e))?;
            Ok((model, spec, x))
        });
        match prepared {
            Ok(p) => ready.push((*members, p)),
            Err(_) => out.extend(alone(members)),
        }
    }
    // models that train their own weights: trained per run, then run like any reservoir
    let (mut trained, failed) = train_pass(&ready);
    for &j in failed.iter().rev() {
        trained.remove(j);
        out.extend(alone(ready.remove(j).0));
    }
    // the model each run runs: its trained model, or the built one
    let models: Vec<&dyn Reservoir> = ready.iter().zip(&trained).map(|((_, (m, _, _)), t)| t.as_ref().map_or(m.as_ref(), |(t, _)| t.model.as_ref())).collect();
    let group: Vec<_> = ready.iter().zip(&models).map(|((_, (_, _, x)), m)| (*m, x.view())).collect();
    let shared = ready.len() > 1
        && trained.iter().all(|t| t.is_none())
        && ready.windows(2).all(|w| model_identity(chunk[w[0].0[0]]) == model_identity(chunk[w[1].0[0]]));
    let ran = if shared {
        let inputs: Vec<_> = group.iter().map(|(_, x)| *x).collect();
        run_shared(group[0].0, &inputs)
    } else {
        run_all(&group)
    };
    let trials: usize = ready.iter().map(|(members, _)| members.len()).sum();
    let train_total: f64 = trained.iter().flatten().map(|(_, secs)| secs).sum();
    let run_s = (start.elapsed().as_secs_f64() - train_total).max(0.0) / trials.max(1) as f64;
    for (j, ((members, (_, spec, _)), run)) in ready.iter().zip(ran).enumerate() {
        let Ok(run) = run else {
            out.extend(alone(members));
            continue;
        };
        let m = models[j];
        // the training's time, evenly over the run's trials
        let train_s = trained[j].as_ref().map_or(0.0, |(_, secs)| secs / members.len().max(1) as f64);
        for &i in members.iter() {
            let t = chunk[i];
            // same dataset, split and faults as the run's first trial: only the ridge differs
            let spec = TrialSpec { ridge: Ridge { ridge: t.model.ridge }, ..spec.clone() };
            let r = finish_trial(m, &spec, run.clone(), run_s, train_s)
                .map(|mut o| {
                    if let Some((t, _)) = &trained[j] {
                        o.curve = t.curve.clone();
                    }
                    o
                })
                .map_err(|e| wrap(t, e))
                .and_then(|o| complete(t, m, &spec, o));
            out.push((i, r));
        }
    }
    out
}
