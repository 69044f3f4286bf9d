//! Disturbances drawn from the seed (docs/robot.md §6 Terrain): pushes on the trunk and payload
//! steps. Both are lists of events fixed before the run (sub-stream `DISTURBANCE_STREAM`).
//!
//! - Push: after a pause T ~ U[interval_s], a horizontal force of magnitude F ~ U[force_n] in a
//!   direction θ ~ U[0, 2π) acts on the trunk's centre of mass for `duration_s`.
//! - Payload step: after a pause T ~ U[interval_s], the extra trunk mass jumps to
//!   m ~ U[mass_kg] (a load put on or taken off).

use std::f64::consts::TAU;

use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::validate as check;
use crate::seed::{rng_sub, Purpose};

/// Sub-stream of `Purpose::Sim` for pushes (payload steps use the next one).
pub const DISTURBANCE_STREAM: u64 = 4;

fn range(name: &str, [lo, hi]: [f64; 2], min: f64, max: f64) -> Result<()> {
    if !(lo.is_finite() && hi.is_finite() && min <= lo && lo <= hi && hi <= max) {
        return Err(Error::param(name, format!("[{lo}, {hi}]"), &format!("[lo, hi] with {min} ≤ lo ≤ hi ≤ {max}")));
    }
    Ok(())
}

/// Random pushes on the trunk.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Pushes {
    /// Pause between pushes (default [4, 10] s).
    pub interval_s: [f64; 2],
    /// Push force (default [1, 3] N, i.e. 0.04–0.12 m/s of trunk speed over 0.1 s; estimate: a nudge).
    pub force_n: [f64; 2],
    /// Push duration (default 0.1 s).
    pub duration_s: f64,
}

impl Default for Pushes {
    fn default() -> Self {
        Pushes { interval_s: [4.0, 10.0], force_n: [1.0, 3.0], duration_s: 0.1 }
    }
}

impl Pushes {
    /// Check the settings; the error names the field.
    pub fn validate(&self) -> Result<()> {
        range("pushes.interval_s", self.interval_s, 0.5, 1e4)?;
        range("pushes.force_n", self.force_n, 0.0, 20.0)?;
        check::in_range("pushes.duration_s", self.duration_s, 0.001, self.interval_s[0])
    }
}

/// Random payload steps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PayloadSteps {
    /// Pause between steps (default [10, 30] s).
    pub interval_s: [f64; 2],
    /// Payload after a step (default [0, 0.5] kg).
    pub mass_kg: [f64; 2],
}

impl Default for PayloadSteps {
    fn default() -> Self {
        PayloadSteps { interval_s: [10.0, 30.0], mass_kg: [0.0, 0.5] }
    }
}

impl PayloadSteps {
    /// Check the settings; the error names the field.
    pub fn validate(&self) -> Result<()> {
        range("payload_steps.interval_s", self.interval_s, 1.0, 1e4)?;
        range("payload_steps.mass_kg", self.mass_kg, 0.0, 2.0)
    }
}

/// The drawn events of one run.
#[derive(Debug, Clone, Default)]
pub struct Disturbances {
    /// (start s, end s, force x N, force y N).
    pushes: Vec<[f64; 4]>,
    /// (time s, payload kg), increasing in time.
    payloads: Vec<(f64, f64)>,
}

impl Disturbances {
    /// Draw the events for a run of `duration_s`, none before `start_s`.
    pub fn draw(pushes: Option<&Pushes>, payloads: Option<&PayloadSteps>, seed: u64, start_s: f64, duration_s: f64) -> Self {
        let mut d = Disturbances::default();
        if let Some(p) = pushes {
            let mut r = rng_sub(seed, Purpose::Sim, DISTURBANCE_STREAM);
            let mut t = start_s;
            loop {
                t += r.random_range(p.interval_s[0]..=p.interval_s[1]);
                if t >= duration_s {
                    break;
                }
                let f = r.random_range(p.force_n[0]..=p.force_n[1]);
                let th: f64 = r.random_range(0.0..TAU);
                d.pushes.push([t, t + p.duration_s, f * th.cos(), f * th.sin()]);
            }
        }
        if let Some(p) = payloads {
            let mut r = rng_sub(seed, Purpose::Sim, DISTURBANCE_STREAM + 1);
            let mut t = start_s;
            loop {
                t += r.random_range(p.interval_s[0]..=p.interval_s[1]);
                if t >= duration_s {
                    break;
                }
                d.payloads.push((t, r.random_range(p.mass_kg[0]..=p.mass_kg[1])));
            }
        }
        d
    }

    /// Horizontal push force on the trunk at time t, N.
    pub fn push_at(&self, t: f64) -> [f64; 2] {
        self.pushes.iter().find(|p| p[0] <= t && t < p[1]).map(|p| [p[2], p[3]]).unwrap_or([0.0, 0.0])
    }

    /// Extra payload at time t (the latest step at or before t), or `base` before the first step.
    pub fn payload_at(&self, t: f64, base: f64) -> f64 {
        self.payloads.iter().take_while(|(s, _)| *s <= t).last().map(|(_, m)| *m).unwrap_or(base)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_are_in_range_and_spaced() {
        let (p, m) = (Pushes::default(), PayloadSteps::default());
        p.validate().unwrap();
        m.validate().unwrap();
        let d = Disturbances::draw(Some(&p), Some(&m), 3, 3.0, 300.0);
        assert!(d.pushes.len() >= 300 / 10 - 1 && d.pushes.len() <= 300 / 4);
        for w in d.pushes.windows(2) {
            assert!(w[1][0] - w[0][0] >= 4.0 - 1e-9);
        }
        for q in &d.pushes {
            let f = q[2].hypot(q[3]);
            assert!((1.0..=3.0 + 1e-9).contains(&f));
        }
        assert_eq!(d.push_at(1.0), [0.0, 0.0]);
        assert_eq!(d.payload_at(1.0, 0.2), 0.2);
        assert!(d.payloads.iter().all(|(_, kg)| (0.0..=0.5).contains(kg)));
        assert!(Pushes { duration_s: 0.0, ..p }.validate().unwrap_err().to_string().contains("pushes.duration_s"));
    }
}
