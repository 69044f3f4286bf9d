//! What a replay of a NEST run matched, for both replays ([`super::replay`], the LSM's, and
//! [`super::lif`], the Maass column's), with the comparisons they share: spikes as
//! (stamp, index) pairs, liquid states within [`STATE_TOL`], final tsodyks (u, x, y) bit for bit.
//! Membrane samples are compared by each replay (their files differ) and counted here.

use std::fmt;

use crate::snn::tsodyks::Tsodyks;

/// Tolerance on states (NEST's were summed by numpy, pairwise).
pub const STATE_TOL: f64 = 1e-12;

/// What matched.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// Spikes in `spikes.csv`.
    pub spikes_expected: usize,
    /// Spikes of our run.
    pub spikes_got: usize,
    /// (stamp, index) pairs in both runs.
    pub spikes_matched: usize,
    /// First differing spike in time order: (NEST index, stamp, our index, stamp).
    pub first_spike_mismatch: Option<(usize, u64, usize, u64)>,
    /// Membrane samples in the directory's trace file.
    pub vm_samples: usize,
    /// Samples bit-equal in every traced variable.
    pub vm_matched: usize,
    /// The directory has no trace file: membranes were not compared.
    pub vm_skipped: bool,
    /// First differing sample: (neuron, step, NEST V_m, ours).
    pub first_vm_mismatch: Option<(usize, u64, f64, f64)>,
    /// State entries in the directory's state files.
    pub states: usize,
    /// Entries within [`STATE_TOL`].
    pub states_matched: usize,
    /// Largest state difference (infinite where ours is missing or not a number).
    pub max_state_err: f64,
    /// The directory has no state file: states were not compared (they follow from the spikes).
    pub states_skipped: bool,
    /// Tsodyks synapses in `connections_final.csv`.
    pub synapses: usize,
    /// Synapses whose u, x, y are bit-equal.
    pub synapses_matched: usize,
    wording: Wording,
}

/// How a replay names what it compared, for [`Report`]'s text.
#[derive(Debug, Clone, Default)]
pub(super) struct Wording {
    /// What one membrane sample holds ("V_m/U_m", "V_m").
    pub vm: &'static str,
    /// The trace file, named when it is missing.
    pub vm_file: &'static str,
    /// What the states are ("" or e.g. "; window-sum and last-spike"), after the state figures.
    pub states: &'static str,
    /// After the first differing spike, e.g. the populations' index ranges.
    pub neurons: String,
}

impl Report {
    pub(super) fn new(wording: Wording) -> Report {
        Report { wording, ..Report::default() }
    }

    /// Compare NEST's spikes with ours, both as (stamp, index) in any order.
    pub(super) fn spikes(&mut self, mut nest: Vec<(u64, usize)>, mut ours: Vec<(u64, usize)>) {
        nest.sort_unstable();
        ours.sort_unstable();
        self.spikes_expected = nest.len();
        self.spikes_got = ours.len();
        self.spikes_matched = count_common(&nest, &ours);
        self.first_spike_mismatch = nest.iter().zip(&ours).find(|(a, b)| a != b).map(|(a, b)| (a.1, a.0, b.1, b.0));
    }

    /// Count one state entry: NEST's value and ours (`None` where our run has no such entry).
    pub(super) fn state(&mut self, nest: f64, ours: Option<f64>) {
        self.states += 1;
        let err = ours.map_or(f64::INFINITY, |g| (g - nest).abs());
        self.max_state_err = self.max_state_err.max(if err.is_nan() { f64::INFINITY } else { err });
        if err <= STATE_TOL {
            self.states_matched += 1;
        }
    }

    /// Count one final synapse: NEST's (u, x, y) and ours.
    pub(super) fn synapse(&mut self, (u, x, y): (f64, f64, f64), ours: Option<&Tsodyks>) {
        self.synapses += 1;
        if ours.is_some_and(|s| s.u.to_bits() == u.to_bits() && s.x.to_bits() == x.to_bits() && s.y.to_bits() == y.to_bits()) {
            self.synapses_matched += 1;
        }
    }

    /// Everything matched.
    pub fn all_match(&self) -> bool {
        self.spikes_matched == self.spikes_expected
            && self.spikes_got == self.spikes_expected
            && self.vm_matched == self.vm_samples
            && self.states_matched == self.states
            && self.synapses_matched == self.synapses
    }
}

/// Elements common to two sorted lists (a multiset intersection).
fn count_common<T: Ord>(a: &[T], b: &[T]) -> usize {
    let (mut i, mut j, mut n) = (0, 0, 0);
    while i < a.len() && j < b.len() {
        match a[i].cmp(&b[j]) {
            std::cmp::Ordering::Less => i += 1,
            std::cmp::Ordering::Greater => j += 1,
            std::cmp::Ordering::Equal => {
                n += 1;
                i += 1;
                j += 1;
            }
        }
    }
    n
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let w = &self.wording;
        writeln!(f, "spikes:          {} of {} match (NEST {}, ours {})", self.spikes_matched, self.spikes_expected, self.spikes_expected, self.spikes_got)?;
        if let Some((i, s, j, t)) = self.first_spike_mismatch {
            writeln!(f, "  first difference: NEST neuron {i} at step {s}, ours neuron {j} at step {t}{}", w.neurons)?;
        }
        let label = format!("{} samples:", w.vm);
        if self.vm_skipped {
            writeln!(f, "{label:<16} skipped (no {} in the directory)", w.vm_file)?;
        } else {
            writeln!(f, "{label:<16} {} of {} bit-equal", self.vm_matched, self.vm_samples)?;
        }
        if let Some((i, m, a, b)) = self.first_vm_mismatch {
            writeln!(f, "  first difference: neuron {i} after step {m}: NEST {a:?}, ours {b:?}")?;
        }
        if self.states_skipped {
            writeln!(f, "states:          skipped (no states.csv; they follow from the spikes)")?;
        } else {
            writeln!(f, "states:          {} of {} within {:e} (max |diff| {:.3e}{})", self.states_matched, self.states, STATE_TOL, self.max_state_err, w.states)?;
        }
        writeln!(f, "final synapses:  {} of {} tsodyks (u, x, y) bit-equal", self.synapses_matched, self.synapses)?;
        write!(f, "{}", if self.all_match() { "ALL MATCH" } else { "MISMATCH" })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn common_spikes_are_a_multiset_intersection_and_any_difference_is_a_mismatch() {
        let mut r = Report::new(Wording { vm: "V_m", vm_file: "vm.csv", ..Wording::default() });
        // NEST: (1,0) (2,3) (2,3) (5,1); ours: (2,3) (1,0) (5,2): two in both, first difference at the third
        r.spikes(vec![(5, 1), (2, 3), (1, 0), (2, 3)], vec![(2, 3), (1, 0), (5, 2)]);
        assert_eq!((r.spikes_expected, r.spikes_got, r.spikes_matched), (4, 3, 2));
        assert_eq!(r.first_spike_mismatch, Some((3, 2, 2, 5)));
        assert!(!r.all_match());
        r.spikes(vec![(3, 1), (1, 2)], vec![(1, 2), (3, 1)]);
        r.state(1.0, Some(1.0 + 0.5 * STATE_TOL));
        r.synapse((0.5, 0.25, 0.0), Some(&Tsodyks { target: 0, delay: 1, w: 1.0, big_u: 0.5, tau_psc: 3.0, tau_fac: 0.0, tau_rec: 800.0, u: 0.5, x: 0.25, y: 0.0, t_last: 0.0 }));
        assert!(r.all_match(), "{r}");
        r.state(1.0, Some(1.0 + 4.0 * STATE_TOL));
        r.state(1.0, None);
        assert_eq!((r.states, r.states_matched, r.max_state_err), (3, 1, f64::INFINITY));
        assert!(!r.all_match() && r.to_string().ends_with("MISMATCH"));
    }
}
