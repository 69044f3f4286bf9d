//! The dynamic state of one run and its step loop ([`super::sim`] describes the steps), which can
//! be advanced in pieces: [`Engine::advance`] runs steps `now .. until` and stops, keeping every
//! buffer, so a run cut into pieces performs exactly the operations of the uncut run. This is
//! what the streaming LSM uses (a few hundred steps per input sample, with the currents of the
//! sample fed in between, [`CurrentInput::feed`]); [`super::sim::simulate`] is one `advance`.
//!
//! All buffers are allocated in [`Engine::new`]; the loop allocates nothing (the external event
//! queue, [`EventQueue`], has one entry per train; the spike ring's event lists keep their
//! capacity, so after the first slot cycles they stop growing).
//!
//! The loop is compiled once per [`Simd`] level (scalar: the neuron pass one neuron at a time;
//! baseline; AVX2; AVX-512F) and the engine's level picks one. Only the vector width differs: no
//! FMA contraction, no reassociation, so every level gives the same bits.

use super::current_input::CurrentInput;
use super::event_queue::EventQueue;
use super::fired::push_fired;
use super::izhikevich;
use super::network::Network;
use super::poisson::Trains;
use super::ring::EventRing;
use super::sim::{Observer, Outcome, Stats};
use super::time::{stamp_ms, H};
use super::tsodyks::{Factors, Tsodyks};
use crate::error::{Error, Result};
use crate::simd::Simd;

/// A run in progress: the neuron arrays ([`izhikevich`]) and the rest of the run's state
/// ([`Part`]). Neuron arrays are padded to a multiple of [`izhikevich::LANES`] with idle
/// neurons (no input, never read, never delivered).
#[derive(Debug, Clone)]
pub struct Engine<'a> {
    part: Part<'a>,
    pub(super) simd: Simd,
    v: Vec<f64>,
    u: Vec<f64>,
    cur: Vec<f64>,
    s_in: Vec<f64>,
    spk: Vec<u8>,
    /// The next step to simulate.
    pub(super) m: u64,
}

/// Everything of a run but its neuron arrays: the events into the neurons (generator currents,
/// external trains, the spike ring) and out of them (spike scan, static and tsodyks
/// deliveries), with the counts. The single loop ([`Engine`]) and the batch of many networks
/// ([`super::batch`], whose neuron arrays are interleaved) both drive it through
/// [`Part::inputs`] and [`Part::outputs`], the one place each half of the step is written.
#[derive(Debug, Clone)]
pub(super) struct Part<'a> {
    pub(super) net: &'a Network,
    fired: Vec<u32>,
    spike_ring: EventRing,
    tso: Vec<Tsodyks>,
    currents: CurrentInput<'a>,
    /// The next event of every external train, and the trains due in the present step.
    ext_queue: EventQueue,
    due: Vec<u32>,
    mult: Vec<u32>,
    /// Spikes of steps ≥ this are not delivered (NEST's last slice, see [`super::sim`]).
    deliver_before: u64,
    st: Stats,
}

impl<'a> Part<'a> {
    /// The state of a run of `net` before its first step, pulling the first event of every
    /// external train from `trains`.
    pub(super) fn new<T: Trains>(net: &'a Network, currents: CurrentInput<'a>, trains: &mut T, deliver_before: u64) -> Self {
        let mut ext_queue = EventQueue::new(net.ext.len());
        let mut mult = vec![0u32; net.ext.len()];
        for (k, m) in mult.iter_mut().enumerate() {
            if let Some((s, n)) = trains.next_event(k) {
                *m = n;
                ext_queue.push(s, k as u32);
            }
        }
        Part {
            net,
            fired: Vec::with_capacity(net.n),
            spike_ring: EventRing::new(net.max_delay),
            tso: net.tsodyks.clone(),
            currents,
            ext_queue,
            due: Vec::with_capacity(net.ext.len()),
            mult,
            deliver_before,
            st: Stats::default(),
        }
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
    /// `cur`, external train events into the spike ring, the ring's slot m into `s_in` (the
    /// network's neurons, padding included).
    #[inline(always)]
    pub(super) fn inputs<T: Trains>(&mut self, m: u64, trains: &mut T, cur: &mut [f64], s_in: &mut [f64]) -> Result<()> {
        let Part { net, spike_ring, currents, ext_queue, due, mult, st, .. } = self;
        let net: &Network = net;
        // 1. step current generators (§1.3), event-driven: I changes only at amplitude changes
        if m == currents.next() {
            currents.apply(m, cur);
        }
        // 2. external trains (§1.5), in ascending train order
        if m == ext_queue.next() {
            ext_queue.take(m, due);
            for &k in due.iter() {
                let k = k as usize;
                let x = net.ext[k];
                spike_ring.add(m + x.delay as u64, x.target as usize, x.w * mult[k] as f64);
                st.spike_events += 1;
                if let Some((s2, m2)) = trains.next_event(k) {
                    if s2 <= m {
                        return Err(Error::param("external train", s2, "strictly increasing emission steps"));
                    }
                    mult[k] = m2;
                    ext_queue.push(s2, k as u32);
                }
            }
        }
        spike_ring.drain_into(m, s_in);
        Ok(())
    }

    /// After the neuron update of step `m`: the scan of the (rare) spike flags `spk` (this
    /// network's, padding included, [`push_fired`]), then step 4, the deliveries.
    #[inline(always)]
    pub(super) fn outputs<O: Observer>(&mut self, m: u64, spk: &[u8], obs: &mut O) {
        let Part { net, fired, spike_ring, tso, deliver_before, st, .. } = self;
        let net: &Network = net;
        let n = net.n;
        push_fired(spk, n, fired);
        // 4. deliveries (§1.4, §1.6)
        if !fired.is_empty() {
            let stamp = m + 1;
            let deliver = m < *deliver_before;
            let t = stamp_ms(stamp);
            for &j in fired.iter() {
                let j = j as usize;
                obs.spike(j, stamp);
                if !deliver {
                    continue;
                }
                for s in net.static_out(j) {
                    spike_ring.add(m + s.delay as u64, s.target as usize, s.w);
                }
                let r = net.tsodyks_range(j);
                st.spike_events += (net.static_out(j).len() + r.len()) as u64;
                // Consecutive synapses with the same Δ (bits) and time constants share the
                // factors (identical inputs of the same pure functions: same bits).
                let mut memo: Option<(u64, Tsodyks, Factors)> = None;
                for syn in &mut tso[r] {
                    let h = t - syn.t_last;
                    let f = match memo {
                        Some((hb, ref proto, f)) if hb == h.to_bits() && proto.same_taus(syn) => f,
                        _ => {
                            let f = syn.factors(h);
                            memo = Some((h.to_bits(), *syn, f));
                            f
                        }
                    };
                    let w = syn.on_spike_with(t, &f);
                    spike_ring.add(m + syn.delay as u64, syn.target as usize, w);
                }
            }
            st.spikes += fired.len() as u64;
            fired.clear();
        }
    }
}

impl<'a> Engine<'a> {
    /// A run of `net` from its initial state with the current inputs `currents`, pulling the
    /// first event of every external train from `trains`. Spikes of steps ≥ `deliver_before` are
    /// not delivered (`u64::MAX`: all are).
    pub fn new<T: Trains>(net: &'a Network, currents: CurrentInput<'a>, trains: &mut T, simd: Simd, deliver_before: u64) -> Self {
        let n_pad = net.n.next_multiple_of(izhikevich::LANES);
        Engine {
            part: Part::new(net, currents, trains, deliver_before),
            simd,
            v: vec![net.izh.v_init; n_pad],
            u: vec![net.u_init.value(); n_pad],
            cur: vec![0.0; n_pad],
            s_in: vec![0.0; n_pad],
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
    fn advance_on<T: Trains, O: Observer>(e: &mut Engine, until: u64, trains: &mut T, obs: &mut O) -> Result<()> {
        scalar => advance_body::<T, O, true>(e, until, trains, obs),
        vector => advance_body::<T, O, false>(e, until, trains, obs),
    }
}

/// The step loop (see [`super::sim`]); `SCALAR` runs the neuron pass one neuron at a time.
#[inline(always)]
fn advance_body<T: Trains, O: Observer, const SCALAR: bool>(e: &mut Engine, until: u64, trains: &mut T, obs: &mut O) -> Result<()> {
    for m in e.m..until {
        step_body::<T, O, SCALAR>(e, m, trains, obs)?;
    }
    e.m = until.max(e.m);
    Ok(())
}

/// Step `m` of one run (steps 1–4 of [`super::sim`]). On an error `e.m` is set to `m`.
#[inline(always)]
fn step_body<T: Trains, O: Observer, const SCALAR: bool>(e: &mut Engine, m: u64, trains: &mut T, obs: &mut O) -> Result<()> {
    let Engine { part, v, u, cur, s_in, spk, m: now, .. } = e;
    if let Err(err) = part.inputs(m, trains, cur, s_in) {
        *now = m;
        return Err(err);
    }
    let p = part.net.izh;
    // 3. neurons (§1.2)
    let any = if SCALAR {
        izhikevich::step_all_scalar(&p, H, v, u, cur, s_in, spk)
    } else {
        izhikevich::step_all(&p, H, v, u, cur, s_in, spk)
    };
    if any {
        part.outputs(m, spk, obs);
    }
    if O::WANTS_STEP {
        let n = part.net.n;
        obs.step_end(m, &v[..n], &u[..n]);
    }
    Ok(())
}
