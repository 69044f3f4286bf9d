//! The run state of the liquid and its step loop, NEST's order per step m (docs/nest-semantics.md
//! §3.2): the input spikes of step m ([`SpikeInput`], Poisson input) go into slot m + d of their
//! targets, generator by generator; the input currents that change in step m are recomputed
//! ([`CurrentInput`]); every neuron takes the [`super::neuron`] step with spike slot m
//! (excitatory and inhibitory channels, split by the sign of the weight as
//! `iaf_psc_exp::handle` does) and the current stored in step m − 1. The liquid's own spikes
//! (stamp m + 1) are delivered as NEST delivers them, at the end of their `min_delay` slice
//! (steps [s·md, (s+1)·md)): in step order, each step's neurons in index order, each runs its
//! `tsodyks_synapse`s in CSR order (update at the stamp time, w·Δy into slot m + d of the
//! target). A slot can thus receive input spikes of a slice before the liquid's spikes of the
//! same slice, in NEST's order. Spikes of steps ≥ `deliver_before` are not delivered (NEST's
//! last slice never reaches its synapses).
//!
//! The run can be advanced in pieces ([`Engine::advance`]); every buffer is allocated in
//! [`Engine::new`], the loop allocates nothing.

use super::build::LifNet;
use super::pass::{self, ConstArrays, StateArrays};
use super::spikes::SpikeInput;
use crate::snn::current_input::CurrentInput;
use crate::snn::fired::push_fired;
use crate::snn::ring::Ring;
use crate::snn::sim::Observer;
use crate::snn::time::stamp_ms;
use crate::snn::tsodyks::Tsodyks;
use crate::simd::Simd;

/// A run in progress.
#[derive(Debug, Clone)]
pub struct Engine<'a> {
    net: &'a LifNet,
    simd: Simd,
    consts: ConstArrays,
    st: StateArrays,
    cur: Vec<f64>,
    ring_ex: Ring,
    ring_in: Ring,
    tso: Vec<Tsodyks>,
    currents: CurrentInput<'a>,
    input_spikes: SpikeInput,
    fired: Vec<u32>,
    /// Spikes of the present slice, (neuron, step), delivered at its end.
    slice: Vec<(u32, u64)>,
    md: u64,
    deliver_before: u64,
    m: u64,
    /// Spikes emitted so far.
    pub spikes: u64,
    /// Synaptic events delivered so far.
    pub events: u64,
}

impl<'a> Engine<'a> {
    /// A fresh run of `net` with the input `currents`, its neuron pass on `simd`; spikes of
    /// steps ≥ `deliver_before` are not delivered.
    pub fn new(net: &'a LifNet, currents: CurrentInput<'a>, deliver_before: u64, simd: Simd) -> Self {
        let n = net.n;
        Engine {
            net,
            simd,
            consts: ConstArrays::new(&net.consts),
            st: StateArrays::new(&net.v_init),
            cur: vec![0.0; n],
            ring_ex: Ring::new(n, net.max_delay),
            ring_in: Ring::new(n, net.max_delay),
            tso: net.syn.clone(),
            currents,
            input_spikes: SpikeInput::none(),
            fired: Vec::with_capacity(n),
            slice: Vec::with_capacity(n * net.min_delay.max(1) as usize),
            md: net.min_delay.max(1),
            deliver_before,
            m: 0,
            spikes: 0,
            events: 0,
        }
    }

    /// The next step to simulate.
    pub fn now(&self) -> u64 {
        self.m
    }

    /// The current inputs, to feed changes between two [`Engine::advance`] calls.
    pub fn currents_mut(&mut self) -> &mut CurrentInput<'a> {
        &mut self.currents
    }

    /// With the input spikes `s` (the Poisson input; connections = the net's input connections).
    pub fn with_spikes(mut self, s: SpikeInput) -> Self {
        self.input_spikes = s;
        self
    }

    /// The input spikes, to queue more between two [`Engine::advance`] calls.
    pub fn spikes_mut(&mut self) -> &mut SpikeInput {
        &mut self.input_spikes
    }

    /// Membrane potentials V_m − E_L now.
    pub fn v(&self) -> &[f64] {
        &self.st.y
    }

    /// The synapse states now (CSR order).
    pub fn synapses(&self) -> &[Tsodyks] {
        &self.tso
    }

    /// Simulate steps `now() .. until`. The observer sees every spike (stamp) and, if it wants,
    /// the end of every step with V_m − E_L of every neuron (passed as both slices).
    pub fn advance<O: Observer>(&mut self, until: u64, obs: &mut O) {
        let net = self.net;
        let p = net.prop;
        for m in self.m..until {
            if m == self.input_spikes.next {
                let n_gen = self.input_spikes.pending.len();
                for g in 0..n_gen {
                    if self.input_spikes.take(g, m) {
                        for &k in self.input_spikes.conns_of(g) {
                            let c = &net.currents[k as usize];
                            let ring = if c.w > 0.0 { &mut self.ring_ex } else { &mut self.ring_in };
                            ring.add(m + c.delay as u64, c.target as usize, c.w);
                        }
                        self.events += self.input_spikes.conns_of(g).len() as u64;
                    }
                }
                self.input_spikes.refresh();
            }
            if m == self.currents.next() {
                self.currents.apply(m, &mut self.cur);
            }
            if pass::step_all(self.simd, &p, &self.consts, &mut self.st, &self.cur, self.ring_ex.row_mut(m), self.ring_in.row_mut(m)) {
                push_fired(&self.st.fired, net.n, &mut self.fired);
            }
            if !self.fired.is_empty() {
                let stamp = m + 1;
                let deliver = m < self.deliver_before;
                for &j in &self.fired {
                    obs.spike(j as usize, stamp);
                    if deliver {
                        self.slice.push((j, m));
                    }
                }
                self.spikes += self.fired.len() as u64;
                self.fired.clear();
            }
            if (m + 1) % self.md == 0 && !self.slice.is_empty() {
                for &(j, sm) in &self.slice {
                    let t = stamp_ms(sm + 1);
                    let range = net.out(j as usize);
                    self.events += range.len() as u64;
                    for syn in &mut self.tso[range] {
                        let w = syn.on_spike(t);
                        let ring = if w > 0.0 { &mut self.ring_ex } else { &mut self.ring_in };
                        ring.add(sm + syn.delay as u64, syn.target as usize, w);
                    }
                }
                self.slice.clear();
            }
            if O::WANTS_STEP {
                obs.step_end(m, &self.st.y, &self.st.y);
            }
        }
        self.m = self.m.max(until);
    }
}
