//! The operator's command schedule: what the robot is told to do over a run, drawn from the
//! seed (docs/robot.md §5 Gait and commands). Off by default (the paper-like constant trot).
//!
//! ```text
//! segments k = 1, 2, …  of length T_k ~ U[segment_s]          (segment 0: warm-up, constant)
//! each draws: stop with probability p_stop (amplitude 0: the robot stands, the oscillator runs on),
//!             else speed v_k ~ U[speed], frequency f_k ~ U[frequency], duty β_k ~ U[duty];
//!             heading ψ_k ~ U[−ψ_max, ψ_max]
//! within segment k every command moves from segment k−1's value to k's with the cosine blend
//!     w(t) = ½ − ½ cos(π · min(1, (t − t_k)/blend_s))
//! turn rate = dψ/dt = (ψ_k − ψ_{k−1}) · w′(t)
//! ```
//!
//! The frequency changes continuously and segment lengths are random, so no gait period repeats
//! in sample space; a bounded heading keeps the robot on the ground patch it walks on.

use std::f64::consts::PI;

use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::validate as check;
use crate::seed::{rng_sub, Purpose};

/// Sub-stream of `Purpose::Sim` used by the command schedule.
pub const COMMAND_STREAM: u64 = 2;

/// Ranges of the command schedule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CommandParams {
    /// Segment length range (default [2, 6] s).
    pub segment_s: [f64; 2],
    /// Blend time from one segment's command to the next (default 1.0 s, ≤ the shortest segment).
    pub blend_s: f64,
    /// Target forward speed range (default [0.03, 0.12] m/s).
    pub speed_m_s: [f64; 2],
    /// Gait frequency range (default [1.6, 2.2] Hz: the range this model trots cleanly in).
    pub frequency_hz: [f64; 2],
    /// Duty factor range (default [0.5, 0.62]).
    pub duty: [f64; 2],
    /// Largest commanded heading from the walking direction, ψ_max (default 0.4 rad).
    pub heading_max_rad: f64,
    /// Probability that a segment is a stop (default 0.1).
    pub stop_probability: f64,
    /// Lateral offset that the heading trim turns into 1 rad of heading correction under a
    /// schedule, L (default 5 m: weak, it only keeps the robot on its ground patch).
    pub lateral_trim_m: f64,
}

impl Default for CommandParams {
    fn default() -> Self {
        CommandParams {
            segment_s: [2.0, 6.0],
            blend_s: 1.0,
            speed_m_s: [0.03, 0.12],
            frequency_hz: [1.6, 2.2],
            duty: [0.5, 0.62],
            heading_max_rad: 0.4,
            stop_probability: 0.1,
            lateral_trim_m: 5.0,
        }
    }
}

fn range(name: &str, [lo, hi]: [f64; 2], min: f64, max: f64) -> Result<()> {
    if !(lo.is_finite() && hi.is_finite() && min <= lo && lo <= hi && hi <= max) {
        return Err(Error::param(name, format!("[{lo}, {hi}]"), &format!("[lo, hi] with {min} ≤ lo ≤ hi ≤ {max}")));
    }
    Ok(())
}

impl CommandParams {
    /// Check every range; the error names it.
    pub fn validate(&self) -> Result<()> {
        range("commands.segment_s", self.segment_s, 0.5, 1e4)?;
        check::in_range("commands.blend_s", self.blend_s, 0.0, self.segment_s[0])?;
        range("commands.speed_m_s", self.speed_m_s, 0.0, 0.3)?;
        range("commands.frequency_hz", self.frequency_hz, 0.5, 4.0)?;
        range("commands.duty", self.duty, 0.5, 0.9)?;
        check::in_range("commands.heading_max_rad", self.heading_max_rad, 0.0, 1.5)?;
        check::in_range("commands.stop_probability", self.stop_probability, 0.0, 1.0)?;
        check::in_range("commands.lateral_trim_m", self.lateral_trim_m, 0.1, 1e3)?;
        Ok(())
    }
}

/// What the gait is told at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Target forward speed, m/s.
    pub speed_m_s: f64,
    /// Gait frequency, Hz.
    pub frequency_hz: f64,
    /// Duty factor β.
    pub duty: f64,
    /// Heading reference ψ_ref from the walking direction, rad.
    pub heading_rad: f64,
    /// Turn rate dψ_ref/dt, rad/s.
    pub turn_rate_rad_s: f64,
    /// Gait amplitude factor, 0 (standing) to 1 (walking).
    pub amplitude: f64,
}

#[derive(Debug, Clone, Copy)]
struct Segment {
    start: f64,
    speed: f64,
    freq: f64,
    duty: f64,
    heading: f64,
    amplitude: f64,
}

/// The drawn schedule, or the constant command of the paper-like trot.
#[derive(Debug, Clone)]
pub struct CommandSchedule {
    blend: f64,
    segments: Vec<Segment>,
}

impl CommandSchedule {
    /// The constant command (`speed`, `freq`, `duty`, straight ahead) for the whole run.
    pub fn constant(speed: f64, freq: f64, duty: f64) -> Self {
        CommandSchedule { blend: 0.0, segments: vec![Segment { start: 0.0, speed, freq, duty, heading: 0.0, amplitude: 1.0 }] }
    }

    /// Draw a schedule for `duration_s`; segment 0 (from t = 0 to `first_change_s`) walks at
    /// `first` = (speed, frequency, duty), straight ahead.
    pub fn draw(c: &CommandParams, seed: u64, duration_s: f64, first_change_s: f64, first: (f64, f64, f64)) -> Self {
        let mut r = rng_sub(seed, Purpose::Sim, COMMAND_STREAM);
        let mut u = |[lo, hi]: [f64; 2]| if hi > lo { r.random_range(lo..=hi) } else { lo };
        let mut segments = vec![Segment { start: 0.0, speed: first.0, freq: first.1, duty: first.2, heading: 0.0, amplitude: 1.0 }];
        let mut t = first_change_s;
        while t < duration_s + c.segment_s[1] {
            let stop = u([0.0, 1.0]) < c.stop_probability;
            let (speed, freq, duty) = (u(c.speed_m_s), u(c.frequency_hz), u(c.duty));
            let heading = u([-c.heading_max_rad, c.heading_max_rad]);
            let prev = segments[segments.len() - 1];
            segments.push(if stop {
                Segment { start: t, amplitude: 0.0, heading, ..prev }
            } else {
                Segment { start: t, speed, freq, duty, heading, amplitude: 1.0 }
            });
            t += u(c.segment_s);
        }
        CommandSchedule { blend: c.blend_s, segments }
    }

    /// The command at time t.
    pub fn at(&self, t: f64) -> Command {
        let i = self.segments.partition_point(|s| s.start <= t).max(1) - 1;
        let cur = self.segments[i];
        let prev = if i == 0 { cur } else { self.segments[i - 1] };
        let (w, dw) = if self.blend <= 0.0 || i == 0 {
            (1.0, 0.0)
        } else {
            let x = ((t - cur.start) / self.blend).clamp(0.0, 1.0);
            let dw = if x < 1.0 { 0.5 * PI * (PI * x).sin() / self.blend } else { 0.0 };
            (0.5 - 0.5 * (PI * x).cos(), dw)
        };
        let mix = |a: f64, b: f64| a + w * (b - a);
        Command {
            speed_m_s: mix(prev.speed, cur.speed),
            frequency_hz: mix(prev.freq, cur.freq),
            duty: mix(prev.duty, cur.duty),
            heading_rad: mix(prev.heading, cur.heading),
            turn_rate_rad_s: dw * (cur.heading - prev.heading),
            amplitude: mix(prev.amplitude, cur.amplitude),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedule_is_smooth_bounded_and_seeded() {
        let c = CommandParams::default();
        c.validate().unwrap();
        let s = CommandSchedule::draw(&c, 5, 300.0, 3.0, (0.08, 1.9, 0.5));
        let dt = 0.01;
        let cmds: Vec<Command> = (0..30_000).map(|k| s.at(k as f64 * dt)).collect();
        assert!(cmds[..300].iter().all(|m| m.frequency_hz == 1.9 && m.heading_rad == 0.0), "warm-up runs at the first command");
        for m in &cmds[300..] {
            assert!((1.6..=2.2).contains(&m.frequency_hz) || m.amplitude < 1.0, "{m:?}");
            assert!(m.heading_rad.abs() <= c.heading_max_rad + 1e-12);
        }
        // continuity, and the turn rate is the derivative of the heading
        for w in cmds.windows(2) {
            assert!((w[1].frequency_hz - w[0].frequency_hz).abs() < 0.02 && (w[1].amplitude - w[0].amplitude).abs() < 0.02);
            let num = (w[1].heading_rad - w[0].heading_rad) / dt;
            assert!((num - 0.5 * (w[0].turn_rate_rad_s + w[1].turn_rate_rad_s)).abs() < 0.01, "{num} vs {w:?}");
        }
        assert!(cmds.iter().any(|m| m.amplitude == 0.0), "300 s at p_stop 0.1 contain a stop");
        let f: Vec<f64> = cmds.iter().map(|m| m.frequency_hz).collect();
        assert!(f.iter().cloned().fold(f64::MIN, f64::max) - f.iter().cloned().fold(f64::MAX, f64::min) > 0.3);
        let other = CommandSchedule::draw(&c, 6, 300.0, 3.0, (0.08, 1.9, 0.5));
        assert!(other.at(100.0) != s.at(100.0), "the seed reaches the schedule");
        assert!(CommandParams { duty: [0.4, 0.6], ..c }.validate().unwrap_err().to_string().contains("commands.duty"));
    }
}
