//! The Poisson spike-train input of the liquid (`input = "poisson"`, docs/models.md §6.2): one
//! train per input channel, as NEST's `spike_generator` with grid times, into static synapses.
//!
//! *Rate.* During sample k channel c fires at r_kc = rate_min + (rate_max − rate_min) ·
//! clamp(X[k, c]/50 pA, 0, 1) Hz ([`super::LifParams::rate_hz`]).
//!
//! *Times.* On the 0.1 ms grid: in every emission step m of sample k's span
//! [o_k + δ_r, o_{k+1} + δ_r) (δ_r = `readout_delay_ms` in steps, so the span starts at the
//! readout of sample k − 1) channel c emits one spike (stamp m + 1) with probability
//! p = r_kc·h·10⁻³ ≤ 1, independently per step (a Bernoulli process, the grid form of a Poisson
//! process of rate r_kc). The steps are drawn as geometric gaps, G = ⌊ln U / ln(1 − p)⌋ failures
//! before a success, U ~ U(0, 1], from `seed::rng(seed, Noise)`, sample by sample and channel by
//! channel; the process is memoryless, so restarting it at each span boundary is exact. A
//! streaming estimator draws sample k's spans when sample k arrives, before the engine passes
//! its first step, so batch and stream see the same trains.
//!
//! *Delivery* (docs/nest-semantics.md §3.2): a device's spike goes to its targets while the
//! device updates, i.e. before the liquid's own spikes of the same `min_delay` slice (which NEST
//! delivers at the slice's end); the engine ([`crate::snn::engine`]) adds spike m of generator
//! c, in generator order, into slot m + d of each connection's target at the start of step m,
//! w > 0 excitatory.

use std::collections::VecDeque;

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::params::LifParams;
use crate::snn::poisson::Trains;
use crate::snn::time::H;

/// Pending input spikes per generator: the engine's trains ([`Trains`], train k = channel k,
/// through the network's connections of that channel), queued ahead by the batch run or fed
/// sample by sample by the stream (then [`crate::snn::engine::Engine::refill`]).
#[derive(Debug, Clone, Default)]
pub struct SpikeInput {
    /// Emission steps m (stamp m + 1) still to deliver, per generator, ascending.
    pub pending: Vec<VecDeque<u64>>,
}

impl SpikeInput {
    /// For `n_gen` generators (`reserve` steps per generator).
    pub fn new(n_gen: usize, reserve: usize) -> Self {
        SpikeInput { pending: (0..n_gen).map(|_| VecDeque::with_capacity(reserve)).collect() }
    }

    /// No input spikes.
    pub fn none() -> Self {
        SpikeInput::default()
    }

    /// Queue a spike of generator `gen` emitted in step `m` (steps per generator ascending).
    pub fn push(&mut self, gen: usize, m: u64) {
        self.pending[gen].push_back(m);
    }

    /// Spikes still pending.
    pub fn len(&self) -> usize {
        self.pending.iter().map(VecDeque::len).sum()
    }

    /// Whether no spike is pending.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl Trains for SpikeInput {
    #[inline]
    fn next_event(&mut self, k: usize) -> Option<(u64, u32)> {
        self.pending.get_mut(k)?.pop_front().map(|m| (m, 1))
    }
}

/// Emission steps of one Bernoulli process of per-step probability `p` over [from, to), in
/// increasing order, passed to `emit`.
pub fn bernoulli_steps(rng: &mut ChaCha8Rng, p: f64, from: u64, to: u64, mut emit: impl FnMut(u64)) {
    if !(p > 0.0) || to <= from {
        return;
    }
    if p >= 1.0 {
        (from..to).for_each(emit);
        return;
    }
    let l = (-p).ln_1p();
    let mut pos = from;
    loop {
        let u = 1.0 - rng.random::<f64>(); // (0, 1]
        let g = (u.ln() / l).floor();
        if g >= (to - pos) as f64 {
            return;
        }
        pos += g as u64;
        emit(pos);
        pos += 1;
        if pos >= to {
            return;
        }
    }
}

/// Draw sample k's spikes (channel values `row`, encoded pA) over the emission steps
/// [from, to) into `out`, channel by channel.
pub fn draw_sample(p: &LifParams, rng: &mut ChaCha8Rng, row: &[f64], from: u64, to: u64, out: &mut SpikeInput) {
    for (c, &x) in row.iter().enumerate() {
        let prob = p.rate_hz(x) * H * 1e-3;
        bernoulli_steps(rng, prob, from, to, |m| out.push(c, m));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seed::{self, Purpose};

    /// Counts over a span are Binomial(n, p): mean n·p, variance n·p·(1 − p); the gaps between
    /// spikes are geometric (P(gap = 1) = p).
    #[test]
    fn bernoulli_steps_have_binomial_counts_and_geometric_gaps() {
        let mut r = seed::rng(3, Purpose::Noise);
        for p in [0.002, 0.02, 0.3] {
            let (n, reps) = (500u64, 4000);
            let (mut s1, mut s2, mut ones, mut gaps) = (0.0, 0.0, 0u64, 0u64);
            for k in 0..reps {
                let mut v = vec![];
                bernoulli_steps(&mut r, p, k * n, (k + 1) * n, |m| v.push(m));
                assert!(v.windows(2).all(|w| w[0] < w[1]) && v.iter().all(|&m| m >= k * n && m < (k + 1) * n));
                let c = v.len() as f64;
                s1 += c;
                s2 += c * c;
                for w in v.windows(2) {
                    gaps += 1;
                    ones += (w[1] - w[0] == 1) as u64;
                }
            }
            let mean = s1 / reps as f64;
            let var = s2 / reps as f64 - mean * mean;
            let (m0, v0) = (n as f64 * p, n as f64 * p * (1.0 - p));
            // 5 standard errors of the mean; variance within 10 %
            assert!((mean - m0).abs() < 5.0 * (v0 / reps as f64).sqrt(), "p {p}: mean {mean} vs {m0}");
            assert!((var / v0 - 1.0).abs() < 0.1, "p {p}: var {var} vs {v0}");
            let f1 = ones as f64 / gaps as f64;
            assert!((f1 - p).abs() < 5.0 * (p * (1.0 - p) / gaps as f64).sqrt() + 1e-3, "p {p}: P(gap 1) {f1}");
        }
        let mut all = vec![];
        bernoulli_steps(&mut r, 1.0, 5, 9, |m| all.push(m));
        assert_eq!(all, vec![5, 6, 7, 8]);
        bernoulli_steps(&mut r, 0.0, 5, 9, |_| panic!("rate 0 fires"));
    }

    #[test]
    fn rate_follows_the_encoded_value_and_is_clamped() {
        let p = LifParams { rate_min_hz: 10.0, rate_max_hz: 110.0, ..LifParams::default() };
        assert_eq!(p.rate_hz(0.0), 10.0);
        assert_eq!(p.rate_hz(25.0), 60.0);
        assert_eq!(p.rate_hz(50.0), 110.0);
        assert_eq!(p.rate_hz(-3.0), 10.0);
        assert_eq!(p.rate_hz(80.0), 110.0);
    }
}
