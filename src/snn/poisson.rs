//! External spike trains into the network (docs/nest-semantics.md §1.5), through the [`Trains`] trait the
//! step loop pulls from: each external connection k (one target, weight, delay) has its own
//! train of (emission step, multiplicity) events.
//!
//! [`Poisson`] is `poisson_generator`: in every active step m (m ≥ 1 with start = 0, since the
//! device is inactive in step 0), **independently for every target**, a count
//! n ~ Poisson(rate·h·10⁻³); if n > 0 one event of multiplicity n is emitted (stamp m+1). For
//! speed it does not draw a count every step: it draws exponential inter-arrival times
//! E ~ Exp(1)/(rate·h·10⁻³) (in steps) of a continuous-time Poisson process started at the
//! beginning of step 1, and bins the arrivals into steps (arrival time t ↦ step ⌊t⌋). The counts
//! of disjoint unit intervals of a Poisson process of intensity λ are independent Poisson(λ)
//! variables, so this is **exactly** the distribution of NEST's per-step draws (not the same
//! random numbers: NEST's VP-specific streams cannot be reproduced; use replay for exact runs).
//!
//! [`Replayed`] feeds recorded events (the fixture's `noise_spikes.csv`).

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Exp1};

/// A source of external spike trains, one per external connection k.
pub trait Trains {
    /// The next event of train k: (emission step, multiplicity), or None when it has ended.
    fn next_event(&mut self, k: usize) -> Option<(u64, u32)>;
}

/// Independent Poisson trains (one `poisson_generator` connected to many targets).
#[derive(Debug, Clone)]
pub struct Poisson {
    /// Expected events per step, rate·h·10⁻³.
    lambda: f64,
    /// Next arrival time of each train, in steps (continuous).
    next_t: Vec<f64>,
    rng: ChaCha8Rng,
}

impl Poisson {
    /// `n` independent trains of `rate_hz` with resolution `h_ms`, active from step `first_step`.
    pub fn new(n: usize, rate_hz: f64, h_ms: f64, first_step: u64, mut rng: ChaCha8Rng) -> Self {
        let lambda = rate_hz * h_ms * 1e-3;
        let next_t = (0..n)
            .map(|_| if lambda > 0.0 { first_step as f64 + gap(&mut rng, lambda) } else { f64::INFINITY })
            .collect();
        Poisson { lambda, next_t, rng }
    }
}

#[inline]
fn gap<R: Rng + ?Sized>(rng: &mut R, lambda: f64) -> f64 {
    let e: f64 = Exp1.sample(rng);
    e / lambda
}

impl Trains for Poisson {
    #[inline]
    fn next_event(&mut self, k: usize) -> Option<(u64, u32)> {
        let t = self.next_t[k];
        if !t.is_finite() || t >= 1.8e19 {
            return None;
        }
        let step = t as u64;
        let mut n = 0u32;
        let mut t = t;
        while t as u64 == step {
            n += 1;
            t += gap(&mut self.rng, self.lambda);
        }
        self.next_t[k] = t;
        Some((step, n))
    }
}

/// Recorded trains: for each k, (emission step, multiplicity) in increasing step order.
#[derive(Debug, Clone, Default)]
pub struct Replayed {
    events: Vec<Vec<(u64, u32)>>,
    cursor: Vec<usize>,
}

impl Replayed {
    /// From per-train event lists (sorted by step).
    pub fn new(events: Vec<Vec<(u64, u32)>>) -> Self {
        let cursor = vec![0; events.len()];
        Replayed { events, cursor }
    }
}

impl Trains for Replayed {
    fn next_event(&mut self, k: usize) -> Option<(u64, u32)> {
        let c = self.cursor[k];
        let e = self.events[k].get(c).copied();
        self.cursor[k] = c + 1;
        e
    }
}

/// No external trains at all.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoTrains;

impl Trains for NoTrains {
    fn next_event(&mut self, _k: usize) -> Option<(u64, u32)> {
        None
    }
}
