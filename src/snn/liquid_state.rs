//! Readout states of the liquid (docs/nest-semantics.md §1.9), as an
//! [`Observer`] filled during the run.
//!
//! For readout stamp R_k = first + k·interval and readout neuron i:
//!
//! * **window sum** (default): x_{k,i} = Σ exp(−((R_k − s)·h)/τ) over the neuron's spike stamps
//!   s with R_k − W < s < R_k (both strict, on the integer step grid). Each spike is added when it
//!   happens to every window it falls in (a table of exp over the integer distance).
//! * **last spike** (paper eq. 5): x_{k,i} = exp(−((R_k − s*)·h)/τ) with s* ≤ R_k the neuron's
//!   last spike stamp (t_spike ∈ [0, t]), 0 if it has not fired yet.

use super::sim::Observer;
use super::time::H;

/// Both readout states of a run.
#[derive(Debug, Clone)]
pub struct LiquidState {
    col: Vec<i32>,
    cols: usize,
    first: u64,
    interval: u64,
    n: usize,
    window: u64,
    table: Vec<f64>,
    last_table_tau: f64,
    /// Window-sum states, n × cols row-major.
    pub window_sum: Vec<f64>,
    /// Last-spike states, n × cols row-major.
    pub last_spike: Vec<f64>,
    last: Vec<u64>,
    next_k: usize,
}

impl LiquidState {
    /// `readout[j]` = neuron index of column j; `n_neurons` in the network; `n` readouts at
    /// stamps `first + k·interval`; window `window` steps; decay `tau_ms`.
    pub fn new(readout: &[usize], n_neurons: usize, first: u64, interval: u64, n: usize, window: u64, tau_ms: f64) -> Self {
        let mut col = vec![-1i32; n_neurons];
        for (j, &i) in readout.iter().enumerate() {
            col[i] = j as i32;
        }
        let table = (0..window.max(1)).map(|d| (-((d as f64) * H) / tau_ms).exp()).collect();
        LiquidState {
            col,
            cols: readout.len(),
            first,
            interval: interval.max(1),
            n,
            window,
            table,
            last_table_tau: tau_ms,
            window_sum: vec![0.0; n * readout.len()],
            last_spike: vec![0.0; n * readout.len()],
            last: vec![u64::MAX; readout.len()],
            next_k: 0,
        }
    }

    /// Readout stamp of pattern k.
    pub fn readout_stamp(&self, k: usize) -> u64 {
        self.first + k as u64 * self.interval
    }
}

impl Observer for LiquidState {
    const WANTS_STEP: bool = true;

    #[inline]
    fn spike(&mut self, neuron: usize, s: u64) {
        let c = self.col[neuron];
        if c < 0 {
            return;
        }
        let c = c as usize;
        self.last[c] = s;
        let mut k = if s < self.first { 0 } else { ((s - self.first) / self.interval + 1) as usize };
        while k < self.n {
            let r = self.first + k as u64 * self.interval;
            let d = r - s;
            if d >= self.window {
                break;
            }
            self.window_sum[k * self.cols + c] += self.table[d as usize];
            k += 1;
        }
    }

    #[inline(always)]
    fn step_end(&mut self, m: u64, _v: &[f64], _u: &[f64]) {
        if self.next_k < self.n && m + 1 == self.first + self.next_k as u64 * self.interval {
            let r = m + 1;
            let row = &mut self.last_spike[self.next_k * self.cols..(self.next_k + 1) * self.cols];
            for (x, &s) in row.iter_mut().zip(&self.last) {
                *x = if s == u64::MAX { 0.0 } else { (-(((r - s) as f64) * H) / self.last_table_tau).exp() };
            }
            self.next_k += 1;
        }
    }
}
