//! Sensor faults: a set of torque channels forced to 0 N·m over a range of samples.

use std::ops::Range;

use ndarray::ArrayViewMut2;

use crate::data::channels::{Leg, JOINTS, N_TORQUES};
use crate::error::{Error, Result};

/// Channels forced to 0 N·m over `samples` (indices into the sequence the fault is applied to).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Fault {
    /// Torque channel indices (0..12).
    pub channels: Vec<usize>,
    /// Sample range, half-open.
    pub samples: Range<usize>,
}

impl Fault {
    /// All three sensors of a leg.
    pub fn leg(leg: Leg, samples: Range<usize>) -> Fault {
        Fault { channels: leg.torque_channels().to_vec(), samples }
    }

    /// One joint (`h1`, `h2`, `k`) of a leg.
    pub fn joint(leg: Leg, joint: usize, samples: Range<usize>) -> Fault {
        Fault { channels: vec![leg.torque_channels()[joint]], samples }
    }

    /// Parse "FR" (whole leg) or "FR_k" (one joint).
    pub fn parse_target(s: &str, samples: Range<usize>) -> Result<Fault> {
        let (l, j) = match s.split_once('_') {
            Some((l, j)) => (l, Some(j)),
            None => (s, None),
        };
        let leg = Leg::parse(l).ok_or_else(|| Error::param("fault", s, "a leg FR|HR|FL|HL, optionally _h1|_h2|_k"))?;
        match j {
            None => Ok(Fault::leg(leg, samples)),
            Some(j) => {
                let ji = JOINTS.iter().position(|x| x.eq_ignore_ascii_case(j)).ok_or_else(|| {
                    Error::param("fault", s, "a joint h1|h2|k after the leg, e.g. FR_k")
                })?;
                Ok(Fault::joint(leg, ji, samples))
            }
        }
    }

    /// Check the fault fits a sequence of `n` samples.
    pub fn check(&self, n: usize) -> Result<()> {
        if self.samples.start >= self.samples.end || self.samples.end > n {
            return Err(Error::param(
                "fault window",
                format!("{}..{}", self.samples.start, self.samples.end),
                &format!("a non-empty sample range inside 0..{n}"),
            ));
        }
        if let Some(c) = self.channels.iter().find(|&&c| c >= N_TORQUES) {
            return Err(Error::param("fault channel", c, "a channel index in 0..12"));
        }
        Ok(())
    }

    /// Force the channels to 0 N·m over the window, in place (physical torques, n × 12).
    pub fn apply(&self, mut torques: ArrayViewMut2<f64>) -> Result<()> {
        self.check(torques.nrows())?;
        for t in self.samples.clone() {
            for &c in &self.channels {
                torques[[t, c]] = 0.0;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array2;

    #[test]
    fn leg_fault_zeroes_exactly_its_window_and_channels() {
        let mut x = Array2::<f64>::ones((10, 12));
        Fault::leg(Leg::FR, 2..5).apply(x.view_mut()).unwrap();
        assert_eq!(x.sum(), 120.0 - 9.0);
        assert_eq!(x[[2, 0]], 0.0);
        assert_eq!(x[[5, 0]], 1.0);
        assert_eq!(x[[3, 3]], 1.0);
        let f = Fault::parse_target("HL_k", 0..1).unwrap();
        assert_eq!(f.channels, vec![11]);
        assert!(Fault::leg(Leg::FR, 5..20).apply(x.view_mut()).unwrap_err().to_string().contains("fault window"));
    }
}
