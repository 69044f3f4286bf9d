//! Shared-prefix runs of the liquid with current input ([`crate::reservoir::Reservoir::run_forked`]):
//! the inputs' step current generators agree up to [`fork::shared_steps`], so the engine runs that
//! prefix once and each input goes on from a clone of it with its own generators
//! ([`CurrentInput::rebind`]); the engine advanced in pieces does exactly the operations of the
//! uncut run, so every run is bit for bit [`Lif::simulate_with`]'s. Poisson input has no shared
//! path (its spike draws follow the inputs sample by sample): `run_forked` returns `None`.

use ndarray::{Array2, ArrayView2};
use super::params::LifState;
use super::{build, generators, Lif, VmSampler};
use crate::error::{Error, Result};
use crate::reservoir::{Ops, Run};
use crate::snn::engine::Engine;
use crate::snn::fork;
use crate::snn::model::Model;
use crate::snn::network::Network;
use crate::snn::liquid_state::LiquidState;
use crate::snn::poisson::NoTrains;
use crate::snn::sim::{start, Observer};
use crate::snn::step_current::StepCurrent;
use crate::snn::time::ms_to_steps;

impl Lif {
    /// Runs over `inputs` (current input, one length) sharing their common prefix.
    pub(super) fn run_forked_currents(&self, inputs: &[ArrayView2<f64>]) -> Result<Vec<Run>> {
        let n = inputs[0].nrows();
        let (on, iv, _) = self.grid();
        let mut gens = Vec::with_capacity(inputs.len());
        for x in inputs {
            self.check(*x)?;
            gens.push(generators(*x, self.net.n_in, on, iv)?);
        }
        build::on_network!(&self.net.net, net => self.run_forked_on(net, &gens, n))
    }

    /// [`Lif::run_forked_currents`] on the liquid's network `net` with the generators `gens`.
    fn run_forked_on<M: Model>(&self, net: &Network<M>, gens: &[Vec<StepCurrent>], n: usize) -> Result<Vec<Run>> {
        let (_, iv, first) = self.grid();
        let n_steps = self.steps_for(n);
        let fork = fork::shared_steps(net.currents(), gens, n_steps);
        let engine = start(self.simd, net, n_steps, &gens[0], &mut NoTrains)?;
        let p = &self.params;
        match p.state {
            LifState::Filtered => {
                let window = ms_to_steps(p.state_window_ms) as u64;
                let obs = LiquidState::new(&self.readout, self.net.n, first, iv, n, window, p.state_tau_ms);
                self.continue_each(engine, obs, fork, n_steps, gens, n, |o| o.window_sum)
            }
            LifState::Vm => self.continue_each(engine, VmSampler::new(&self.readout, first, iv, n, true), fork, n_steps, gens, n, |o| o.rows),
        }
    }

    /// Advance `engine` with `obs` to step `fork`, then each of `gens` from a clone to `n_steps`.
    #[allow(clippy::too_many_arguments)]
    fn continue_each<M: Model, O: Observer + Clone + Send + Sync>(
        &self,
        engine: Engine<'_, M>,
        obs: O,
        fork: u64,
        n_steps: u64,
        gens: &[Vec<StepCurrent>],
        n: usize,
        states: impl Fn(O) -> Vec<f64> + Sync,
    ) -> Result<Vec<Run>> {
        fork::continue_each(engine, (NoTrains, obs), fork, n_steps, gens, |e, (_, o)| {
            let states = Array2::from_shape_vec((n, self.net.n), states(o)).map_err(|err| Error::numerical("lif states", err.to_string()))?;
            Ok(Run { states, ops: Ops { synaptic_events: e.stats().spike_events, neuron_updates: self.net.n as u64 * n_steps, multiply_adds: 0 } })
        })
    }
}
