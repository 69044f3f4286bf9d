//! Per-neuron ring buffers (lsm-semantics §1.1): one flat `Vec<f64>`, slot-major (all neurons of
//! one slot are contiguous, so the neuron loop of step m reads one contiguous row), with a
//! power-of-two slot count so the slot index is `step & mask`. An event for slot k is added to
//! `row(k)[target]`; the row of step m is read and cleared while step m is updated.

/// A ring of `slots` rows of `n` values each.
#[derive(Debug, Clone)]
pub struct Ring {
    data: Vec<f64>,
    n: usize,
    mask: u64,
}

impl Ring {
    /// A ring for `n` targets that holds events up to `max_delay` steps ahead.
    pub fn new(n: usize, max_delay: u64) -> Self {
        let slots = (max_delay as usize + 1).next_power_of_two();
        Ring { data: vec![0.0; slots * n], n, mask: slots as u64 - 1 }
    }

    /// Number of slots (a power of two > the maximum delay).
    pub fn slots(&self) -> usize {
        self.mask as usize + 1
    }

    #[inline(always)]
    fn base(&self, step: u64) -> usize {
        (step & self.mask) as usize * self.n
    }

    /// Add `w` for `target` into the slot of `step`.
    #[inline(always)]
    pub fn add(&mut self, step: u64, target: usize, w: f64) {
        let b = self.base(step);
        self.data[b + target] += w;
    }

    /// The row of `step`, to read and clear.
    #[inline(always)]
    pub fn row_mut(&mut self, step: u64) -> &mut [f64] {
        let b = self.base(step);
        &mut self.data[b..b + self.n]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_wrap_and_accumulate() {
        let mut r = Ring::new(3, 10);
        assert_eq!(r.slots(), 16);
        r.add(5, 1, 2.0);
        r.add(21, 1, 3.0); // same slot as 5 (mod 16)
        assert_eq!(r.row_mut(5), &[0.0, 5.0, 0.0]);
        r.add(15, 2, 1.0);
        assert_eq!(r.row_mut(31)[2], 1.0);
    }
}
