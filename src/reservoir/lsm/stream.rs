//! The LSM's stepper: the batch protocol ([`super`]) cut at every readout.
//!
//! Sample k (pattern k) is handled in one `step`: the step current generators are fed the
//! pattern's changes (generator c switches to u_k[c] at onset o_k = t0 + k·interval and, with
//! `gap = zero`, back to 0 at o_k + length), then the engine advances from the readout stamp of
//! pattern k − 1 (0 for the first) to R_k = o_k + length + readout delay, and the row the
//! readout observer emitted at the end of step R_k − 1 is the state. With the defaults that is
//! 600 steps of 0.1 ms per sample (500 under the 50 ms stimulus, 100 in the gap).
//!
//! Why this is the batch run: the engine performs the same steps in the same order; the Poisson
//! noise is the same stream pulled in the same order; a change fed at the start of `step` k is
//! needed first in step o_k + D (D the generator → encoder delay), which is not before R_{k−1}
//! (checked in [`Lsm::start`](super::Lsm)); and the readout rows are the same sums
//! ([`LiquidState::streaming`]). Only the batch run's last slice differs (its spikes are not
//! delivered), and those deliveries land after the last readout, so no state sees them.

use super::params::{Gap, StateKind};
use super::stimulus::Protocol;
use super::Lsm;
use crate::error::{Error, Result};
use crate::reservoir::stream::{check_finite, check_step, Stepper};
use crate::reservoir::Ops;
use crate::seed::{self, Purpose};
use crate::snn::current_input::CurrentInput;
use crate::snn::engine::Engine;
use crate::snn::liquid_state::LiquidState;
use crate::snn::poisson::Poisson;
use crate::snn::time::{ms_to_steps, H};

/// A running LSM.
pub(super) struct LsmStepper<'a> {
    lsm: &'a Lsm,
    engine: Engine<'a>,
    noise: Poisson,
    state: LiquidState,
    protocol: Protocol,
    first_readout: u64,
    samples: u64,
}

impl<'a> LsmStepper<'a> {
    pub(super) fn new(lsm: &'a Lsm) -> Result<Self> {
        let p = &lsm.params;
        let protocol = Protocol::new(p.t0_ms, p.stim_interval_ms, p.stim_length_ms, p.gap == Gap::Hold)?;
        let (on, iv, len) = (protocol.onset, protocol.interval, protocol.length);
        let (first, interval, _) = lsm.schedule(1);
        let net = &lsm.net;
        // The changes of pattern k + 1 are fed after the readout of pattern k: they must not be
        // needed earlier (the state of pattern k would depend on the next sample).
        let d_min = net.currents().iter().map(|c| c.delay as u64).min().unwrap_or(u64::MAX);
        if (on + iv).saturating_add(d_min) < first {
            return Err(Error::param(
                "readout_delay_ms",
                p.readout_delay_ms,
                &format!(
                    "a readout no later than the next pattern's input reaches the encoders \
                     (stim_interval_ms − stim_length_ms + gen_delay_ms = {} ms) for streaming",
                    (iv as f64 - len as f64) * H + d_min as f64 * H
                ),
            ));
        }
        let mut noise = Poisson::new(net.external().len(), p.noise_rate_hz, H, 1, seed::rng(lsm.seed, Purpose::Noise));
        let currents = CurrentInput::fed(net.currents(), net.generators(), 4);
        let engine = Engine::new(net, currents, &mut noise, lsm.simd, u64::MAX);
        let window = ms_to_steps(p.state_window_ms) as u64;
        let state = LiquidState::streaming(&lsm.readout, net.neurons(), first, interval, window, p.state_tau_ms);
        Ok(LsmStepper {
            lsm,
            engine,
            noise,
            state,
            protocol,
            first_readout: first,
            samples: 0,
        })
    }
}

impl Stepper for LsmStepper<'_> {
    fn input_dim(&self) -> usize {
        self.lsm.n_in
    }
    fn state_dim(&self) -> usize {
        self.lsm.readout.len()
    }
    fn samples(&self) -> u64 {
        self.samples
    }
    fn ops(&self) -> Ops {
        let st = self.engine.stats();
        Ops { synaptic_events: st.spike_events, neuron_updates: st.neuron_updates, multiply_adds: 0 }
    }
    fn step(&mut self, input: &[f64], out: &mut [f64]) -> Result<()> {
        let k = self.samples;
        check_step("lsm", k, input, self.lsm.n_in, out, self.lsm.readout.len())?;
        check_finite("lsm", k, input)?;
        let now = self.engine.now();
        let currents = self.engine.currents_mut();
        for (c, &x) in input.iter().enumerate() {
            for (stamp, v) in self.protocol.changes(k, x) {
                currents.feed(c, stamp, v, now)?;
            }
        }
        let readout = self.first_readout + self.protocol.interval * k;
        self.engine.advance(readout, &mut self.noise, &mut self.state)?;
        let (ws, ls) = match self.state.row() {
            Some(row) if self.state.emitted() as u64 == k + 1 => row,
            _ => return Err(Error::numerical("lsm stepper", format!("no readout row for sample {k} at step {readout}"))),
        };
        out.copy_from_slice(match self.lsm.params.state {
            StateKind::WindowSum => ws,
            StateKind::LastSpike => ls,
        });
        self.samples += 1;
        Ok(())
    }
}
