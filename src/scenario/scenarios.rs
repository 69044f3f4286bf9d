//! The scenarios of the paper (docs/protocol.md §8), as faults on absolute sample
//! indices of one split:
//!
//! - `clean`: no fault (Table I);
//! - `leg_FR`: the three sensors of one leg read 0 N·m over the whole test set (Table II, Fig. 10);
//! - `joint_FR_k`: one joint's sensor over the whole test set;
//! - `window_FR_200_800`: one leg over test samples 200..800 (Fig. 11).
//!
//! Models are trained fault-free. With fault-aware training the same channels are also faulty
//! over the second half of the training part, so the readout sees both healthy and faulty input
//! (the name then ends in `_fatrain`).

use std::ops::Range;

use crate::data::channels::{Leg, JOINTS};
use crate::data::split::Split;
use crate::error::{Error, Result};

use super::Fault;

/// One scenario.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Scenario {
    /// No fault.
    Clean,
    /// All three sensors of a leg, whole test set.
    Leg(Leg),
    /// One joint (index into `JOINTS`) of a leg, whole test set.
    Joint(Leg, usize),
    /// A leg over test samples `start..end` (relative to the first test sample).
    Window(Leg, usize, usize),
}

impl Scenario {
    /// The stable name used in keys and tables.
    pub fn name(&self) -> String {
        match self {
            Scenario::Clean => "clean".into(),
            Scenario::Leg(l) => format!("leg_{}", l.name()),
            Scenario::Joint(l, j) => format!("joint_{}_{}", l.name(), JOINTS[*j]),
            Scenario::Window(l, a, b) => format!("window_{}_{a}_{b}", l.name()),
        }
    }

    /// The name of a run of this scenario, as in keys, results rows and tables: [`Scenario::name`],
    /// with `_fatrain` appended for a fault scenario under fault-aware training (the one place
    /// the suffix is built).
    pub fn run_name(&self, fault_aware: bool) -> String {
        let s = self.name();
        if fault_aware && *self != Scenario::Clean { format!("{s}_fatrain") } else { s }
    }

    /// Parse a name made by [`Scenario::name`].
    pub fn parse(s: &str) -> Option<Scenario> {
        let parts: Vec<&str> = s.split('_').collect();
        match parts.as_slice() {
            ["clean"] => Some(Scenario::Clean),
            ["leg", l] => Some(Scenario::Leg(Leg::parse(l)?)),
            ["joint", l, j] => Some(Scenario::Joint(Leg::parse(l)?, JOINTS.iter().position(|x| x == j)?)),
            ["window", l, a, b] => Some(Scenario::Window(Leg::parse(l)?, a.parse().ok()?, b.parse().ok()?)),
            _ => None,
        }
    }

    /// The faulty leg, if any.
    pub fn leg(&self) -> Option<Leg> {
        match self {
            Scenario::Clean => None,
            Scenario::Leg(l) | Scenario::Joint(l, _) | Scenario::Window(l, _, _) => Some(*l),
        }
    }

    fn fault(&self, samples: Range<usize>) -> Option<Fault> {
        match self {
            Scenario::Clean => None,
            Scenario::Leg(l) | Scenario::Window(l, _, _) => Some(Fault::leg(*l, samples)),
            Scenario::Joint(l, j) => Some(Fault::joint(*l, *j, samples)),
        }
    }

    /// The faults on absolute sample indices of `split`.
    pub fn faults(&self, split: &Split, fault_aware: bool) -> Result<Vec<Fault>> {
        let test = split.test.clone();
        let window = match self {
            Scenario::Window(_, a, b) => {
                if a >= b || *b > test.len() {
                    return Err(Error::param(
                        "scenarios.window",
                        format!("{a}..{b}"),
                        &format!("a non-empty window inside the {} test samples", test.len()),
                    ));
                }
                test.start + a..test.start + b
            }
            _ => test,
        };
        let mut out: Vec<Fault> = self.fault(window).into_iter().collect();
        if fault_aware {
            let tr = split.train.clone();
            out.extend(self.fault(tr.start + tr.len() / 2..tr.end));
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_windows_are_test_relative() {
        for s in [Scenario::Clean, Scenario::Leg(Leg::HR), Scenario::Joint(Leg::FL, 2), Scenario::Window(Leg::FR, 200, 800)] {
            assert_eq!(Scenario::parse(&s.name()), Some(s.clone()));
        }
        let split = Split { train: 0..4000, val: 4000..4000, test: 4000..5000 };
        let f = Scenario::Window(Leg::FR, 200, 800).faults(&split, false).unwrap();
        assert_eq!(f, vec![Fault::leg(Leg::FR, 4200..4800)]);
        let f = Scenario::Leg(Leg::HL).faults(&split, true).unwrap();
        assert_eq!(f, vec![Fault::leg(Leg::HL, 4000..5000), Fault::leg(Leg::HL, 2000..4000)]);
        assert!(Scenario::Clean.faults(&split, true).unwrap().is_empty());
        assert!(Scenario::Window(Leg::FR, 200, 1200).faults(&split, false).is_err());
        assert_eq!(Scenario::Leg(Leg::FR).run_name(true), "leg_FR_fatrain");
        assert_eq!(Scenario::Leg(Leg::FR).run_name(false), "leg_FR");
        assert_eq!(Scenario::Clean.run_name(true), "clean", "a clean run has no fault to train on");
    }
}
