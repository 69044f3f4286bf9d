//! The step loop (docs/nest-semantics.md §1.10) and the [`Observer`] hook.
//!
//! Per step m:
//! 1. every step current generator emits amp(m); connection (w, D) adds w·amp(m) into current
//!    slot m + D of its target (§1.3). The amplitudes are piecewise constant, so this is done
//!    event-driven by [`CurrentInput`]: the current a neuron uses changes only in the steps
//!    s_j + D, and is recomputed there exactly as the slot would have summed it;
//! 2. every external train event emitted in step m (multiplicity n) adds w·n into spike slot
//!    m + d of its target (§1.5);
//! 3. every neuron applies the §1.2 update with spike slot m and the current stored in step m−1;
//! 4. each neuron that fired (stamp m+1), in index order, delivers through its static synapses
//!    (w into slot m + d) and its tsodyks synapses (§1.6 update at t = stamp time, w·Δy into slot
//!    m + d). Spikes of the last slice (the last `min_delay` steps) are not delivered: NEST
//!    delivers at slice boundaries, so those never reach their synapses (§1.1); their deliveries
//!    would land after the end anyway, so only the final tsodyks state notices.
//!
//! All buffers are allocated before the loop; the loop itself allocates nothing (the external
//! event queue is a binary heap with one entry per train, pre-sized; in a step without an
//! external event or a current change each costs one compare). Observers are a generic
//! parameter, so `()` (no recording) compiles to nothing.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::izhikevich;
use super::network::Network;
use super::poisson::Trains;
use super::ring::EventRing;
use super::current_input::CurrentInput;
use super::step_current::StepCurrent;
use super::time::{stamp_ms, H};
use super::tsodyks::{Factors, Tsodyks};
use crate::error::{Error, Result};

/// Receives what happens during a run. Every method has an empty default.
pub trait Observer {
    /// Whether [`Observer::step_end`] must be called (checked at compile time).
    const WANTS_STEP: bool = false;
    /// Neuron `neuron` fired with stamp `stamp` (emitted in step stamp − 1).
    #[inline(always)]
    fn spike(&mut self, _neuron: usize, _stamp: u64) {}
    /// End of step m: V_m and U_m of every neuron after the update of step m (time (m+1)·h).
    #[inline(always)]
    fn step_end(&mut self, _m: u64, _v: &[f64], _u: &[f64]) {}
}

impl Observer for () {}

impl<A: Observer, B: Observer> Observer for (A, B) {
    const WANTS_STEP: bool = A::WANTS_STEP || B::WANTS_STEP;
    #[inline(always)]
    fn spike(&mut self, n: usize, s: u64) {
        self.0.spike(n, s);
        self.1.spike(n, s);
    }
    #[inline(always)]
    fn step_end(&mut self, m: u64, v: &[f64], u: &[f64]) {
        if A::WANTS_STEP {
            self.0.step_end(m, v, u);
        }
        if B::WANTS_STEP {
            self.1.step_end(m, v, u);
        }
    }
}

impl<O: Observer> Observer for &mut O {
    const WANTS_STEP: bool = O::WANTS_STEP;
    #[inline(always)]
    fn spike(&mut self, n: usize, s: u64) {
        (**self).spike(n, s)
    }
    #[inline(always)]
    fn step_end(&mut self, m: u64, v: &[f64], u: &[f64]) {
        (**self).step_end(m, v, u)
    }
}

/// Records every spike stamp per neuron (allocates as spikes come; use only when recording).
#[derive(Debug, Clone, Default)]
pub struct SpikeRecorder {
    /// Stamps per neuron.
    pub stamps: Vec<Vec<u64>>,
}

impl SpikeRecorder {
    /// For `n` neurons.
    pub fn new(n: usize) -> Self {
        SpikeRecorder { stamps: vec![Vec::new(); n] }
    }
}

impl Observer for SpikeRecorder {
    fn spike(&mut self, neuron: usize, stamp: u64) {
        self.stamps[neuron].push(stamp);
    }
}

/// Counts of one run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Steps simulated.
    pub steps: u64,
    /// Spikes emitted by neurons.
    pub spikes: u64,
    /// Spike events delivered into ring buffers (recurrent, input and external).
    pub spike_events: u64,
    /// Current events NEST sends (generator → neuron, one per connection and step). This engine
    /// does not send them (see [`CurrentInput`]); the count is for comparison only.
    pub current_events: u64,
    /// Neuron updates (neurons × steps).
    pub neuron_updates: u64,
}

/// What a run leaves behind.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Counts.
    pub stats: Stats,
    /// Tsodyks synapse states at the end, in CSR order (see
    /// [`Network::tsodyks_in_insertion_order`]).
    pub tsodyks: Vec<Tsodyks>,
}

/// Simulate `n_steps` steps from the initial state. `gens` has one entry per generator.
///
/// The step loop is compiled three times on x86-64 (baseline SSE2, AVX2, AVX-512F) and the
/// widest the CPU supports is picked once per run, so the neuron pass is vectorised at the
/// CPU's width with its constants hoisted out of the loop. Only the vector width differs: no
/// FMA contraction, no reassociation, so every path gives the same bits.
pub fn simulate<T: Trains, O: Observer>(
    net: &Network,
    n_steps: u64,
    gens: &[StepCurrent],
    trains: &mut T,
    obs: &mut O,
) -> Result<Outcome> {
    if gens.len() != net.n_gens {
        return Err(Error::param("generators", gens.len(), &format!("{} step current generators", net.n_gens)));
    }
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F (checked just above).
            return unsafe { simulate_avx512(net, n_steps, gens, trains, obs) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above).
            return unsafe { simulate_avx2(net, n_steps, gens, trains, obs) };
        }
    }
    simulate_body(net, n_steps, gens, trains, obs)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn simulate_avx512<T: Trains, O: Observer>(net: &Network, n_steps: u64, gens: &[StepCurrent], trains: &mut T, obs: &mut O) -> Result<Outcome> {
    simulate_body(net, n_steps, gens, trains, obs)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn simulate_avx2<T: Trains, O: Observer>(net: &Network, n_steps: u64, gens: &[StepCurrent], trains: &mut T, obs: &mut O) -> Result<Outcome> {
    simulate_body(net, n_steps, gens, trains, obs)
}

/// The step loop (see the module doc). Neuron arrays are padded to a multiple of
/// [`izhikevich::LANES`] with idle neurons (no input, never read, never delivered).
#[inline(always)]
fn simulate_body<T: Trains, O: Observer>(net: &Network, n_steps: u64, gens: &[StepCurrent], trains: &mut T, obs: &mut O) -> Result<Outcome> {
    let n = net.n;
    let n_pad = n.next_multiple_of(izhikevich::LANES);
    let p = net.izh;
    let mut v = vec![p.v_init; n_pad];
    let mut u = vec![net.u_init.value(); n_pad];
    let mut cur = vec![0.0f64; n_pad];
    let mut spike_ring = EventRing::new(net.max_delay);
    let mut s_in = vec![0.0f64; n_pad];
    let mut tso = net.tsodyks.clone();
    let mut currents = CurrentInput::new(&net.currents, gens);
    let mut fired: Vec<u32> = Vec::with_capacity(n);
    let mut spk = vec![0u8; n_pad];
    let mut heap: BinaryHeap<Reverse<(u64, u32)>> = BinaryHeap::with_capacity(net.ext.len() + 1);
    let mut mult = vec![0u32; net.ext.len()];
    for k in 0..net.ext.len() {
        if let Some((s, m)) = trains.next_event(k) {
            mult[k] = m;
            heap.push(Reverse((s, k as u32)));
        }
    }
    let mut next_ext = heap.peek().map_or(u64::MAX, |r| r.0 .0);
    let last_slice = ((n_steps.max(1) - 1) / net.min_delay) * net.min_delay;
    let mut st = Stats { steps: n_steps, ..Stats::default() };

    for m in 0..n_steps {
        // 1. step current generators (§1.3), event-driven: I changes only at amplitude changes
        if m == currents.next {
            currents.apply(m, &mut cur);
        }
        // 2. external trains (§1.5)
        if m == next_ext {
            while let Some(&Reverse((s, k))) = heap.peek() {
                if s != m {
                    break;
                }
                heap.pop();
                let k = k as usize;
                let e = net.ext[k];
                spike_ring.add(m + e.delay as u64, e.target as usize, e.w * mult[k] as f64);
                st.spike_events += 1;
                if let Some((s2, m2)) = trains.next_event(k) {
                    if s2 <= m {
                        return Err(Error::param("external train", s2, "strictly increasing emission steps"));
                    }
                    mult[k] = m2;
                    heap.push(Reverse((s2, k as u32)));
                }
            }
            next_ext = heap.peek().map_or(u64::MAX, |r| r.0 .0);
        }
        // 3. neurons (§1.2), then a scan of the (rare) spike flags: 8 flag bytes as one word,
        // its set bytes found with trailing_zeros (ascending, so padding comes last)
        spike_ring.drain_into(m, &mut s_in);
        if izhikevich::step_all(&p, H, &mut v, &mut u, &cur, &mut s_in, &mut spk) {
            let (blocks, _) = spk.as_chunks::<8>();
            'scan: for (b, flags) in blocks.iter().enumerate() {
                let mut word = u64::from_le_bytes(*flags);
                while word != 0 {
                    let i = 8 * b + (word.trailing_zeros() / 8) as usize;
                    if i >= n {
                        break 'scan;
                    }
                    fired.push(i as u32);
                    word &= word - 1;
                }
            }
        }
        // 4. deliveries (§1.4, §1.6)
        if !fired.is_empty() {
            let stamp = m + 1;
            let deliver = m < last_slice;
            let t = stamp_ms(stamp);
            for &j in &fired {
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
        if O::WANTS_STEP {
            obs.step_end(m, &v[..n], &u[..n]);
        }
    }
    st.current_events = net.currents.len() as u64 * n_steps;
    st.neuron_updates = n as u64 * n_steps;
    Ok(Outcome { stats: st, tsodyks: tso })
}
