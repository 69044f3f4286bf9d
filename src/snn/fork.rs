//! Runs of one network over several input current lists that agree on a prefix (a clean test
//! run and its test-time sensor faults: the inputs differ only from the first faulted sample).
//!
//! The network, its initial state and its noise trains are the same for every list, and up to
//! the first step whose currents differ ([`first_divergence`]) every run performs the same
//! operations on the same state. So the shared prefix is simulated once; the engine, the noise
//! trains and the observer are then cloned and each run goes on from there on its own
//! generators ([`CurrentInput::rebind`]). The engine can be advanced in pieces with exactly the
//! operations of the uncut run ([`super::engine`]), so each run's observer, states and counts
//! are bit for bit those of [`super::sim::simulate_on`] on its own list (`tests/batch.rs`).

use rayon::prelude::*;

use super::current_input::{first_divergence, CurrentInput};
use super::engine::Engine;
use super::model::Model;
use super::network::{CurrentConn, Network};
use super::poisson::Trains;
use super::sim::{start, Observer, Outcome};
use super::step_current::StepCurrent;
use crate::error::{Error, Result};
use crate::simd::Simd;

/// A spiking engine that runs in pieces with exactly the operations of the uncut run, and whose
/// input currents can be switched between two pieces: the [`Engine`] of any model, carrying its
/// trains and observer. `C` is what a run carries besides the engine.
pub trait Resumable<'a, C>: Clone + Send + Sync {
    /// Simulate steps `now() .. until`.
    fn advance_to(&mut self, until: u64, carry: &mut C) -> Result<()>;
    /// The input currents, to rebind between two pieces.
    fn currents(&mut self) -> &mut CurrentInput<'a>;
}

impl<'a, M, T, O> Resumable<'a, (T, O)> for Engine<'a, M>
where
    M: Model,
    T: Trains + Clone + Send + Sync,
    O: Observer + Clone + Send + Sync,
{
    fn advance_to(&mut self, until: u64, (trains, obs): &mut (T, O)) -> Result<()> {
        self.advance(until, trains, obs)
    }
    fn currents(&mut self) -> &mut CurrentInput<'a> {
        self.currents_mut()
    }
}

/// The steps every run on one of `gens` shares with the run on the first (at most `n_steps`):
/// the earliest [`first_divergence`] of the others from the first.
pub fn shared_steps(conns: &[CurrentConn], gens: &[Vec<StepCurrent>], n_steps: u64) -> u64 {
    let Some((first, rest)) = gens.split_first() else { return n_steps };
    rest.iter().map(|g| first_divergence(conns, first, g)).min().unwrap_or(u64::MAX).min(n_steps)
}

/// Advance `engine` with `carry` to step `fork`, then, for each generator list of `gens`, a
/// clone of both on that list's currents to `n_steps`, handed to `finish`; the results in list
/// order. The suffixes run in parallel.
pub fn continue_each<'a, C, E, R>(
    mut engine: E,
    mut carry: C,
    fork: u64,
    n_steps: u64,
    gens: &'a [Vec<StepCurrent>],
    finish: impl Fn(E, C) -> Result<R> + Sync,
) -> Result<Vec<R>>
where
    E: Resumable<'a, C>,
    C: Clone + Send + Sync,
    R: Send,
{
    engine.advance_to(fork, &mut carry)?;
    gens.par_iter()
        .map(|g| {
            let (mut e, mut c) = (engine.clone(), carry.clone());
            let currents = e.currents().rebind(g).ok_or_else(|| Error::numerical("spiking fork", "the run's currents cannot be rebound"))?;
            *e.currents() = currents;
            e.advance_to(n_steps, &mut c)?;
            finish(e, c)
        })
        .collect()
}

/// Simulate `n_steps` of `net` once per generator list of `gens`, each from the same initial
/// state, noise trains `trains` and observer `obs`; the runs' outcomes and observers in list
/// order. The suffixes after the shared prefix run in parallel.
pub fn simulate_forked<M, T, O>(simd: Simd, net: &Network<M>, n_steps: u64, gens: &[Vec<StepCurrent>], trains: &T, obs: &O) -> Result<Vec<(Outcome, O)>>
where
    M: Model,
    T: Trains + Clone + Send + Sync,
    O: Observer + Clone + Send + Sync,
{
    let Some(first) = gens.first() else {
        return Ok(vec![]);
    };
    if let Some(g) = gens.iter().find(|g| g.len() != net.n_gens) {
        return Err(Error::param("generators", g.len(), &format!("{} step current generators", net.n_gens)));
    }
    let fork = shared_steps(&net.currents, gens, n_steps);
    let mut trains = trains.clone();
    let engine = start(simd, net, n_steps, first, &mut trains)?;
    continue_each(engine, (trains, obs.clone()), fork, n_steps, gens, |e, (_, o)| Ok((e.finish(), o)))
}
