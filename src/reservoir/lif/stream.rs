//! The liquid's stepper: the batch protocol ([`super`]) cut at every readout. Sample k feeds its
//! 12 amplitude changes (stamp o_k) and advances the engine from the readout of sample k − 1 to
//! R_k = o_{k+1} + readout delay; the change is first used in step o_k + input delay ≥ R_{k−1}
//! (`readout_delay_ms ≤ input_delay_ms` is validated), so the steps, their order and the readout
//! sums are those of the batch run. With Poisson input, sample k's spikes are drawn when it
//! arrives, over its span [R_{k−1}, R_k) (the engine stands at R_{k−1}), from the same
//! `seed::rng(seed, Noise)` stream in the same order as the batch run. Only the batch run's last slice is not delivered, and those
//! deliveries would land after the last readout.

use super::{Lif, LifState, VmSampler};
use crate::error::{Error, Result};
use crate::reservoir::stream::{check_finite, check_step, Stepper};
use crate::reservoir::Ops;
use crate::seed::{self, Purpose};
use crate::snn::current_input::CurrentInput;
use crate::snn::engine::Engine;
use crate::snn::model::Model;
use crate::snn::network::Network;
use crate::snn::liquid_state::LiquidState;
use crate::snn::time::ms_to_steps;
use rand_chacha::ChaCha8Rng;

use super::spikes::{draw_sample, SpikeInput};

enum Readout {
    Filtered(LiquidState),
    Vm(VmSampler),
}

/// A running liquid.
pub(super) struct LifStepper<'a, M: Model> {
    lif: &'a Lif,
    engine: Engine<'a, M>,
    /// The Poisson input's queued spikes (empty with current input).
    spikes: SpikeInput,
    readout: Readout,
    on: u64,
    iv: u64,
    first: u64,
    samples: u64,
    /// The Poisson input's stream (None with current input).
    rng: Option<ChaCha8Rng>,
}

impl<'a, M: Model> LifStepper<'a, M> {
    /// The liquid `lif` streaming on its network `network`.
    pub(super) fn new(lif: &'a Lif, network: &'a Network<M>) -> Result<Self> {
        let p = &lif.params;
        let (on, iv, first) = lif.grid();
        let net = &lif.net;
        let (currents, mut spikes, rng) = if net.spike_input {
            (CurrentInput::new(&[], &[]), SpikeInput::new(net.n_in, 64), Some(seed::rng(lif.seed, Purpose::Noise)))
        } else {
            (CurrentInput::fed(network.currents(), net.n_in, 4), SpikeInput::none(), None)
        };
        let engine = Engine::new(network, currents, &mut spikes, lif.simd, u64::MAX);
        let readout = match p.state {
            LifState::Filtered => Readout::Filtered(LiquidState::streaming(&lif.readout, net.n, first, iv, ms_to_steps(p.state_window_ms) as u64, p.state_tau_ms)),
            LifState::Vm => Readout::Vm(VmSampler::new(&lif.readout, first, iv, usize::MAX, false)),
        };
        Ok(LifStepper { lif, engine, spikes, readout, on, iv, first, samples: 0, rng })
    }
}

impl<M: Model> Stepper for LifStepper<'_, M> {
    fn input_dim(&self) -> usize {
        self.lif.net.n_in
    }
    fn state_dim(&self) -> usize {
        self.lif.net.n
    }
    fn samples(&self) -> u64 {
        self.samples
    }
    fn ops(&self) -> Ops {
        Ops { synaptic_events: self.engine.stats().spike_events, neuron_updates: self.lif.net.n as u64 * self.engine.now(), multiply_adds: 0 }
    }
    fn step(&mut self, input: &[f64], out: &mut [f64]) -> Result<()> {
        let k = self.samples;
        check_step("maass", k, input, self.lif.net.n_in, out, self.lif.net.n)?;
        check_finite("maass", k, input)?;
        let now = self.engine.now();
        if let Some(r) = &mut self.rng {
            let (from, to) = self.lif.spike_span(k as usize);
            if from < now {
                return Err(Error::numerical("lif stepper", format!("sample {k}'s input spikes start at step {from}, before the engine's step {now}")));
            }
            draw_sample(&self.lif.params, r, input, from, to, &mut self.spikes);
            self.engine.refill(&mut self.spikes)?;
        } else {
            let o = self.on + self.iv * k;
            let currents = self.engine.currents_mut();
            for (c, &x) in input.iter().enumerate() {
                currents.feed(c, o, x, now)?;
            }
        }
        let until = self.first + self.iv * k;
        let row = match &mut self.readout {
            Readout::Filtered(s) => {
                self.engine.advance(until, &mut self.spikes, s)?;
                (s.emitted() as u64 == k + 1).then(|| s.row().map(|r| r.0)).flatten()
            }
            Readout::Vm(s) => {
                self.engine.advance(until, &mut self.spikes, s)?;
                (s.emitted() as u64 == k + 1).then_some(&s.latest[..])
            }
        };
        match row {
            Some(r) => out.copy_from_slice(r),
            None => return Err(Error::numerical("lif stepper", format!("no readout row for sample {k} at step {until}"))),
        }
        self.samples += 1;
        Ok(())
    }
}
