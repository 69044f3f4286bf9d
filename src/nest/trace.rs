//! What a replay records of its own run, for both replays: every spike as (stamp, index), and
//! the membrane variables of every neuron after each of the first steps (V_m, and U_m for the
//! Izhikevich neuron); and the comparison of those with NEST's membrane samples, bit for bit.

use crate::snn::sim::Observer;

use super::report::Report;

/// One membrane sample of NEST's trace file: neuron `index` after step `step`.
#[derive(Debug, Clone, Copy)]
pub(super) struct VmSample {
    pub index: usize,
    pub step: u64,
    pub v: f64,
    /// U_m, where the trace has it.
    pub u: Option<f64>,
}

/// The observer of a replayed run.
pub(super) struct Trace {
    /// Every spike: (stamp, neuron).
    pub spikes: Vec<(u64, usize)>,
    n: usize,
    until: u64,
    v: Vec<f64>,
    /// U_m per step and neuron, when recorded.
    u: Option<Vec<f64>>,
}

impl Trace {
    /// Record `n` neurons' V_m (and U_m with `with_u`) after steps 0..`until`.
    pub fn new(n: usize, until: u64, with_u: bool) -> Trace {
        Trace { spikes: Vec::new(), n, until, v: Vec::new(), u: with_u.then(Vec::new) }
    }

    /// Count NEST's samples in `rep`: those whose V_m (and U_m, where NEST gives it) equal ours
    /// to the bit, and the first that does not.
    pub fn compare(&self, nest: &[VmSample], rep: &mut Report) {
        for s in nest {
            let k = (s.index < self.n).then(|| s.step as usize * self.n + s.index);
            let v = k.and_then(|k| self.v.get(k).copied());
            let u = k.and_then(|k| self.u.as_ref()?.get(k).copied());
            rep.vm_samples += 1;
            let same = |a: f64, b: Option<f64>| b.is_some_and(|b| a.to_bits() == b.to_bits());
            if same(s.v, v) && s.u.is_none_or(|nu| same(nu, u)) {
                rep.vm_matched += 1;
            } else if rep.first_vm_mismatch.is_none() {
                rep.first_vm_mismatch = Some((s.index, s.step, s.v, v.unwrap_or(f64::NAN)));
            }
        }
    }
}

impl Observer for Trace {
    const WANTS_STEP: bool = true;
    fn spike(&mut self, neuron: usize, stamp: u64) {
        self.spikes.push((stamp, neuron));
    }
    fn step_end(&mut self, m: u64, v: &[f64], u: &[f64]) {
        if m < self.until {
            self.v.extend_from_slice(&v[..self.n]);
            if let Some(us) = &mut self.u {
                us.extend_from_slice(&u[..self.n]);
            }
        }
    }
}
