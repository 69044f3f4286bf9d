//! The open-loop trot: one phase oscillator mapped to the 12 joint targets, with an amplitude
//! ramp-in and slow speed and heading trims (robot.md "Gait").
//!
//! ```text
//! φ̇ = 2π f(t)                                         (f = gait_frequency_hz × schedule factor)
//! a(t) = 0 while standing, then a smoothstep from 0 to 1 over ramp_s
//! hip1_l = c₁
//! hip2_l = a · s · (1 ± d) · A₂ · sin(φ + ψ_l)          (+ for left legs, − for right legs)
//! knee_l = −a · A₃ · cos(φ + ψ_l)
//! ```
//!
//! ψ = 0 for FR and HL, π for HR and FL: a trot (diagonal partners in phase, pairs 180°
//! apart). Joint angles are offsets from the nominal pose (robot.rs); +hip2 swings the foot
//! backwards and +knee bends the knee, so the knee is extended (foot low, stance) while hip2
//! sweeps the foot backwards (cos > 0) and bent (swing) while it comes forward: the robot walks
//! towards +x. Every target is slew-limited to the servo's no-load speed.
//!
//! Trims (documented controller, slow compared with the 0.75 s gait cycle):
//! - speed: v̄ is the forward trunk speed (along the ground's x direction) low-passed with time
//!   constant τ; after the ramp the stride scale s integrates ṡ = k_v (v* − v̄), clamped to
//!   `stride_scale_range`.
//! - heading: with yaw ψ and lateral offset y, the heading error e = ψ + y / 0.5 m is turned into
//!   a left/right stride difference d = clamp(k_h e, ±heading_trim_max): a robot yawed to the
//!   left (e > 0) lengthens its left strides and turns back right.

use std::f64::consts::{PI, TAU};

use super::params::SimParams;

/// Lateral distance that gives a heading correction of 1 rad, m.
pub const LATERAL_TRIM_M: f64 = 0.5;

/// Phase offsets of the legs in data order FR, HR, FL, HL.
pub const LEG_PHASE: [f64; 4] = [0.0, PI, PI, 0.0];

/// What the gait needs to know about the trunk each step.
#[derive(Debug, Clone, Copy, Default)]
pub struct TrunkFeedback {
    /// Forward speed along the ground's walking direction, m/s.
    pub forward_speed: f64,
    /// Yaw (heading) of the trunk's x axis about world z, rad.
    pub yaw: f64,
    /// Lateral (world y) position, m.
    pub lateral: f64,
}

/// The oscillator and trim state.
#[derive(Debug, Clone)]
pub struct Gait {
    phase: f64,
    speed_lp: f64,
    stride: f64,
    diff: f64,
    targets: [f64; 12],
}

impl Gait {
    /// A gait at phase 0, stride scale 1, all targets 0 (nominal pose).
    pub fn new(p: &SimParams) -> Self {
        let mut targets = [0.0; 12];
        for l in 0..4 {
            targets[3 * l] = p.hip1_command_rad;
        }
        Gait { phase: 0.0, speed_lp: 0.0, stride: 1.0, diff: 0.0, targets }
    }

    /// Current joint targets, data order (leg-major: FR h1, h2, k, HR …), rad.
    pub fn targets(&self) -> &[f64; 12] {
        &self.targets
    }

    /// The current stride scale s of the speed trim.
    pub fn stride_scale(&self) -> f64 {
        self.stride
    }

    /// Amplitude envelope at time t (0 while standing, smoothstep over the ramp, then 1).
    pub fn envelope(p: &SimParams, t: f64) -> f64 {
        if t <= p.stand_s {
            return 0.0;
        }
        if p.ramp_s <= 0.0 {
            return 1.0;
        }
        let x = ((t - p.stand_s) / p.ramp_s).clamp(0.0, 1.0);
        x * x * (3.0 - 2.0 * x)
    }

    /// Advance by one physics step `dt` at time `t` (end of the step), with frequency and
    /// target-speed factors from the condition schedule, and update the targets.
    pub fn step(&mut self, p: &SimParams, t: f64, dt: f64, freq_factor: f64, speed_factor: f64, fb: TrunkFeedback) {
        let a = Self::envelope(p, t);
        if a > 0.0 {
            self.phase = (self.phase + TAU * p.gait_frequency_hz * freq_factor * dt) % TAU;
        }
        self.speed_lp += (fb.forward_speed - self.speed_lp) * (dt / p.speed_trim_tau_s).min(1.0);
        if a >= 1.0 {
            let target = p.target_speed_m_s * speed_factor;
            let [lo, hi] = p.stride_scale_range;
            self.stride = (self.stride + p.speed_trim_gain * (target - self.speed_lp) * dt).clamp(lo, hi);
            let e = fb.yaw + fb.lateral / LATERAL_TRIM_M;
            self.diff = (p.heading_trim_gain * e).clamp(-p.heading_trim_max, p.heading_trim_max);
        }
        let max_change = p.servo_max_speed_rad_s * dt;
        for (l, psi) in LEG_PHASE.iter().enumerate() {
            let left = l >= 2;
            let side = if left { 1.0 + self.diff } else { 1.0 - self.diff };
            let ph = self.phase + psi;
            let want = [
                p.hip1_command_rad,
                a * self.stride * side * p.hip2_amplitude_rad * ph.sin(),
                -a * p.knee_amplitude_rad * ph.cos(),
            ];
            for (j, w) in want.iter().enumerate() {
                let cur = &mut self.targets[3 * l + j];
                *cur += (w - *cur).clamp(-max_change, max_change);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trot_phases_and_ramp() {
        let p = SimParams { speed_trim_gain: 0.0, heading_trim_gain: 0.0, ..SimParams::default() };
        let mut g = Gait::new(&p);
        let dt = 0.001;
        let mut t = 0.0;
        while t < p.stand_s {
            t += dt;
            g.step(&p, t, dt, 1.0, 1.0, TrunkFeedback::default());
        }
        assert!(g.targets().iter().all(|v| v.abs() < 1e-12), "standing still before the ramp");
        for _ in 0..3000 {
            t += dt;
            g.step(&p, t, dt, 1.0, 1.0, TrunkFeedback::default());
            let tg = g.targets();
            // diagonal partners equal, lateral neighbours opposite
            assert!((tg[1] - tg[10]).abs() < 1e-12 && (tg[4] - tg[7]).abs() < 1e-12);
            assert!((tg[1] + tg[7]).abs() < 1e-9 && (tg[2] + tg[8]).abs() < 1e-9);
        }
        let amp = g.targets()[1].hypot(g.targets()[2] * p.hip2_amplitude_rad / p.knee_amplitude_rad);
        assert!((amp - p.hip2_amplitude_rad).abs() < 1e-6, "full amplitude after the ramp: {amp}");
    }
}
