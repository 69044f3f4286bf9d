//! Harder conditions, all off by default: they make the trot less periodic or the sensing less
//! clean, so that the benchmark can separate models a clean periodic trot cannot
//! (docs/robot.md §5–7).
//!
//! - Torque sensor noise: each recorded torque sample gets independent Gaussian noise with
//!   standard deviation σ = torque_noise_pct / 100 · servo.stall_torque_nm (the servo's full
//!   scale). Only the recording is noisy; the robot is driven by its clean motors.
//! - Gait-frequency and speed changes: the run is cut into segments of `change_interval_s`; each
//!   segment after the first draws a frequency factor uniform in [1 − freq_change, 1 + freq_change]
//!   and a target-speed factor uniform in [1 − speed_change, 1 + speed_change]; factors move from
//!   one segment's value to the next with a cosine blend over the first min(2 s, interval/2) of
//!   the segment. The first segment (warm-up included) runs at factor 1.
//! - Payload: extra mass on the trunk, kg (rapier scales the trunk's inertia with it).
//! - Ground friction: replaces `SimParams::ground_friction` (the contact uses the smaller of
//!   foot and ground coefficients).
//! - Command schedule (commands.rs), friction patches (ground.rs), pushes and payload steps
//!   (disturbances.rs): the realistic conditions of docs/robot.md §5–6.

use std::f64::consts::PI;

use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::validate;
use super::commands::CommandParams;
use super::disturbances::{PayloadSteps, Pushes};
use super::ground::FrictionPatches;
use crate::seed::{rng_sub, Purpose};

/// Sub-stream of `Purpose::Sim` used for the frequency/speed schedule (the torque noise uses
/// the main `Purpose::Sim` stream).
pub const SCHEDULE_STREAM: u64 = 1;

/// The harder-condition settings; the default is the clean trot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Conditions {
    /// Torque noise std in % of the servo's full scale (default 0 %, range [0, 100]).
    pub torque_noise_pct: f64,
    /// Relative gait-frequency change per segment (default 0, range [0, 0.5]).
    pub freq_change: f64,
    /// Relative target-speed change per segment (default 0, range [0, 0.9]).
    pub speed_change: f64,
    /// Segment length of the frequency/speed schedule (default 10 s, range [1, 10⁴] s).
    pub change_interval_s: f64,
    /// Extra trunk payload (default 0 kg, range [0, 2] kg).
    pub payload_kg: f64,
    /// Ground friction override (default none = `SimParams::ground_friction`, range [0.05, 10]).
    pub ground_friction: Option<f64>,
    /// Command schedule (default none: the constant trot of `SimParams`).
    pub commands: Option<CommandParams>,
    /// Friction patches (default none: uniform friction).
    pub friction_patches: Option<FrictionPatches>,
    /// Random pushes on the trunk (default none).
    pub pushes: Option<Pushes>,
    /// Random payload steps (default none).
    pub payload_steps: Option<PayloadSteps>,
}

impl Default for Conditions {
    fn default() -> Self {
        Conditions {
            torque_noise_pct: 0.0,
            freq_change: 0.0,
            speed_change: 0.0,
            change_interval_s: 10.0,
            payload_kg: 0.0,
            ground_friction: None,
            commands: None,
            friction_patches: None,
            pushes: None,
            payload_steps: None,
        }
    }
}

impl Conditions {
    /// Check every setting; the error names it and its range.
    pub fn validate(&self) -> Result<()> {
        validate::in_range("torque_noise_pct", self.torque_noise_pct, 0.0, 100.0)?;
        validate::in_range("freq_change", self.freq_change, 0.0, 0.5)?;
        validate::in_range("speed_change", self.speed_change, 0.0, 0.9)?;
        validate::in_range("change_interval_s", self.change_interval_s, 1.0, 1e4)?;
        validate::in_range("payload_kg", self.payload_kg, 0.0, 2.0)?;
        if let Some(mu) = self.ground_friction {
            validate::in_range("ground_friction", mu, 0.05, 10.0)?;
        }
        if let Some(c) = &self.commands {
            c.validate()?;
        }
        if let Some(f) = &self.friction_patches {
            f.validate()?;
        }
        if let Some(p) = &self.pushes {
            p.validate()?;
        }
        if let Some(p) = &self.payload_steps {
            p.validate()?;
        }
        Ok(())
    }

    /// True when every condition is off.
    pub fn is_clean(&self) -> bool {
        self.torque_noise_pct == 0.0
            && self.freq_change == 0.0
            && self.speed_change == 0.0
            && self.payload_kg == 0.0
            && self.ground_friction.is_none()
            && self.commands.is_none()
            && self.friction_patches.is_none()
            && self.pushes.is_none()
            && self.payload_steps.is_none()
    }
}

/// The frequency and speed factors over time, drawn once before the run.
#[derive(Debug, Clone)]
pub struct Schedule {
    interval: f64,
    blend: f64,
    /// (frequency factor, speed factor) per segment.
    segments: Vec<(f64, f64)>,
}

impl Schedule {
    /// Draw the schedule for a run of `duration_s` simulated seconds.
    pub fn new(c: &Conditions, seed: u64, duration_s: f64) -> Self {
        let n = (duration_s / c.change_interval_s).ceil().max(0.0) as usize + 2;
        let mut r = rng_sub(seed, Purpose::Sim, SCHEDULE_STREAM);
        let mut segments = Vec::with_capacity(n);
        segments.push((1.0, 1.0));
        for _ in 1..n {
            let f = if c.freq_change > 0.0 { 1.0 + r.random_range(-c.freq_change..=c.freq_change) } else { 1.0 };
            let v = if c.speed_change > 0.0 { 1.0 + r.random_range(-c.speed_change..=c.speed_change) } else { 1.0 };
            segments.push((f, v));
        }
        Schedule { interval: c.change_interval_s, blend: (c.change_interval_s / 2.0).min(2.0), segments }
    }

    /// (frequency factor, speed factor) at time t.
    pub fn at(&self, t: f64) -> (f64, f64) {
        let i = ((t / self.interval).floor().max(0.0) as usize).min(self.segments.len() - 1);
        let cur = self.segments[i];
        if i == 0 {
            return cur;
        }
        let prev = self.segments[i - 1];
        let x = ((t - i as f64 * self.interval) / self.blend).clamp(0.0, 1.0);
        let w = 0.5 - 0.5 * (PI * x).cos();
        (prev.0 + w * (cur.0 - prev.0), prev.1 + w * (cur.1 - prev.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clean_schedule_is_constant_and_changes_stay_in_range() {
        let c = Conditions::default();
        c.validate().unwrap();
        let s = Schedule::new(&c, 7, 100.0);
        assert!((0..1000).all(|k| s.at(k as f64 * 0.1) == (1.0, 1.0)));
        let c = Conditions { freq_change: 0.2, speed_change: 0.5, change_interval_s: 5.0, ..c };
        let s = Schedule::new(&c, 7, 100.0);
        let vals: Vec<(f64, f64)> = (0..1000).map(|k| s.at(k as f64 * 0.1)).collect();
        assert!(vals.iter().all(|(f, v)| (0.8..=1.2).contains(f) && (0.5..=1.5).contains(v)));
        assert!(vals.iter().any(|(f, _)| (f - 1.0).abs() > 0.02), "the frequency does change");
        let steps = vals.windows(2).map(|w| (w[1].0 - w[0].0).abs()).fold(0.0, f64::max);
        assert!(steps < 0.05, "transitions are smooth: {steps}");
        assert!(Conditions { payload_kg: -1.0, ..Conditions::default() }.validate().unwrap_err().to_string().contains("payload_kg"));
    }
}
