//! Event-driven input currents from step current generators (docs/nest-semantics.md §1.3, §1.2 "current
//! lag"), equivalent bit for bit to NEST's per-step current events through a ring buffer.
//!
//! NEST: generator g emits amp_g(k) in every step k; connection c (weight w_c, delay D_c) adds
//! w_c·amp_g(k) into current slot k + D_c of its target; the neuron stores slot m at the end of
//! step m and uses it in step m + 1. So the current used in step m is the content of slot m − 1:
//!
//! ```text
//! I_t(m) = (((0.0 + w_c1·a_c1(m)) + w_c2·a_c2(m)) + …)      a_c(m) = amp_g(m − 1 − D_c)
//! ```
//!
//! and since amp_g switches to values[j] in generator step s_j − 1, a_c(m) switches to values[j]
//! in step **m = s_j + D_c** (0 before the first change). The terms are summed in the order the
//! slot received them: a connection with a larger delay wrote the slot in an earlier step, and
//! within one step connections are visited in insertion order, so the order is (D_c descending,
//! insertion index ascending). Between changes I_t is constant, so instead of one event per
//! connection and step we keep I_t in `cur[t]` and recompute it (from 0.0, in that order) only in
//! the steps where one of its connections changes. The next change step is one compare per step.
//!
//! The changes come from a fixed list of generators known before the run ([`CurrentInput::new`],
//! the batch protocol), or are fed while the run goes on ([`CurrentInput::fed`] and
//! [`CurrentInput::feed`], the streaming protocol: the changes of one input sample are fed just
//! before the steps that need them). Both keep, per connection, its next change in one
//! [`EventQueue`] and apply it identically, so both give the same currents step for step.

use std::cmp::Reverse;
use std::collections::VecDeque;

use super::event_queue::EventQueue;
use super::network::CurrentConn;
use super::step_current::StepCurrent;

/// Where the amplitude changes come from.
#[derive(Debug, Clone)]
enum Source<'a> {
    /// Known generators; the next amplitude index j of each connection.
    Fixed { gens: &'a [StepCurrent], next_j: Vec<usize> },
    /// Fed during the run: per connection, its pending (step s_j + D_c, value), earliest first;
    /// per generator, its connections.
    Fed { pending: Vec<VecDeque<(u64, f64)>>, by_gen: Vec<Vec<u32>> },
}

/// Run-time state of the current inputs (created inside a run).
#[derive(Debug, Clone)]
pub struct CurrentInput<'a> {
    conns: &'a [CurrentConn],
    source: Source<'a>,
    /// Present amplitude a_c of each connection.
    amp: Vec<f64>,
    /// Connections grouped by target, each group in summation order.
    by_target: Vec<u32>,
    /// For each connection, the range of its target's group in `by_target`.
    group: Vec<(u32, u32)>,
    /// Pending changes (step s_j + D_c, connection c), and the connections due in a step.
    queue: EventQueue,
    due: Vec<u32>,
    /// Per group (by its first index in `by_target`): 1 + the last step its sum was computed.
    summed: Vec<u64>,
}

impl<'a> CurrentInput<'a> {
    /// For the current connections `conns` (generator indices into `gens`, already checked).
    pub fn new(conns: &'a [CurrentConn], gens: &'a [StepCurrent]) -> Self {
        let mut ci = Self::empty(conns, Source::Fixed { gens, next_j: vec![0; conns.len()] });
        for (c, cc) in conns.iter().enumerate() {
            if let Some(&s) = gens[cc.gen as usize].stamps().first() {
                ci.queue.push(s + cc.delay as u64, c as u32);
            }
        }
        ci
    }

    /// For `conns` from `n_gens` generators whose changes are given later with [`Self::feed`].
    /// Queues for `per_conn` pending changes per connection are reserved (more grow them).
    pub fn fed(conns: &'a [CurrentConn], n_gens: usize, per_conn: usize) -> Self {
        let mut by_gen = vec![Vec::new(); n_gens];
        for (c, cc) in conns.iter().enumerate() {
            by_gen[cc.gen as usize].push(c as u32);
        }
        let pending = (0..conns.len()).map(|_| VecDeque::with_capacity(per_conn)).collect();
        Self::empty(conns, Source::Fed { pending, by_gen })
    }

    /// Generator `gen` switches to `value` at stamp `stamp` (NEST's amplitude time stamp·h).
    /// Changes of one generator must come with increasing stamps, and before the run reaches
    /// step `stamp + D` of any of its connections; both are checked (the error names them).
    pub fn feed(&mut self, gen: usize, stamp: u64, value: f64, now: u64) -> crate::error::Result<()> {
        use crate::error::Error;
        let Source::Fed { pending, by_gen } = &mut self.source else {
            return Err(Error::param("current input", "a fixed generator list", "a fed current input"));
        };
        let Some(conns) = by_gen.get(gen) else {
            return Err(Error::param("generator", gen, &format!("an index < {}", by_gen.len())));
        };
        for &c in conns {
            let at = stamp + self.conns[c as usize].delay as u64;
            if at < now || pending[c as usize].back().is_some_and(|&(last, _)| at <= last) {
                return Err(Error::param(
                    "generator change",
                    format!("stamp {stamp} of generator {gen} (used from step {at})"),
                    &format!("a stamp after the generator's previous change, used no earlier than the next step {now}"),
                ));
            }
        }
        for &c in conns {
            let at = stamp + self.conns[c as usize].delay as u64;
            let q = &mut pending[c as usize];
            if q.is_empty() {
                self.queue.push(at, c);
            }
            q.push_back((at, value));
        }
        Ok(())
    }

    fn empty(conns: &'a [CurrentConn], source: Source<'a>) -> Self {
        let mut order: Vec<u32> = (0..conns.len() as u32).collect();
        order.sort_by_key(|&c| {
            let cc = &conns[c as usize];
            (cc.target, Reverse(cc.delay), c)
        });
        let mut group = vec![(0u32, 0u32); conns.len()];
        let mut lo = 0;
        while lo < order.len() {
            let t = conns[order[lo] as usize].target;
            let mut hi = lo;
            while hi < order.len() && conns[order[hi] as usize].target == t {
                hi += 1;
            }
            for &c in &order[lo..hi] {
                group[c as usize] = (lo as u32, hi as u32);
            }
            lo = hi;
        }
        CurrentInput {
            conns,
            source,
            amp: vec![0.0; conns.len()],
            by_target: order,
            group,
            queue: EventQueue::new(conns.len()),
            due: Vec::with_capacity(conns.len()),
            summed: vec![0; conns.len()],
        }
    }

    /// This input continued on the generators `gens` instead of its own: valid for a run forked
    /// before [`first_divergence`] of the two lists, where both have applied the same changes.
    /// The applied amplitudes and each connection's position are kept; the pending changes are
    /// read from `gens`. `None` for a fed input or a list without one of the generators.
    pub fn rebind(&self, gens: &'a [StepCurrent]) -> Option<CurrentInput<'a>> {
        let Source::Fixed { next_j, .. } = &self.source else {
            return None;
        };
        let mut queue = self.queue.emptied();
        for (c, cc) in self.conns.iter().enumerate() {
            if let Some(&s) = gens.get(cc.gen as usize)?.stamps().get(next_j[c]) {
                queue.push(s + cc.delay as u64, c as u32);
            }
        }
        let source = Source::Fixed { gens, next_j: next_j.clone() };
        Some(CurrentInput {
            conns: self.conns,
            source,
            amp: self.amp.clone(),
            by_target: self.by_target.clone(),
            group: self.group.clone(),
            queue,
            due: Vec::with_capacity(self.conns.len()),
            summed: self.summed.clone(),
        })
    }

    /// The earliest pending change step (`u64::MAX` when none is left).
    #[inline(always)]
    pub fn next(&self) -> u64 {
        self.queue.next()
    }

    /// Apply every change of step `m` (call when `m == self.next()`, before the neuron update).
    pub fn apply(&mut self, m: u64, cur: &mut [f64]) {
        let mut due = std::mem::take(&mut self.due);
        self.queue.take(m, &mut due);
        for &c in &due {
            let c = c as usize;
            let cc = self.conns[c];
            match &mut self.source {
                Source::Fixed { gens, next_j } => {
                    let g = &gens[cc.gen as usize];
                    let j = next_j[c];
                    self.amp[c] = g.values()[j];
                    next_j[c] = j + 1;
                    if let Some(&s2) = g.stamps().get(j + 1) {
                        self.queue.push(s2 + cc.delay as u64, c as u32);
                    }
                }
                Source::Fed { pending, .. } => {
                    let (_, value) = pending[c].pop_front().expect("a queued connection has its pending change");
                    self.amp[c] = value;
                    if let Some(&(s2, _)) = pending[c].front() {
                        self.queue.push(s2, c as u32);
                    }
                }
            }
        }
        // Then each changed target's sum, once, from 0.0 in summation order.
        for &c in &due {
            let (lo, hi) = self.group[c as usize];
            if self.summed[lo as usize] == m + 1 {
                continue;
            }
            self.summed[lo as usize] = m + 1;
            let mut sum = 0.0;
            for &k in &self.by_target[lo as usize..hi as usize] {
                sum += self.conns[k as usize].w * self.amp[k as usize];
            }
            cur[self.conns[c as usize].target as usize] = sum;
        }
        self.due = due;
    }
}

/// The first step in which the currents of generator lists `a` and `b` may differ on the
/// connections `conns`: per generator, the first change (stamp and value) the two lists do not
/// share takes effect at its stamp + D on each connection of the generator; the earliest of
/// these. `u64::MAX` if the lists agree on every connected generator. Up to that step a run on
/// `a` and a run on `b` do the same operations.
pub fn first_divergence(conns: &[CurrentConn], a: &[StepCurrent], b: &[StepCurrent]) -> u64 {
    let first_change = |g: usize| -> Option<u64> {
        match (a.get(g), b.get(g)) {
            (Some(x), Some(y)) => {
                let n = x.len().min(y.len());
                let j = (0..n).find(|&j| x.stamps()[j] != y.stamps()[j] || x.values()[j].to_bits() != y.values()[j].to_bits()).unwrap_or(n);
                match (x.stamps().get(j), y.stamps().get(j)) {
                    (Some(&p), Some(&q)) => Some(p.min(q)),
                    (Some(&p), None) | (None, Some(&p)) => Some(p),
                    (None, None) => None,
                }
            }
            (Some(x), None) | (None, Some(x)) => x.stamps().first().copied(),
            (None, None) => None,
        }
    };
    let firsts: Vec<Option<u64>> = (0..a.len().max(b.len())).map(first_change).collect();
    conns
        .iter()
        .filter_map(|c| firsts.get(c.gen as usize).copied().flatten().map(|s| s + c.delay as u64))
        .min()
        .unwrap_or(u64::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::snn::ring::Ring;

    /// NEST's way, per step: every connection adds w·amp(m) into current slot m + D; the neuron
    /// reads slot m − 1 in step m.
    fn per_step_reference(conns: &[CurrentConn], gens: &[StepCurrent], n: usize, steps: u64) -> Vec<Vec<f64>> {
        let dmax = conns.iter().map(|c| c.delay as u64).max().unwrap();
        let mut ring = Ring::new(n, dmax);
        let mut cursors: Vec<_> = gens.iter().map(|g| g.cursor()).collect();
        let mut cur = vec![0.0; n];
        let mut out = vec![];
        for m in 0..steps {
            let amps: Vec<f64> = cursors.iter_mut().map(|c| c.amplitude(m)).collect();
            for c in conns {
                ring.add(m + c.delay as u64, c.target as usize, c.w * amps[c.gen as usize]);
            }
            out.push(cur.clone());
            let row = ring.row_mut(m);
            cur.copy_from_slice(row);
            row.fill(0.0);
        }
        out
    }

    #[test]
    fn a_rebound_input_is_the_other_list_from_the_first_divergence_on() {
        let conns = vec![
            CurrentConn { gen: 0, target: 0, delay: 3, w: 1.0 },
            CurrentConn { gen: 1, target: 1, delay: 2, w: 0.5 },
            CurrentConn { gen: 1, target: 0, delay: 6, w: -1.5 },
        ];
        let sc = |s: Vec<u64>, v: Vec<f64>| StepCurrent::from_stamps(s, v).unwrap();
        let a = vec![sc(vec![1, 10, 20], vec![1.0, 2.0, 3.0]), sc(vec![4, 12], vec![5.0, 6.0])];
        // identical lists never diverge
        assert_eq!(first_divergence(&conns, &a, &a.clone()), u64::MAX);
        // generator 1's second change differs in value: it takes effect at 12 + 2 (the smaller delay)
        let b = vec![a[0].clone(), sc(vec![4, 12], vec![5.0, -6.0])];
        assert_eq!(first_divergence(&conns, &a, &b), 14);
        // generator 0's last change moves earlier, from 20 to 15: 15 + 3
        let c = vec![sc(vec![1, 10, 15], vec![1.0, 2.0, 3.0]), a[1].clone()];
        assert_eq!(first_divergence(&conns, &a, &c), 18);
        // a missing change counts from the change the other list has: 20 + 3
        let d = vec![sc(vec![1, 10], vec![1.0, 2.0]), a[1].clone()];
        assert_eq!(first_divergence(&conns, &a, &d), 23);
        // -0.0 and 0.0 are different bits, so a change between them diverges (conservative)
        let e = vec![sc(vec![1], vec![0.0]), a[1].clone()];
        let f = vec![sc(vec![1], vec![-0.0]), a[1].clone()];
        assert_eq!(first_divergence(&conns, &e, &f), 4);

        // Run on `a` up to the divergence with `b`, rebind to `b`: every step's currents are the
        // per-step reference of `b` (before the fork they equal `a`'s, after it they are `b`'s).
        let n = 2;
        let want = per_step_reference(&conns, &b, n, 40);
        let fork = first_divergence(&conns, &a, &b);
        let mut ci = CurrentInput::new(&conns, &a);
        let mut cur = vec![0.0; n];
        for (m, w) in want.iter().enumerate() {
            let m = m as u64;
            if m == fork {
                ci = ci.rebind(&b).expect("a fixed input rebinds");
            }
            if m == ci.next() {
                ci.apply(m, &mut cur);
            }
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&cur), bits(w), "step {m}");
        }
        assert_ne!(per_step_reference(&conns, &a, n, 40), want, "the lists differ: the test compares something");
        assert!(CurrentInput::fed(&conns, 2, 1).rebind(&b).is_none(), "a fed input has no list to rebind");
    }

    #[test]
    fn matches_per_step_current_events_bit_for_bit() {
        let gens = vec![
            StepCurrent::from_stamps(vec![1, 7, 8, 30], vec![0.1, 1.0, -3.3, 1.0]).unwrap(),
            StepCurrent::from_stamps(vec![5, 6], vec![1e-17, 1.0]).unwrap(),
            StepCurrent::default(),
        ];
        // Target 1 has three connections. From step 32 on the slot holds
        // (1.0 + 1.1e-16) + 1.1e-16 = 1.0 (the delay-9 connection wrote first), whereas insertion
        // order would give (1.1e-16 + 1.1e-16) + 1.0 = 1.0000000000000002.
        let conns = vec![
            CurrentConn { gen: 0, target: 0, delay: 3, w: 1.0 },
            CurrentConn { gen: 0, target: 1, delay: 2, w: 1.1e-16 },
            CurrentConn { gen: 1, target: 1, delay: 2, w: 1.1e-16 },
            CurrentConn { gen: 1, target: 1, delay: 9, w: 1.0 },
            CurrentConn { gen: 2, target: 2, delay: 1, w: -2.0 },
            CurrentConn { gen: 0, target: 2, delay: 1, w: -0.0 },
        ];
        let n = 4;
        let want = per_step_reference(&conns, &gens, n, 60);
        let mut ci = CurrentInput::new(&conns, &gens);
        let mut cur = vec![0.0; n];
        for (m, w) in want.iter().enumerate() {
            if m as u64 == ci.next() {
                ci.apply(m as u64, &mut cur);
            }
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&cur), bits(w), "step {m}");
        }
        assert_eq!(ci.next(), u64::MAX);
        assert_eq!(want[40][1], 1.0, "the test exercises the summation order");

        // Fed change by change, each just before the first step that uses it (the streaming
        // protocol): the same currents, step for step.
        let mut fed = CurrentInput::fed(&conns, gens.len(), 2);
        let mut changes: Vec<(u64, usize, f64)> = gens
            .iter()
            .enumerate()
            .flat_map(|(g, sc)| sc.stamps().iter().zip(sc.values()).map(move |(&s, &v)| (s, g, v)))
            .collect();
        changes.sort_by_key(|c| (c.0, c.1));
        let d_min = conns.iter().map(|c| c.delay as u64).min().unwrap();
        let mut cur = vec![0.0; n];
        let mut next_change = 0;
        for (m, w) in want.iter().enumerate() {
            let m = m as u64;
            while next_change < changes.len() && changes[next_change].0 + d_min <= m {
                let (s, g, v) = changes[next_change];
                fed.feed(g, s, v, m).unwrap();
                next_change += 1;
            }
            if m == fed.next() {
                fed.apply(m, &mut cur);
            }
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&cur), bits(w), "fed, step {m}");
        }
        // A change fed too late (its first step has passed) or out of order is refused.
        assert!(fed.feed(0, 10, 1.0, 60).is_err());
        let mut fed = CurrentInput::fed(&conns, gens.len(), 2);
        fed.feed(1, 20, 1.0, 0).unwrap();
        assert!(fed.feed(1, 20, 2.0, 0).is_err());
        assert!(fed.feed(7, 30, 1.0, 0).is_err(), "no generator 7");
    }
}
