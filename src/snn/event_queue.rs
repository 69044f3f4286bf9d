//! The pending events of a run's sources (external spike trains, [`super::engine`]; current
//! changes, [`super::current_input`]): each source id has at most one pending event, a step, and
//! the run takes, step by step, the ids due in that step **in ascending id order** — the order a
//! binary heap of (step, id) pairs gives, which is what fixes the order in which the trains draw
//! their random numbers and write the spike ring (so every result keeps its bits).
//!
//! A timing wheel (a calendar queue with one slot per step): an event less than [`WINDOW`] steps
//! ahead of the earliest step still pending is linked into the slot `step mod WINDOW`, found
//! again by one bit of an occupancy bitmap; a later one waits in a binary heap (rare: a 25 Hz
//! train's gap exceeds 2048 steps of 0.1 ms with probability e^−5.1 ≈ 0.6 %). A push is O(1),
//! taking a step's ids costs their number (plus a sort of those few ids), and finding the next
//! pending step is a scan of the bitmap from the step just taken — against ≈ 2·log₂ n sifts of
//! a heap of all n sources per event.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Steps the wheel covers ahead of the earliest pending step (a power of two).
pub const WINDOW: usize = 2048;
const MASK: u64 = WINDOW as u64 - 1;
const NONE: u32 = u32::MAX;
const WORDS: usize = WINDOW / 64;

/// Pending events (step, id), at most one per id; see the module documentation.
#[derive(Debug, Clone)]
pub struct EventQueue {
    /// Per slot, the first id of its list (`NONE`: empty).
    head: Vec<u32>,
    /// Per id, the next id in its slot's list.
    link: Vec<u32>,
    /// Bit s of word s / 64: slot s is not empty.
    occupied: [u64; WORDS],
    /// Events at least `WINDOW` steps ahead of `base` when pushed.
    far: BinaryHeap<Reverse<(u64, u32)>>,
    /// Every event before this step has been taken; the wheel holds steps base .. base + WINDOW.
    base: u64,
    /// The earliest pending step (`u64::MAX`: none).
    next: u64,
}

impl EventQueue {
    /// An empty queue for ids 0 .. `ids`, from step 0.
    pub fn new(ids: usize) -> Self {
        EventQueue {
            head: vec![NONE; WINDOW],
            link: vec![NONE; ids],
            occupied: [0; WORDS],
            far: BinaryHeap::new(),
            base: 0,
            next: u64::MAX,
        }
    }

    /// An empty queue for the same ids that takes on from the step this one has reached (for a
    /// run continued on other sources).
    pub fn emptied(&self) -> Self {
        EventQueue { base: self.base, ..EventQueue::new(self.link.len()) }
    }

    /// The earliest pending step, `u64::MAX` when nothing is pending.
    #[inline(always)]
    pub fn next(&self) -> u64 {
        self.next
    }

    /// Queue the event of `id` at `step`. `id` must have no pending event and `step` must not be
    /// before a step already taken (the callers guarantee both: a source queues its next event
    /// only after its previous one was taken, at a later step).
    #[inline]
    pub fn push(&mut self, step: u64, id: u32) {
        debug_assert!(step >= self.base, "event at step {step} before the steps taken ({})", self.base);
        if step - self.base < WINDOW as u64 {
            let slot = (step & MASK) as usize;
            self.link[id as usize] = self.head[slot];
            self.head[slot] = id;
            self.occupied[slot / 64] |= 1 << (slot % 64);
        } else {
            self.far.push(Reverse((step, id)));
        }
        self.next = self.next.min(step);
    }

    /// Take the ids due at step `m` into `due` (cleared first), in ascending order; call with
    /// `m == self.next()`. Afterwards the queue holds only later steps.
    #[inline]
    pub fn take(&mut self, m: u64, due: &mut Vec<u32>) {
        debug_assert_eq!(m, self.next, "take at a step other than the next pending one");
        due.clear();
        let slot = (m & MASK) as usize;
        let mut id = self.head[slot];
        while id != NONE {
            due.push(id);
            id = self.link[id as usize];
        }
        self.head[slot] = NONE;
        self.occupied[slot / 64] &= !(1 << (slot % 64));
        while let Some(&Reverse((s, id))) = self.far.peek() {
            if s != m {
                break;
            }
            self.far.pop();
            due.push(id);
        }
        if due.len() > 1 {
            due.sort_unstable();
        }
        self.base = m + 1;
        let far = self.far.peek().map_or(u64::MAX, |r| r.0 .0);
        self.next = self.first_in_wheel().map_or(far, |s| s.min(far));
    }

    /// The earliest step held in the wheel (base .. base + WINDOW), if any.
    #[inline]
    fn first_in_wheel(&self) -> Option<u64> {
        let start = (self.base & MASK) as usize;
        let mut w = start / 64;
        let mut word = self.occupied[w] & (!0u64 << (start % 64));
        // WORDS + 1 words: the start word again last, whose bits below `start` are the slots
        // just short of a full turn (its bits from `start` on were seen first and were empty).
        for _ in 0..=WORDS {
            if word != 0 {
                let slot = w * 64 + word.trailing_zeros() as usize;
                return Some(self.base + ((slot as u64).wrapping_sub(start as u64) & MASK));
            }
            w = (w + 1) % WORDS;
            word = self.occupied[w];
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Against a binary heap of (step, id): the same ids at the same steps in the same order,
    /// with gaps from 1 step to several turns of the wheel, many ids due in one step, and events
    /// pushed after long idle stretches (so that both the wheel and its far heap are used).
    #[test]
    fn takes_the_ids_a_heap_of_step_id_pairs_gives() {
        for (ids, max_gap) in [(1usize, 10u64), (7, 3), (50, 400), (200, 3 * WINDOW as u64), (30, 40 * WINDOW as u64)] {
            let mut rng = ChaCha8Rng::seed_from_u64(ids as u64 * 31 + max_gap);
            let mut q = EventQueue::new(ids);
            let mut heap = BinaryHeap::new();
            for id in 0..ids as u32 {
                let s = rng.random_range(0..=max_gap);
                q.push(s, id);
                heap.push(Reverse((s, id)));
            }
            let (mut due, mut taken, mut far_used) = (Vec::new(), 0usize, false);
            while taken < 20_000 {
                let expect_next = heap.peek().map_or(u64::MAX, |r: &Reverse<(u64, u32)>| r.0 .0);
                assert_eq!(q.next(), expect_next, "next pending step ({ids} ids, gaps ≤ {max_gap})");
                let m = q.next();
                far_used |= !q.far.is_empty();
                q.take(m, &mut due);
                let mut want = Vec::new();
                while heap.peek().is_some_and(|r| r.0 .0 == m) {
                    want.push(heap.pop().unwrap().0 .1);
                }
                assert_eq!(due, want, "ids due at step {m}");
                for &id in &due {
                    let s = m + rng.random_range(1..=max_gap);
                    q.push(s, id);
                    heap.push(Reverse((s, id)));
                }
                taken += due.len();
            }
            assert_eq!(far_used, max_gap >= WINDOW as u64, "the far heap is used exactly when gaps can exceed the wheel");
        }
    }

    #[test]
    fn the_scan_finds_the_slot_just_short_of_a_full_turn() {
        let w = WINDOW as u64;
        let mut q = EventQueue::new(3);
        assert_eq!(q.next(), u64::MAX);
        q.push(5, 2);
        q.push(5, 0);
        let mut due = Vec::new();
        q.take(5, &mut due);
        assert_eq!((due.as_slice(), q.next()), (&[0u32, 2][..], u64::MAX));
        q.push(6 + w - 1, 1); // the wheel's last step: slot 5, just below the base's slot 6
        q.push(7, 0);
        assert!(q.far.is_empty());
        q.take(7, &mut due);
        assert_eq!(due, [0]);
        assert_eq!(q.next(), 5 + w, "found by the scan from slot 8 round to slot 5");
        q.take(5 + w, &mut due);
        assert_eq!((due.as_slice(), q.next()), (&[1u32][..], u64::MAX));
    }
}
