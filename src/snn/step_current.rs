//! `step_current_generator` (docs/nest-semantics.md §1.3). Amplitude times t_j = s_j·h must be strictly
//! positive, strictly increasing and on the grid; the amplitude switches to `values[j]` in
//! generator step s_j − 1 (the step whose stamp is s_j) and is 0 before the first change. The
//! generator emits its amplitude every step; through a connection of weight w and delay D,
//! generator step g lands in current slot g + D, i.e. it is used in the Euler step g + D + 1.

use crate::error::{Error, Result};

/// A step current generator: change stamps (steps) and values (pA).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StepCurrent {
    stamps: Vec<u64>,
    values: Vec<f64>,
}

impl StepCurrent {
    /// From amplitude times given as stamps s_j ≥ 1 (strictly increasing) and values.
    pub fn from_stamps(stamps: Vec<u64>, values: Vec<f64>) -> Result<Self> {
        if stamps.len() != values.len() {
            return Err(Error::param("amplitude_times", stamps.len(), "as many times as amplitude_values"));
        }
        if let Some(&s) = stamps.first() {
            if s == 0 {
                return Err(Error::param("amplitude_times", 0, "strictly positive times (NEST forbids t = 0)"));
            }
        }
        if stamps.windows(2).any(|w| w[1] <= w[0]) {
            return Err(Error::param("amplitude_times", "not increasing", "strictly increasing times"));
        }
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(Error::param("amplitude_values", v, "finite values"));
        }
        Ok(StepCurrent { stamps, values })
    }

    /// Number of amplitude changes.
    pub fn len(&self) -> usize {
        self.stamps.len()
    }

    /// True if it never changes (always 0).
    pub fn is_empty(&self) -> bool {
        self.stamps.is_empty()
    }

    /// Change stamps s_j (steps).
    pub fn stamps(&self) -> &[u64] {
        &self.stamps
    }

    /// Amplitude values (pA), one per stamp.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// A cursor for a run, starting at amplitude 0.
    pub fn cursor(&self) -> Cursor<'_> {
        Cursor { gen: self, next: 0, amp: 0.0 }
    }
}

/// Run-time state of a generator: the amplitude and the next change.
#[derive(Debug, Clone)]
pub struct Cursor<'a> {
    gen: &'a StepCurrent,
    next: usize,
    amp: f64,
}

impl Cursor<'_> {
    /// The amplitude emitted in generator step `g`; calls must come with g = 0, 1, 2, ….
    #[inline(always)]
    pub fn amplitude(&mut self, g: u64) -> f64 {
        while self.next < self.gen.stamps.len() && self.gen.stamps[self.next] <= g + 1 {
            self.amp = self.gen.values[self.next];
            self.next += 1;
        }
        self.amp
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switches_in_the_step_whose_stamp_is_the_time() {
        let g = StepCurrent::from_stamps(vec![1, 501], vec![7.0, 0.0]).unwrap();
        let mut c = g.cursor();
        let amps: Vec<f64> = (0..502).map(|s| c.amplitude(s)).collect();
        assert_eq!(amps[0], 7.0);
        assert_eq!(amps[499], 7.0);
        assert_eq!(amps[500], 0.0);
        assert!(StepCurrent::from_stamps(vec![0], vec![1.0]).is_err());
        assert!(StepCurrent::from_stamps(vec![3, 3], vec![1.0, 2.0]).is_err());
    }
}
