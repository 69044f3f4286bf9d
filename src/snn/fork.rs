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

use super::current_input::first_divergence;
use super::network::Network;
use super::poisson::Trains;
use super::sim::{start, Observer, Outcome};
use super::step_current::StepCurrent;
use crate::error::{Error, Result};
use crate::simd::Simd;

/// Simulate `n_steps` of `net` once per generator list of `gens`, each from the same initial
/// state, noise trains `trains` and observer `obs`; the runs' outcomes and observers in list
/// order. The suffixes after the shared prefix run in parallel.
pub fn simulate_forked<T, O>(simd: Simd, net: &Network, n_steps: u64, gens: &[Vec<StepCurrent>], trains: &T, obs: &O) -> Result<Vec<(Outcome, O)>>
where
    T: Trains + Clone + Send + Sync,
    O: Observer + Clone + Send + Sync,
{
    let Some(first) = gens.first() else {
        return Ok(vec![]);
    };
    let fork = gens[1..].iter().map(|g| first_divergence(&net.currents, first, g)).min().unwrap_or(u64::MAX).min(n_steps);
    let (mut trains, mut obs) = (trains.clone(), obs.clone());
    let mut engine = start(simd, net, n_steps, first, &mut trains)?;
    engine.advance(fork, &mut trains, &mut obs)?;
    gens.par_iter()
        .map(|g| {
            if g.len() != net.n_gens {
                return Err(Error::param("generators", g.len(), &format!("{} step current generators", net.n_gens)));
            }
            let (mut e, mut t, mut o) = (engine.clone(), trains.clone(), obs.clone());
            let currents = e.currents_mut().rebind(g).ok_or_else(|| Error::numerical("spiking fork", "the run's currents cannot be rebound"))?;
            *e.currents_mut() = currents;
            e.advance(n_steps, &mut t, &mut o)?;
            Ok((e.finish(), o))
        })
        .collect()
}
