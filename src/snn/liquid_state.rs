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

//!
//! A row is complete at the end of step R_k − 1 (its last spike stamp is R_k); it is then
//! emitted: stored in `window_sum`/`last_spike` ([`LiquidState::new`], a batch run of n
//! patterns) or left in [`LiquidState::row`] ([`LiquidState::streaming`], one row at a time,
//! for ever). Until then the window sums of the rows still open are kept in a small ring of
//! W/interval + 2 rows, so both forms add the same terms in the same order: the same bits.

use super::sim::Observer;
use super::time::H;

/// Both readout states of a run.
#[derive(Debug, Clone)]
pub struct LiquidState {
    col: Vec<i32>,
    cols: usize,
    first: u64,
    interval: u64,
    /// Readouts to emit (usize::MAX when streaming).
    n: usize,
    window: u64,
    table: Vec<f64>,
    last_table_tau: f64,
    /// Window sums of the open rows: row k in slot k mod `slots`.
    open: Vec<f64>,
    slots: usize,
    /// Whether emitted rows are stored (batch) or only the latest is kept (streaming).
    store: bool,
    /// Window-sum states, n × cols row-major (batch form; empty when streaming).
    pub window_sum: Vec<f64>,
    /// Last-spike states, n × cols row-major (batch form; empty when streaming).
    pub last_spike: Vec<f64>,
    /// The latest emitted row: window sums, then last-spike states (2 × cols).
    latest: Vec<f64>,
    last: Vec<u64>,
    next_k: usize,
}

impl LiquidState {
    /// `readout[j]` = neuron index of column j; `n_neurons` in the network; `n` readouts at
    /// stamps `first + k·interval`; window `window` steps; decay `tau_ms`.
    pub fn new(readout: &[usize], n_neurons: usize, first: u64, interval: u64, n: usize, window: u64, tau_ms: f64) -> Self {
        let mut s = Self::streaming(readout, n_neurons, first, interval, window, tau_ms);
        s.n = n;
        s.store = true;
        s.window_sum = vec![0.0; n * readout.len()];
        s.last_spike = vec![0.0; n * readout.len()];
        s
    }

    /// As [`LiquidState::new`] for an unbounded number of readouts, keeping only the latest
    /// ([`LiquidState::row`]); allocates nothing after construction.
    pub fn streaming(readout: &[usize], n_neurons: usize, first: u64, interval: u64, window: u64, tau_ms: f64) -> Self {
        let mut col = vec![-1i32; n_neurons];
        for (j, &i) in readout.iter().enumerate() {
            col[i] = j as i32;
        }
        let interval = interval.max(1);
        let table = (0..window.max(1)).map(|d| (-((d as f64) * H) / tau_ms).exp()).collect();
        let slots = (window / interval) as usize + 2;
        let cols = readout.len();
        LiquidState {
            col,
            cols,
            first,
            interval,
            n: usize::MAX,
            window,
            table,
            last_table_tau: tau_ms,
            open: vec![0.0; slots * cols],
            slots,
            store: false,
            window_sum: Vec::new(),
            last_spike: Vec::new(),
            latest: vec![0.0; 2 * cols],
            last: vec![u64::MAX; cols],
            next_k: 0,
        }
    }

    /// Readout stamp of pattern k.
    pub fn readout_stamp(&self, k: usize) -> u64 {
        self.first + k as u64 * self.interval
    }

    /// Rows emitted so far.
    pub fn emitted(&self) -> usize {
        self.next_k
    }

    /// The latest emitted row (window sums, last-spike states), or None before the first.
    pub fn row(&self) -> Option<(&[f64], &[f64])> {
        (self.next_k > 0).then(|| self.latest.split_at(self.cols))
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
        // Rows k with R_k > s; every such row is open (k ≥ next_k: row next_k is emitted at the
        // end of step R − 1, after the spikes of that step, whose stamp is R).
        let mut k = if s < self.first { 0 } else { ((s - self.first) / self.interval + 1) as usize };
        while k < self.n {
            let r = self.first + k as u64 * self.interval;
            let d = r - s;
            if d >= self.window {
                break;
            }
            debug_assert!(k >= self.next_k && k - self.next_k < self.slots);
            self.open[(k % self.slots) * self.cols + c] += self.table[d as usize];
            k += 1;
        }
    }

    #[inline(always)]
    fn step_end(&mut self, m: u64, _v: &[f64], _u: &[f64]) {
        if self.next_k < self.n && m + 1 == self.first + self.next_k as u64 * self.interval {
            let (r, k, cols) = (m + 1, self.next_k, self.cols);
            let slot = &mut self.open[(k % self.slots) * cols..(k % self.slots + 1) * cols];
            let (ws, ls) = self.latest.split_at_mut(cols);
            ws.copy_from_slice(slot);
            slot.fill(0.0);
            for (x, &s) in ls.iter_mut().zip(&self.last) {
                *x = if s == u64::MAX { 0.0 } else { (-(((r - s) as f64) * H) / self.last_table_tau).exp() };
            }
            if self.store {
                self.window_sum[k * cols..(k + 1) * cols].copy_from_slice(ws);
                self.last_spike[k * cols..(k + 1) * cols].copy_from_slice(ls);
            }
            self.next_k += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// Both states against their definitions (module doc), computed from the whole spike list:
    /// spikes on readout stamps, just inside and outside the window, before the first readout
    /// and after the last, neurons that are not read out, and every window/interval relation
    /// (window shorter than, equal to and several times the interval).
    #[test]
    fn states_match_their_definitions() {
        let tau = 30.0;
        for (first, interval, window, p) in [(7u64, 5u64, 12u64, 0.3), (1, 4, 4, 0.5), (20, 10, 3, 0.2), (3, 1, 9, 0.1), (6, 6, 30, 0.4)] {
            let (n, readout) = (9usize, [2usize, 0]);
            let steps = first + n as u64 * interval + 5;
            let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(first + 100 * interval);
            let mut obs = LiquidState::new(&readout, 3, first, interval, n, window, tau);
            let mut stamps: Vec<Vec<u64>> = vec![vec![]; 3];
            for m in 0..steps {
                for (i, st) in stamps.iter_mut().enumerate() {
                    if r.random_bool(p) {
                        obs.spike(i, m + 1);
                        st.push(m + 1);
                    }
                }
                obs.step_end(m, &[], &[]);
            }
            assert_eq!(obs.emitted(), n);
            for k in 0..n {
                let rk = first + k as u64 * interval;
                for (c, &i) in readout.iter().enumerate() {
                    let e = |s: u64| (-(((rk - s) as f64) * H) / tau).exp();
                    let sum = stamps[i].iter().filter(|&&s| s < rk && s + window > rk).fold(0.0, |a, &s| a + e(s));
                    let last = stamps[i].iter().filter(|&&s| s <= rk).last().map_or(0.0, |&s| e(s));
                    let at = format!("first {first}, interval {interval}, window {window}, row {k}, neuron {i}");
                    assert_eq!(obs.window_sum[k * 2 + c].to_bits(), sum.to_bits(), "window sum, {at}");
                    assert_eq!(obs.last_spike[k * 2 + c].to_bits(), last.to_bits(), "last spike, {at}");
                }
            }
        }
    }
}
