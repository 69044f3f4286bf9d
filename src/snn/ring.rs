//! Per-neuron ring buffers (docs/nest-semantics.md §1.1): one flat `Vec<f64>`, slot-major (all neurons of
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

/// Spike input as sparse per-slot event lists (same power-of-two slot ring as [`Ring`]): an event
/// for slot k is appended to list k; in step k the list is added, in arrival order, into the
/// neurons' zeroed input array and cleared. Each neuron's input is then 0.0 + w₁ + w₂ + … in the
/// order the dense ring slot would have received them, so the sums are bit-identical to
/// [`Ring`]'s, while memory and per-step work scale with the events in flight instead of
/// neurons × slots (a 10,000-neuron liquid with 200 ms delays needs 164 MB of dense ring).
///
/// Storage: the first [`INLINE`] events of every slot sit in flat slot-major arrays (targets,
/// weights), so that the slots read in consecutive steps are consecutive in memory (no pointer
/// to follow per step, a stream the hardware prefetcher sees; this matters when many networks
/// step in one loop, [`super::batch`]); later events of a slot go to its spill list, read after
/// the inline ones, so the arrival order is kept. Spill lists keep their capacity, so after the
/// first few slot cycles the loop allocates nothing.
#[derive(Debug, Clone)]
pub struct EventRing {
    targets: Vec<u32>,
    weights: Vec<f64>,
    /// Events in each slot (inline and spilled).
    len: Vec<u32>,
    spill: Vec<Vec<(u32, f64)>>,
    mask: u64,
}

/// Events per slot stored inline (more go to the slot's spill list).
pub const INLINE: usize = 8;

impl EventRing {
    /// A ring that holds events up to `max_delay` steps ahead.
    pub fn new(max_delay: u64) -> Self {
        let slots = (max_delay as usize + 1).next_power_of_two();
        EventRing {
            targets: vec![0; slots * INLINE],
            weights: vec![0.0; slots * INLINE],
            len: vec![0; slots],
            spill: vec![Vec::new(); slots],
            mask: slots as u64 - 1,
        }
    }

    /// Add `w` for `target` into the slot of `step`.
    #[inline(always)]
    pub fn add(&mut self, step: u64, target: usize, w: f64) {
        let s = (step & self.mask) as usize;
        let n = self.len[s] as usize;
        if n < INLINE {
            self.targets[s * INLINE + n] = target as u32;
            self.weights[s * INLINE + n] = w;
        } else {
            self.spill[s].push((target as u32, w));
        }
        self.len[s] = n as u32 + 1;
    }

    /// Add the events of `step`'s slot into `input` (indexed by target), keeping the slot: after
    /// the neuron update, [`EventRing::clear_slot`] zeroes those entries of `input` again and
    /// empties the slot (so the update need not rewrite every neuron's input).
    #[inline(always)]
    pub fn add_slot_into(&self, step: u64, input: &mut [f64]) {
        let s = (step & self.mask) as usize;
        let n = self.len[s] as usize;
        if n == 0 {
            return;
        }
        let inline = n.min(INLINE);
        let (t, w) = (&self.targets[s * INLINE..s * INLINE + inline], &self.weights[s * INLINE..s * INLINE + inline]);
        for (&t, &w) in t.iter().zip(w) {
            input[t as usize] += w;
        }
        if n > INLINE {
            for &(t, w) in self.spill[s].iter() {
                input[t as usize] += w;
            }
        }
    }

    /// Zero the entries of `input` that [`EventRing::add_slot_into`] wrote for `step` and empty
    /// the slot.
    #[inline(always)]
    pub fn clear_slot(&mut self, step: u64, input: &mut [f64]) {
        let s = (step & self.mask) as usize;
        let n = self.len[s] as usize;
        if n == 0 {
            return;
        }
        for &t in &self.targets[s * INLINE..s * INLINE + n.min(INLINE)] {
            input[t as usize] = 0.0;
        }
        if n > INLINE {
            let spill = &mut self.spill[s];
            for &(t, _) in spill.iter() {
                input[t as usize] = 0.0;
            }
            spill.clear();
        }
        self.len[s] = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    impl EventRing {
        /// Add the events of `step`'s slot into `input` and empty the slot, leaving the sums.
        fn drain_into(&mut self, step: u64, input: &mut [f64]) {
            self.add_slot_into(step, input);
            let mut scratch = vec![0.0; input.len()];
            self.clear_slot(step, &mut scratch);
        }
    }

    #[test]
    fn event_ring_sums_like_the_dense_ring() {
        // 1.0 + 1.1e-16 + 1.1e-16 = 1.0 in arrival order, 1.0000000000000002 the other way
        let mut dense = Ring::new(3, 10);
        let mut sparse = EventRing::new(10);
        for (step, t, w) in [(5u64, 1usize, 1.0), (5, 1, 1.1e-16), (21, 1, 1.1e-16), (5, 2, -0.0), (15, 0, 3.0)] {
            dense.add(step, t, w);
            sparse.add(step, t, w);
        }
        let mut input = vec![0.0; 3];
        sparse.drain_into(21, &mut input);
        let want: Vec<u64> = dense.row_mut(5).iter().map(|x| x.to_bits()).collect();
        assert_eq!(input.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), want);
        assert_eq!(input[1], 1.0);
        let mut again = vec![0.0; 3];
        sparse.drain_into(5, &mut again);
        assert_eq!(again, vec![0.0; 3], "drained slots are empty");
    }

    /// Adding a slot and clearing it afterwards gives the dense ring's sums and leaves the input
    /// and the slot empty, spilled events included.
    #[test]
    fn add_then_clear_sums_like_the_dense_ring_and_leaves_zeros() {
        let (mut a, mut b) = (Ring::new(5, 10), EventRing::new(10));
        for k in 0..3 * INLINE {
            a.add(7, k % 5, 0.1 + k as f64 * 1e-17);
            b.add(7, k % 5, 0.1 + k as f64 * 1e-17);
        }
        let x = a.row_mut(7).to_vec();
        let mut y = vec![0.0; 5];
        b.add_slot_into(7, &mut y);
        assert_eq!(x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), y.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
        b.clear_slot(7, &mut y);
        assert_eq!(y, vec![0.0; 5]);
        b.add_slot_into(7, &mut y);
        assert_eq!(y, vec![0.0; 5], "the slot is empty");
    }

    /// A slot with more events than it stores inline sums them in arrival order across the
    /// inline part and the spill list, as the dense ring does, cycle after cycle.
    #[test]
    fn event_ring_keeps_arrival_order_past_the_inline_events() {
        let mut dense = Ring::new(4, 3);
        let mut sparse = EventRing::new(3);
        for cycle in 0..3u64 {
            // 1.0 first, then 2·INLINE tiny weights: added to 1.0 one at a time each vanishes;
            // summed among themselves first they would not
            let step = 4 * cycle + 2;
            let events: Vec<(usize, f64)> = std::iter::once((1, 1.0)).chain((0..2 * INLINE).map(|k| (1 + k % 2 * 2, 1.1e-16))).collect();
            for &(t, w) in &events {
                dense.add(step, t, w);
                sparse.add(step, t, w);
            }
            let mut input = vec![0.0; 4];
            sparse.drain_into(step, &mut input);
            let row = dense.row_mut(step);
            assert_eq!(input.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), row.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), "cycle {cycle}");
            assert_eq!(input[1], 1.0);
            assert!(input[3] > 0.0, "the spilled events arrive");
            row.fill(0.0);
            let mut again = vec![0.0; 4];
            sparse.drain_into(step, &mut again);
            assert_eq!(again, vec![0.0; 4], "drained slots are empty, spill included");
        }
    }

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
