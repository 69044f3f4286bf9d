//! The one spiking engine: the dynamic state of a run of a [`Network`] of any neuron
//! [`Model`] and NEST's update cycle (docs/nest-semantics.md §1.10), which can be advanced in
//! pieces: [`Engine::advance`] runs steps `now .. until` and stops, keeping every buffer, so a
//! run cut into pieces performs exactly the operations of the uncut run (streaming, forks).
//! [`super::sim::simulate`] is one `advance`.
//!
//! Per step m:
//! 1. the step current generators' changes due in step m are applied (event-driven,
//!    [`CurrentInput`]: the current a neuron uses changes only in the steps s_j + D);
//! 2. every external train event emitted in step m (multiplicity n), trains in ascending index
//!    order, each into its connections in their order, adds w·n into slot m + d of the target's
//!    receptor `M::receptor(w)`: a device has no proxies, so NEST delivers its events at once,
//!    while it updates;
//! 3. every neuron takes the model's update with the spike slots m of its receptors and the
//!    current stored in step m − 1; the observer sees every spike (stamp m + 1);
//! 4. at the end of each `min_delay` slice (steps [s·md, (s+1)·md)), the neurons' spikes of the
//!    slice are delivered, as NEST's spike register delivers them: in step order, each step's
//!    neurons in index order, each through its static synapses (w into slot m + d) and then its
//!    tsodyks synapses in CSR order (§1.6 update at the stamp time, w·Δy into slot m + d), into
//!    receptor `M::receptor(w)`. Every delay is at least one slice, so no slot is read before
//!    it is complete; but a slot can receive device events of a slice before the neurons'
//!    spikes of the same slice, and with three or more terms that order changes the double
//!    (§3.2). Spikes of steps ≥ `deliver_before` (the last slice of a whole run) are not
//!    delivered: NEST never reaches their synapses, so only the final tsodyks state notices.
//!
//! All buffers are allocated in [`Engine::new`]; the loop allocates nothing once the spike
//! ring's event lists and the slice list have reached their working capacity (in a step without
//! an external event or a current change each of those costs one compare).
//!
//! The loop is compiled once per [`Simd`] level (scalar: the neuron pass one neuron at a time;
//! baseline; AVX2; AVX-512F) and the engine's level picks one. Only the vector width differs: no
//! FMA contraction, no reassociation, so every level gives the same bits.

use super::current_input::CurrentInput;
use super::event_queue::EventQueue;
use super::fired::push_fired;
use super::izhikevich::Izhikevich;
use super::model::{Arrays, Model};
use super::network::Network;
use super::poisson::Trains;
use super::ring::EventRing;
use super::sim::{Delivery, Observer, Outcome, Source, Stats};
use super::time::stamp_ms;
use super::tsodyks::{FactorMemo, Tsodyks};
use crate::error::{Error, Result};
use crate::simd::Simd;

/// A run in progress: the neuron arrays of the model and the rest of the run's state ([`Part`]).
/// Neuron arrays are padded to a multiple of `M::LANES` with idle neurons (no input, never
/// fire, never read).
#[derive(Debug, Clone)]
pub struct Engine<'a, M: Model = Izhikevich> {
    part: Part<'a, M>,
    pub(super) simd: Simd,
    arrays: M::Arrays,
    cur: Vec<f64>,
    /// Spike input of the present step, receptor after receptor (stride = padded neurons).
    s_in: Vec<f64>,
    spk: Vec<u8>,
    /// The next step to simulate.
    pub(super) m: u64,
}

/// Everything of a run but its neuron arrays: the events into the neurons (generator currents,
/// external trains, the spike rings) and out of them (spike scan, the slice's deliveries), with
/// the counts. The single loop ([`Engine`]) and the batch of many networks ([`super::batch`],
/// whose neuron arrays are concatenated) both drive it through [`Part::inputs`],
/// [`Part::outputs`] and [`Part::end_step`], the one place each part of the step is written.
#[derive(Debug, Clone)]
pub(super) struct Part<'a, M: Model> {
    pub(super) net: &'a Network<M>,
    fired: Vec<u32>,
    /// One ring per receptor.
    rings: Vec<EventRing>,
    tso: Vec<Tsodyks>,
    currents: CurrentInput<'a>,
    /// The next event of every external train, and the trains due in the present step.
    ext_queue: EventQueue,
    /// Whether train k has an event in `ext_queue` (false: it had none when last pulled).
    queued: Vec<bool>,
    due: Vec<u32>,
    mult: Vec<u32>,
    /// The neurons' spikes of the present slice, (neuron, step), delivered at its end.
    slice: Vec<(u32, u64)>,
    md: u64,
    /// The first step of the next slice.
    slice_end: u64,
    /// Spikes of steps ≥ this are not delivered (NEST's last slice).
    deliver_before: u64,
    st: Stats,
}

impl<'a, M: Model> Part<'a, M> {
    /// The state of a run of `net` before its first step, pulling the first event of every
    /// external train from `trains`.
    pub(super) fn new<T: Trains>(net: &'a Network<M>, currents: CurrentInput<'a>, trains: &mut T, deliver_before: u64) -> Self {
        let k = net.trains();
        let md = net.min_delay.max(1);
        let mut p = Part {
            net,
            fired: Vec::with_capacity(net.n),
            rings: (0..M::RECEPTORS).map(|_| EventRing::new(net.max_delay)).collect(),
            tso: net.tsodyks.clone(),
            currents,
            ext_queue: EventQueue::new(k),
            queued: vec![false; k],
            due: Vec::with_capacity(k),
            mult: vec![0u32; k],
            slice: Vec::with_capacity(net.n * md.min(64) as usize),
            md,
            slice_end: md,
            deliver_before,
            st: Stats::default(),
        };
        p.pull(trains, 0).expect("no event lies before step 0");
        p
    }

    /// Pull the next event of every train that has none queued (trains that had ended, or a
    /// streamed source that has been fed since); an event before step `now` is an error.
    fn pull<T: Trains>(&mut self, trains: &mut T, now: u64) -> Result<()> {
        for k in 0..self.queued.len() {
            if !self.queued[k] {
                if let Some((s, n)) = trains.next_event(k) {
                    if s < now {
                        return Err(Error::param("external train", s, &format!("events at or after the engine's step {now}")));
                    }
                    self.mult[k] = n;
                    self.ext_queue.push(s, k as u32);
                    self.queued[k] = true;
                }
            }
        }
        Ok(())
    }

    /// Counts after `m` steps.
    pub(super) fn stats(&self, m: u64) -> Stats {
        Stats {
            steps: m,
            current_events: self.net.currents.len() as u64 * m,
            neuron_updates: self.net.n as u64 * m,
            ..self.st
        }
    }

    /// Counts and the final tsodyks states after `m` steps.
    pub(super) fn finish(self, m: u64) -> Outcome {
        Outcome { stats: self.stats(m), tsodyks: self.tso }
    }

    /// Steps 1–2 of step `m` and the spike input of the neuron update: generator currents into
    /// `cur`, external train events into the spike rings, each ring's slot m into `s_in`
    /// (receptor r of neuron i at `s_in[r·stride + i]`, this network's neurons).
    #[inline(always)]
    pub(super) fn inputs<T: Trains, O: Observer>(&mut self, m: u64, trains: &mut T, cur: &mut [f64], s_in: &mut [f64], stride: usize, obs: &mut O) -> Result<()> {
        let Part { net, rings, currents, ext_queue, queued, due, mult, st, .. } = self;
        let net: &Network<M> = net;
        if m == currents.next() {
            currents.apply(m, cur);
        }
        if m == ext_queue.next() {
            ext_queue.take(m, due);
            for &k in due.iter() {
                let k = k as usize;
                let n = mult[k] as f64;
                let conns = net.train_conns(k);
                for x in conns {
                    let (w, r) = (x.w * n, M::receptor(x.w));
                    rings[r].add(m + x.delay as u64, x.target as usize, w);
                    if O::WANTS_DELIVERIES {
                        obs.delivery(&Delivery { source: Source::Train(k as u32), target: x.target, receptor: r, w, m, delay: x.delay });
                    }
                }
                st.spike_events += conns.len() as u64;
                match trains.next_event(k) {
                    Some((s2, _)) if s2 <= m => return Err(Error::param("external train", s2, "strictly increasing emission steps")),
                    Some((s2, m2)) => {
                        mult[k] = m2;
                        ext_queue.push(s2, k as u32);
                    }
                    None => queued[k] = false,
                }
            }
        }
        for (r, ring) in rings.iter().enumerate() {
            ring.add_slot_into(m, &mut s_in[r * stride..]);
        }
        Ok(())
    }

    /// After the neuron update of step `m`: zero the spike input [`Part::inputs`] wrote (only
    /// the entries with an event) and empty the rings' slots m.
    #[inline(always)]
    pub(super) fn clear_inputs(&mut self, m: u64, s_in: &mut [f64], stride: usize) {
        for (r, ring) in self.rings.iter_mut().enumerate() {
            ring.clear_slot(m, &mut s_in[r * stride..]);
        }
    }

    /// After the neuron update of step `m`: the scan of the (rare) spike flags `spk` (this
    /// network's, padding included, [`push_fired`]); the observer sees each spike and the
    /// delivered ones join the slice.
    #[inline(always)]
    pub(super) fn outputs<O: Observer>(&mut self, m: u64, spk: &[u8], obs: &mut O) {
        let Part { net, fired, slice, deliver_before, st, .. } = self;
        push_fired(spk, net.n, fired);
        if fired.is_empty() {
            return;
        }
        let stamp = m + 1;
        let deliver = m < *deliver_before;
        for &j in fired.iter() {
            obs.spike(j as usize, stamp);
            if deliver {
                slice.push((j, m));
            }
        }
        st.spikes += fired.len() as u64;
        fired.clear();
    }

    /// End of step `m`: at the end of a slice, step 4, its deliveries.
    #[inline(always)]
    pub(super) fn end_step<O: Observer>(&mut self, m: u64, obs: &mut O) {
        if m + 1 == self.slice_end {
            self.slice_end += self.md;
            if !self.slice.is_empty() {
                self.deliver_slice(obs);
            }
        }
    }

    /// Step 4 (see the module documentation).
    #[inline(never)]
    fn deliver_slice<O: Observer>(&mut self, obs: &mut O) {
        let Part { net, rings, tso, slice, st, .. } = self;
        let net: &Network<M> = net;
        for &(j, m) in slice.iter() {
            let j = j as usize;
            let t = stamp_ms(m + 1);
            for s in net.static_out(j) {
                let r = M::receptor(s.w);
                rings[r].add(m + s.delay as u64, s.target as usize, s.w);
                if O::WANTS_DELIVERIES {
                    obs.delivery(&Delivery { source: Source::Neuron(j as u32), target: s.target, receptor: r, w: s.w, m, delay: s.delay });
                }
            }
            let r = net.tsodyks_range(j);
            st.spike_events += (net.static_out(j).len() + r.len()) as u64;
            let mut memo = FactorMemo::default();
            for syn in &mut tso[r] {
                let f = memo.get(syn, t - syn.t_last);
                let w = syn.on_spike_with(t, &f);
                let r = M::receptor(w);
                rings[r].add(m + syn.delay as u64, syn.target as usize, w);
                if O::WANTS_DELIVERIES {
                    obs.delivery(&Delivery { source: Source::Neuron(j as u32), target: syn.target, receptor: r, w, m, delay: syn.delay });
                }
            }
        }
        slice.clear();
    }
}

impl<'a, M: Model> Engine<'a, M> {
    /// A run of `net` from its initial state with the current inputs `currents`, pulling the
    /// first event of every external train from `trains`. Spikes of steps ≥ `deliver_before` are
    /// not delivered (`u64::MAX`: all are).
    pub fn new<T: Trains>(net: &'a Network<M>, currents: CurrentInput<'a>, trains: &mut T, simd: Simd, deliver_before: u64) -> Self {
        let n_pad = net.padded_len();
        Engine {
            part: Part::new(net, currents, trains, deliver_before),
            simd,
            arrays: net.model.padded(&net.init, n_pad),
            cur: vec![0.0; n_pad],
            s_in: vec![0.0; M::RECEPTORS * n_pad],
            spk: vec![0u8; n_pad],
            m: 0,
        }
    }

    /// The next step to simulate (= steps simulated so far).
    pub fn now(&self) -> u64 {
        self.m
    }

    /// The current inputs, to feed changes between two [`Engine::advance`] calls.
    pub fn currents_mut(&mut self) -> &mut CurrentInput<'a> {
        &mut self.part.currents
    }

    /// After a streamed train source was fed between two [`Engine::advance`] calls: pull the
    /// next event of every train that had none (its events must not lie before [`Engine::now`]).
    pub fn refill<T: Trains>(&mut self, trains: &mut T) -> Result<()> {
        self.part.pull(trains, self.m)
    }

    /// The neuron arrays now (padding included).
    pub fn arrays(&self) -> &M::Arrays {
        &self.arrays
    }

    /// The tsodyks synapse states now (CSR order).
    pub fn synapses(&self) -> &[Tsodyks] {
        &self.part.tso
    }

    /// Counts so far.
    pub fn stats(&self) -> Stats {
        self.part.stats(self.m)
    }

    /// Counts and the final tsodyks states.
    pub fn finish(self) -> Outcome {
        self.part.finish(self.m)
    }

    /// Simulate steps `now() .. until` (nothing if `until ≤ now()`).
    pub fn advance<T: Trains, O: Observer>(&mut self, until: u64, trains: &mut T, obs: &mut O) -> Result<()> {
        advance_on(self.simd, self, until, trains, obs)
    }
}

crate::simd::multiversion! {
    /// [`advance_body`] compiled for the level `simd`.
    fn advance_on<M: Model, T: Trains, O: Observer>(e: &mut Engine<M>, until: u64, trains: &mut T, obs: &mut O) -> Result<()> {
        scalar => advance_body::<M, T, O, true>(e, until, trains, obs),
        vector => advance_body::<M, T, O, false>(e, until, trains, obs),
    }
}

/// The step loop; `SCALAR` runs the neuron pass one neuron at a time.
#[inline(always)]
fn advance_body<M: Model, T: Trains, O: Observer, const SCALAR: bool>(e: &mut Engine<M>, until: u64, trains: &mut T, obs: &mut O) -> Result<()> {
    for m in e.m..until {
        step_body::<M, T, O, SCALAR>(e, m, trains, obs)?;
    }
    e.m = until.max(e.m);
    Ok(())
}

/// Step `m` of one run. On an error `e.m` is set to `m`.
#[inline(always)]
fn step_body<M: Model, T: Trains, O: Observer, const SCALAR: bool>(e: &mut Engine<M>, m: u64, trains: &mut T, obs: &mut O) -> Result<()> {
    let Engine { part, arrays, cur, s_in, spk, m: now, .. } = e;
    let stride = spk.len();
    if let Err(err) = part.inputs(m, trains, cur, s_in, stride, obs) {
        *now = m;
        return Err(err);
    }
    let any = part.net.model.update::<SCALAR>(arrays, 0, stride, cur, s_in, stride, spk);
    part.clear_inputs(m, s_in, stride);
    if any {
        part.outputs(m, spk, obs);
    }
    part.end_step(m, obs);
    if O::WANTS_STEP {
        let n = part.net.n;
        let (v, u) = arrays.observed();
        obs.step_end(m, &v[..n], &u[..n]);
    }
    Ok(())
}
