//! The LSM's stimulus protocol: input row k is pattern k; step current generator c switches to
//! X[k, c] at o_k = t0 + k·interval and, with `gap = zero`, back to 0 at o_k + length (with
//! `gap = hold` it holds X[k, c] until the next pattern). The batch run ([`protocol_generators`]),
//! the stepper (`stream.rs`, fed pattern by pattern) and the NEST replay (`crate::nest`) all take
//! the changes from [`Protocol::changes`], so they run the same stimulus.

use crate::error::{Error, Result};
use crate::snn::step_current::StepCurrent;
use crate::snn::time::ms_to_steps;

/// The protocol on the step grid (docs/models.md §2.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Protocol {
    /// First onset o_0 (steps).
    pub onset: u64,
    /// Steps between onsets.
    pub interval: u64,
    /// Stimulus length (steps).
    pub length: u64,
    /// Whether the current returns to 0 at o_k + length (`gap = zero` and length < interval).
    pub zero_gap: bool,
}

impl Protocol {
    /// From t0, interval and length in ms; `hold`: `gap = hold`.
    pub fn new(t0: f64, interval: f64, length: f64, hold: bool) -> Result<Protocol> {
        let (on, iv, len) = (ms_to_steps(t0), ms_to_steps(interval), ms_to_steps(length));
        if on < 1 || iv < 1 || len < 1 || len > iv {
            return Err(Error::param("protocol", format!("t0 {t0}, interval {interval}, length {length}"), "t0 ≥ 0.1 ms, 0 < length ≤ interval"));
        }
        Ok(Protocol { onset: on as u64, interval: iv as u64, length: len as u64, zero_gap: !hold && len < iv })
    }

    /// The amplitude changes (stamp, value) of one generator for pattern k with value x.
    pub fn changes(&self, k: u64, x: f64) -> impl Iterator<Item = (u64, f64)> {
        let o = self.onset + self.interval * k;
        std::iter::once((o, x)).chain(self.zero_gap.then_some((o + self.length, 0.0)))
    }
}

/// The generators of the stimulus protocol for the patterns `x` (one per row): generator c
/// takes the changes of column c.
pub fn protocol_generators(x: ndarray::ArrayView2<f64>, n_gen: usize, t0: f64, interval: f64, length: f64, hold: bool) -> Result<Vec<StepCurrent>> {
    let p = Protocol::new(t0, interval, length, hold)?;
    if x.ncols() < n_gen {
        return Err(Error::param("protocol inputs", x.ncols(), &format!("at least {n_gen} input columns")));
    }
    (0..n_gen)
        .map(|c| {
            let (s, v): (Vec<u64>, Vec<f64>) = x.column(c).iter().enumerate().flat_map(|(k, &xv)| p.changes(k as u64, xv)).unzip();
            StepCurrent::from_stamps(s, v)
        })
        .collect()
}
