//! Sample timing: the one rule that says whether a sample came on time (docs/protocol.md §1,
//! docs/deployment.md §3), used by the streaming estimator (`deploy::stream`, rows of `t_s`) and
//! by the bag import (`bag::resample`, message stamps).
//!
//! A sample is expected one period P after the previous one. With Δ the time between the two:
//!
//! ```text
//! Δ < 0            step back   the clock went backwards by |Δ|
//! 0 ≤ Δ < P/2      repeat      the same sample again, or one more than half a period early
//! P/2 ≤ Δ ≤ 3P/2   on time
//! Δ > 3P/2         gap         more than half a period late: round(Δ/P) − 1 samples missing
//! ```
//!
//! What to do about an irregular step is the caller's [`OnGap`] policy: stop with an error, warn
//! and carry on (counted), or restart the reservoir and its washout.

use serde::{Deserialize, Serialize};

/// How a sample's time relates to the previous sample's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// Within half a period of the expected time.
    OnTime,
    /// More than half a period late.
    Gap {
        /// Time since the previous sample, s.
        dt_s: f64,
        /// Samples missing between the two (`round(Δ/P) − 1`, at least 1).
        missing: u64,
    },
    /// Less than half a period after the previous sample (0 = the same time again).
    Repeat {
        /// Time since the previous sample, s (0 ≤ Δ < P/2).
        dt_s: f64,
    },
    /// Before the previous sample.
    StepBack {
        /// How far back, s (> 0).
        back_s: f64,
    },
}

/// Classify the step from `prev` to `t` (seconds) against the period `period` (s, > 0).
pub fn classify(prev: f64, t: f64, period: f64) -> Step {
    let dt = t - prev;
    if dt < 0.0 {
        Step::StepBack { back_s: -dt }
    } else if dt < 0.5 * period {
        Step::Repeat { dt_s: dt }
    } else if dt > 1.5 * period {
        Step::Gap { dt_s: dt, missing: ((dt / period).round() as u64).saturating_sub(1).max(1) }
    } else {
        Step::OnTime
    }
}

/// What to do about a sample that is not on time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum OnGap {
    /// Stop with an error naming the sample, its time and the size of the irregularity.
    Error,
    /// Report it (the first ones as they happen, all of them counted) and carry on (default).
    #[default]
    Warn,
    /// Report and count it, then restart the reservoir from its fresh state, washout included.
    Reset,
}

impl OnGap {
    /// The option's value as typed on the command line.
    pub fn name(self) -> &'static str {
        match self {
            OnGap::Error => "error",
            OnGap::Warn => "warn",
            OnGap::Reset => "reset",
        }
    }
}

/// A short decimal for times and durations in messages: at most 6 decimals, trailing zeros cut.
pub fn secs(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0');
    s.strip_suffix('.').unwrap_or(s).to_string()
}

impl Step {
    /// The kind's name as the counts print it: `gap`, `repeat`, `step back` (`on time`).
    pub fn kind(&self) -> &'static str {
        match self {
            Step::OnTime => "on time",
            Step::Gap { .. } => "gap",
            Step::Repeat { .. } => "repeat",
            Step::StepBack { .. } => "step back",
        }
    }

    /// A sentence for a step to time `t` from `prev` at period `period`, e.g. `gap: t_s = 1.6 s
    /// is 1.55 s after the previous 0.05 s (1.5 s late; 30 samples missing at the 0.05 s period)`.
    pub fn describe(&self, prev: f64, t: f64, period: f64, what: &str) -> String {
        let (t_, p_, per) = (secs(t), secs(prev), secs(period));
        match *self {
            Step::OnTime => format!("on time: {what} = {t_} s after {p_} s"),
            Step::Gap { dt_s, missing } => format!(
                "gap: {what} = {t_} s is {} s after the previous {p_} s ({} s late; {missing} sample{} missing at the {per} s period)",
                secs(dt_s),
                secs(dt_s - period),
                if missing == 1 { "" } else { "s" }
            ),
            Step::Repeat { dt_s: 0.0 } => {
                format!("repeat: {what} = {t_} s again (the previous sample had the same time; expected {} s)", secs(prev + period))
            }
            Step::Repeat { dt_s } => format!(
                "repeat: {what} = {t_} s is only {} s after the previous {p_} s (less than half the {per} s period)",
                secs(dt_s)
            ),
            Step::StepBack { back_s } => {
                format!("step back: {what} = {t_} s is {} s before the previous {p_} s", secs(back_s))
            }
        }
    }
}

/// Counts of irregular steps and the first few descriptions.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TimeLog {
    pub gaps: u64,
    /// Samples missing over all gaps.
    pub missing: u64,
    pub repeats: u64,
    pub step_backs: u64,
    /// Reservoir restarts (`OnGap::Reset`).
    pub resets: u64,
    /// The first [`TimeLog::KEEP`] descriptions, in order.
    pub first: Vec<String>,
}

impl TimeLog {
    /// How many descriptions are kept (the rest are counted only).
    pub const KEEP: usize = 10;

    /// Count one irregular step; returns true when its description was kept (so the caller
    /// reports it as it happens).
    pub fn add(&mut self, step: &Step, text: impl FnOnce() -> String) -> bool {
        match step {
            Step::OnTime => return false,
            Step::Gap { missing, .. } => {
                self.gaps += 1;
                self.missing += missing;
            }
            Step::Repeat { .. } => self.repeats += 1,
            Step::StepBack { .. } => self.step_backs += 1,
        }
        if self.first.len() < Self::KEEP {
            self.first.push(text());
            true
        } else {
            false
        }
    }

    /// Irregular steps counted.
    pub fn total(&self) -> u64 {
        self.gaps + self.repeats + self.step_backs
    }

    /// `3 irregular sample times: 1 gap (29 samples missing), 1 repeat, 1 step back`.
    pub fn summary(&self) -> String {
        let plural = |n: u64, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
        let mut parts = vec![format!("{} ({} missing)", plural(self.gaps, "gap", "gaps"), plural(self.missing, "sample", "samples"))];
        parts.push(plural(self.repeats, "repeat", "repeats"));
        parts.push(plural(self.step_backs, "step back", "step backs"));
        let mut s = format!("{}: {}", plural(self.total(), "irregular sample time", "irregular sample times"), parts.join(", "));
        if self.resets > 0 {
            s += &format!("; {}", plural(self.resets, "reservoir restart", "reservoir restarts"));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_at_its_edges() {
        let p = 0.05;
        assert_eq!(classify(1.0, 1.05, p), Step::OnTime);
        assert_eq!(classify(1.0, 1.026, p), Step::OnTime);
        assert_eq!(classify(1.0, 1.074, p), Step::OnTime);
        assert!(matches!(classify(1.0, 1.076, p), Step::Gap { missing: 1, .. }));
        assert!(matches!(classify(0.05, 1.6, p), Step::Gap { missing: 30, .. }));
        assert_eq!(classify(1.0, 1.0, p), Step::Repeat { dt_s: 0.0 });
        assert!(matches!(classify(1.0, 1.02, p), Step::Repeat { .. }));
        assert!(matches!(classify(1.0, 0.95, p), Step::StepBack { back_s } if (back_s - 0.05).abs() < 1e-12));
        let g = classify(0.05, 1.6, p);
        assert_eq!(
            g.describe(0.05, 1.6, p, "t_s"),
            "gap: t_s = 1.6 s is 1.55 s after the previous 0.05 s (1.5 s late; 30 samples missing at the 0.05 s period)"
        );
        let mut log = TimeLog::default();
        assert!(log.add(&g, || "x".into()));
        log.add(&Step::StepBack { back_s: 0.1 }, || "y".into());
        assert_eq!(log.summary(), "2 irregular sample times: 1 gap (30 samples missing), 0 repeats, 1 step back");
    }
}
