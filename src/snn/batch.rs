//! Many independent runs in one loop, with their neuron state as a structure of arrays: K
//! networks (seeds, grid cells or search candidates; any sizes and parameters) keep V, U, I, the
//! spike input and the spike flags of all their neurons in one array each, network after network
//! (block k holds network k's neurons, padded to [`izhikevich::LANES`]), so that the neuron
//! update of a step is one vectorised loop over all K·N neurons.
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
//! 2. the neuron update ([`izhikevich::step_all`], the single loop's function) over every
//!    range of consecutive blocks with the same neuron parameters: one range for K seeds of one
//!    model;
//! 3. for every network whose run is not over: its spike scan, deliveries into its own ring and
//!    tsodyks synapses, and its observer ([`Part::outputs`], [`Observer::step_end`]).
//!
//! Bit-identity: every neuron gets the operations of [`izhikevich::step`] on its own values,
//! whatever array it sits in; everything else of a network (ring, synapses, trains, counts,
//! observer) is its own and runs the single loop's code in the single loop's order. So each
//! network's states, spikes, counts and synapse states are bit for bit those of its own run
//! (`tests/batch.rs`). A network whose run is over keeps being updated in step 2 (its results
//! are no longer read, nothing is delivered), so the loop needs no compaction.

use super::engine::Part;
use super::izhikevich::{self, IzhParams};
use super::network::Network;
use super::poisson::Trains;
use super::sim::{whole_run, Observer, Outcome};
use super::step_current::StepCurrent;
use super::time::H;
use crate::error::{Error, Result};
use crate::simd::Simd;

/// One whole run of a batch: the network, its steps and its generators (as for
/// [`super::sim::simulate_on`]).
#[derive(Debug, Clone, Copy)]
pub struct Job<'a> {
    /// The network.
    pub net: &'a Network,
    /// Steps to simulate.
    pub n_steps: u64,
    /// One amplitude schedule per generator.
    pub gens: &'a [StepCurrent],
}

/// K runs in progress, neuron state interleaved by blocks (see the module docs).
struct Batch<'a> {
    parts: Vec<Part<'a>>,
    /// Block k is `off[k] .. off[k + 1]` of the neuron arrays.
    off: Vec<usize>,
    /// Ranges of consecutive blocks with bit-identical neuron parameters.
    ranges: Vec<(usize, usize, IzhParams)>,
    v: Vec<f64>,
    u: Vec<f64>,
    cur: Vec<f64>,
    s_in: Vec<f64>,
    spk: Vec<u8>,
    /// Steps of each run.
    until: Vec<u64>,
}

fn same_bits(a: &IzhParams, b: &IzhParams) -> bool {
    let f = |p: &IzhParams| [p.a, p.b, p.c, p.d, p.v_th, p.i_e, p.v_min, p.v_init].map(f64::to_bits);
    f(a) == f(b)
}

impl<'a> Batch<'a> {
    fn new<T: Trains>(jobs: &[Job<'a>], trains: &mut [T]) -> Result<Self> {
        let mut off = vec![0usize];
        let mut parts = Vec::with_capacity(jobs.len());
        let mut ranges: Vec<(usize, usize, IzhParams)> = vec![];
        for (j, t) in jobs.iter().zip(trains.iter_mut()) {
            let (currents, last_slice) = whole_run(j.net, j.n_steps, j.gens)?;
            parts.push(Part::new(j.net, currents, t, last_slice));
            let lo = *off.last().expect("starts with 0");
            let hi = lo + j.net.n.next_multiple_of(izhikevich::LANES);
            off.push(hi);
            match ranges.last_mut() {
                Some(r) if same_bits(&r.2, &j.net.izh) => r.1 = hi,
                _ => ranges.push((lo, hi, j.net.izh)),
            }
        }
        let total = *off.last().expect("starts with 0");
        let (mut v, mut u) = (vec![0.0; total], vec![0.0; total]);
        for (k, j) in jobs.iter().enumerate() {
            v[off[k]..off[k + 1]].fill(j.net.izh.v_init);
            u[off[k]..off[k + 1]].fill(j.net.u_init.value());
        }
        Ok(Batch {
            parts,
            off,
            ranges,
            v,
            u,
            cur: vec![0.0; total],
            s_in: vec![0.0; total],
            spk: vec![0u8; total],
            until: jobs.iter().map(|j| j.n_steps).collect(),
        })
    }
}

/// [`super::sim::simulate_on`] for every job in one loop: `outcomes[k]` is bit for bit the
/// outcome of `simulate_on(simd, jobs[k].net, jobs[k].n_steps, jobs[k].gens, &mut trains[k],
/// &mut obs[k])`, and the trains and observers are left as that call leaves them. On an error
/// (a train that is not strictly increasing) the runs are left part-way: rerun them one at a
/// time to find which.
pub fn simulate_all_on<T: Trains, O: Observer>(simd: Simd, jobs: &[Job], trains: &mut [T], obs: &mut [O]) -> Result<Vec<Outcome>> {
    if trains.len() != jobs.len() || obs.len() != jobs.len() {
        return Err(Error::param("batch", format!("{} jobs, {} train sources, {} observers", jobs.len(), trains.len(), obs.len()), "one train source and observer per job"));
    }
    let mut b = Batch::new(jobs, trains)?;
    body_on(simd, &mut b, trains, obs)?;
    Ok(b.parts.into_iter().zip(&b.until).map(|(p, &m)| p.finish(m)).collect())
}

crate::simd::multiversion! {
    /// [`body`] compiled for the level `simd`.
    fn body_on<T: Trains, O: Observer>(b: &mut Batch, trains: &mut [T], obs: &mut [O]) -> Result<()> {
        scalar => body::<T, O, true>(b, trains, obs),
        vector => body::<T, O, false>(b, trains, obs),
    }
}

/// The loop of steps 1–3 above, until the longest run is over.
#[inline(always)]
fn body<T: Trains, O: Observer, const SCALAR: bool>(b: &mut Batch, trains: &mut [T], obs: &mut [O]) -> Result<()> {
    let Batch { parts, off, ranges, v, u, cur, s_in, spk, until } = b;
    let end = until.iter().copied().max().unwrap_or(0);
    for m in 0..end {
        for (k, (p, t)) in parts.iter_mut().zip(trains.iter_mut()).enumerate() {
            if m < until[k] {
                let (lo, hi) = (off[k], off[k + 1]);
                p.inputs(m, t, &mut cur[lo..hi], &mut s_in[lo..hi])?;
            }
        }
        let mut any = false;
        for &(lo, hi, ref p) in ranges.iter() {
            let (v, u, cur, s_in, spk) = (&mut v[lo..hi], &mut u[lo..hi], &cur[lo..hi], &mut s_in[lo..hi], &mut spk[lo..hi]);
            any |= if SCALAR { izhikevich::step_all_scalar(p, H, v, u, cur, s_in, spk) } else { izhikevich::step_all(p, H, v, u, cur, s_in, spk) };
        }
        if any || O::WANTS_STEP {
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
                if O::WANTS_STEP {
                    let n = p.net.n;
                    o.step_end(m, &v[lo..lo + n], &u[lo..lo + n]);
                }
            }
        }
    }
    Ok(())
}
