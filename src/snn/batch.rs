//! Many independent runs of one neuron model in one loop, with their neuron state as a structure
//! of arrays: K networks (seeds, grid cells or search candidates; any sizes and parameters) keep
//! the model's arrays, I, the spike input and the spike flags of all their neurons in one array
//! each, network after network (block k holds network k's neurons, padded to the model's lanes),
//! so that the neuron update of a step is one vectorised loop over all K·N neurons.
//!
//! Why: one run of a small liquid is latency-bound. Step m + 1 of a network needs its V of
//! step m, so the neuron update's chain of ≈ 13 dependent floating-point operations is paid once
//! per step whatever the vector width, and a 30-neuron network fills four AVX-512 registers. The
//! K·N updates of one step of K networks are independent: one loop over them is bound by
//! arithmetic throughput instead of that chain.
//!
//! Per step m, with the step's two halves written once in [`Part`] (`engine.rs`) and used by the
//! single loop too:
//!
//! 1. for every network whose run is not over: its generator currents, external train events
//!    and spike ring slot m into its block of I and the spike input ([`Part::inputs`]);
//! 2. the model's update (the single loop's function) over every range of consecutive blocks
//!    whose shared constants are bit-identical ([`Model::same_update`]): one range for K seeds of
//!    one model;
//! 3. for every network whose run is not over: its spike scan, its slice's deliveries into its
//!    own rings and tsodyks synapses, and its observer ([`Part::outputs`], [`Part::end_step`],
//!    [`Observer::step_end`]).
//!
//! Bit-identity: every neuron gets the operations of the model's update on its own values,
//! whatever array it sits in; everything else of a network (ring, synapses, trains, counts,
//! observer) is its own and runs the single loop's code in the single loop's order. So each
//! network's states, spikes, counts and synapse states are bit for bit those of its own run
//! (`tests/batch.rs`). A network whose run is over keeps being updated in step 2 (its results
//! are no longer read, nothing is delivered), so the loop needs no compaction.

use super::engine::Part;
use super::model::{Arrays, Model};
use super::network::Network;
use super::poisson::Trains;
use super::sim::{whole_run, Observer, Outcome};
use super::step_current::StepCurrent;
use crate::error::{Error, Result};
use crate::simd::Simd;

/// One whole run of a batch: the network, its steps and its generators (as for
/// [`super::sim::simulate_on`]).
#[derive(Debug, Clone, Copy)]
pub struct Job<'a, M: Model = super::izhikevich::Izhikevich> {
    /// The network.
    pub net: &'a Network<M>,
    /// Steps to simulate.
    pub n_steps: u64,
    /// One amplitude schedule per generator.
    pub gens: &'a [StepCurrent],
}

/// K runs in progress, neuron state concatenated by blocks (see the module docs).
struct Batch<'a, M: Model> {
    parts: Vec<Part<'a, M>>,
    /// Block k is `off[k] .. off[k + 1]` of the neuron arrays.
    off: Vec<usize>,
    /// Ranges of consecutive blocks with bit-identical shared constants, and their model.
    ranges: Vec<(usize, usize, &'a M)>,
    arrays: M::Arrays,
    cur: Vec<f64>,
    /// Spike input, receptor after receptor (stride = all blocks' neurons).
    s_in: Vec<f64>,
    spk: Vec<u8>,
    /// Steps of each run.
    until: Vec<u64>,
}

impl<'a, M: Model> Batch<'a, M> {
    fn new<T: Trains>(jobs: &[Job<'a, M>], trains: &mut [T]) -> Result<Self> {
        let mut off = vec![0usize];
        let mut parts = Vec::with_capacity(jobs.len());
        let mut ranges: Vec<(usize, usize, &'a M)> = vec![];
        let mut arrays: Option<M::Arrays> = None;
        for (j, t) in jobs.iter().zip(trains.iter_mut()) {
            let (currents, last_slice) = whole_run(j.net, j.n_steps, j.gens)?;
            parts.push(Part::new(j.net, currents, t, last_slice));
            let lo = *off.last().expect("starts with 0");
            let hi = lo + j.net.padded_len();
            off.push(hi);
            let block = j.net.model.padded(&j.net.init, hi - lo);
            match &mut arrays {
                Some(a) => a.append(&block),
                None => arrays = Some(block),
            }
            match ranges.last_mut() {
                Some(r) if r.2.same_update(&j.net.model) => r.1 = hi,
                _ => ranges.push((lo, hi, &j.net.model)),
            }
        }
        let total = *off.last().expect("starts with 0");
        let Some(arrays) = arrays else {
            return Err(Error::param("batch", 0, "at least one job"));
        };
        Ok(Batch { parts, off, ranges, arrays, cur: vec![0.0; total], s_in: vec![0.0; M::RECEPTORS * total], spk: vec![0u8; total], until: jobs.iter().map(|j| j.n_steps).collect() })
    }
}

/// [`super::sim::simulate_on`] for every job in one loop: `outcomes[k]` is bit for bit the
/// outcome of `simulate_on(simd, jobs[k].net, jobs[k].n_steps, jobs[k].gens, &mut trains[k],
/// &mut obs[k])`, and the trains and observers are left as that call leaves them. On an error
/// (a train that is not strictly increasing) the runs are left part-way: rerun them one at a
/// time to find which.
pub fn simulate_all_on<M: Model, T: Trains, O: Observer>(simd: Simd, jobs: &[Job<M>], trains: &mut [T], obs: &mut [O]) -> Result<Vec<Outcome>> {
    if trains.len() != jobs.len() || obs.len() != jobs.len() {
        return Err(Error::param("batch", format!("{} jobs, {} train sources, {} observers", jobs.len(), trains.len(), obs.len()), "one train source and observer per job"));
    }
    if jobs.is_empty() {
        return Ok(vec![]);
    }
    let mut b = Batch::new(jobs, trains)?;
    body_on(simd, &mut b, trains, obs)?;
    Ok(b.parts.into_iter().zip(&b.until).map(|(p, &m)| p.finish(m)).collect())
}

crate::simd::multiversion! {
    /// [`body`] compiled for the level `simd`.
    fn body_on<M: Model, T: Trains, O: Observer>(b: &mut Batch<M>, trains: &mut [T], obs: &mut [O]) -> Result<()> {
        scalar => body::<M, T, O, true>(b, trains, obs),
        vector => body::<M, T, O, false>(b, trains, obs),
    }
}

/// The loop of steps 1–3 above, until the longest run is over.
#[inline(always)]
fn body<M: Model, T: Trains, O: Observer, const SCALAR: bool>(b: &mut Batch<M>, trains: &mut [T], obs: &mut [O]) -> Result<()> {
    let Batch { parts, off, ranges, arrays, cur, s_in, spk, until } = b;
    let stride = spk.len();
    let end = until.iter().copied().max().unwrap_or(0);
    for m in 0..end {
        for (k, ((p, t), o)) in parts.iter_mut().zip(trains.iter_mut()).zip(obs.iter_mut()).enumerate() {
            if m < until[k] {
                let (lo, hi) = (off[k], off[k + 1]);
                p.inputs(m, t, &mut cur[lo..hi], &mut s_in[lo..], stride, o)?;
            }
        }
        let mut any = false;
        for &(lo, hi, model) in ranges.iter() {
            any |= model.update::<SCALAR>(arrays, lo, hi, cur, s_in, stride, spk);
        }
        for (k, p) in parts.iter_mut().enumerate() {
            if m < until[k] {
                p.clear_inputs(m, &mut s_in[off[k]..], stride);
            }
        }
        for (k, (p, o)) in parts.iter_mut().zip(obs.iter_mut()).enumerate() {
            if m >= until[k] {
                continue;
            }
            let lo = off[k];
            if any {
                // this network's flags as words, OR-ed without branches: one branch per
                // network (as the single loop's `any`), not one per flag word
                let flags = &spk[lo..off[k + 1]];
                let (words, _) = flags.as_chunks::<8>();
                if words.iter().fold(0u64, |a, w| a | u64::from_le_bytes(*w)) != 0 {
                    p.outputs(m, flags, o);
                }
            }
            p.end_step(m, o);
            if O::WANTS_STEP {
                let n = p.net.n;
                let (v, u) = arrays.observed();
                o.step_end(m, &v[lo..lo + n], &u[lo..lo + n]);
            }
        }
    }
    Ok(())
}
