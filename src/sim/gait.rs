//! The trot: one phase oscillator, a stance/swing foot trajectory per leg, inverse kinematics
//! to the 12 joint targets, an amplitude ramp-in and slow speed and heading trims
//! (docs/robot.md §5 Gait and commands; the joint angles follow from kinematics.rs).
//!
//! ```text
//! φ̇ = f(t)                                  (cycles/s; f = commanded frequency × schedule factor)
//! θ_l = frac(φ + ψ_l)                       leg phase; ψ = 0 for FR, HL and ½ for HR, FL
//! a(t) = A(t) · (0 while standing, then a smoothstep from 0 to 1 over ramp_s); A = commanded amplitude
//! S_l = a · s · (1 ± d) · v* / f · β        stride length (+ left, − right); β = commanded duty
//! stance θ < β:  x = S/2 − S·θ/β,  z = 0                      (foot sweeps back on the ground)
//! swing  θ ≥ β:  u = (θ−β)/(1−β),  x = −S/2 + S·(u − sin(2πu)/2π),  z = a·H·sin(πu)
//! (q₂, q₃) = IK(x, −h + z)                  hip1 = c₁ (constant)
//! ```
//!
//! The swing height sin(πu) has a non-zero slope at both ends: the foot leaves the ground and
//! comes down at a vertical speed πH/T_swing (≈ 0.2 m/s), so that touch-downs are impacts.
//!
//! Diagonal partners share a phase and the pairs are half a cycle apart: a trot, with both
//! pairs on the ground for (2β − 1) of the cycle. In stance every foot moves backwards at
//! S/(βT) = v*·s·(1 ± d) relative to its hip, so the trunk walks forward at about v* without
//! the feet slipping; in swing the knee folds (the IK shortens the leg by z, clearance H) and
//! hip2 brings the foot forward with zero horizontal velocity relative to the hip at lift-off and
//! touch-down (the cycloid). Every target is slew-limited to the servo's no-load speed.
//!
//! Trims (documented controller, slower than the 0.53 s gait cycle):
//! - pitch: the trunk pitch low-passed with τ_p = 0.5 s, p̄, shifts every foot target forward by
//!   Δx = k_p · h · sin p̄ (nose down → feet forward), so that on a slope the legs stand closer
//!   to the vertical and the trunk does not pitch into the slope; k_p = `pitch_compensation`.
//! - support centring (while walking): the ground's slope along the trunk, ĝ, is estimated from
//!   the stance feet — for the diagonal pair in mid-stance, leg kinematics of the encoder angles
//!   give the vector d from the hind to the front foot in the trunk frame, the IMU's roll and
//!   pitch give its world rise d_z, and ĝ low-passes d_z/d_x (τ = 1 s; the two diagonals'
//!   cross-slope parts cancel). The trunk's pitch relative to the ground, p_r = p̄ + atan ĝ,
//!   drives an integral shift of every foot target, ċ = h·sin(p_r)/τ_c (|c| ≤ 2 cm,
//!   τ_c = `support_centring_tau_s`): a trunk that tips nose-up moves its feet back under the
//!   COM until its mean pitch is the ground's. Without it the trot tipped backwards about each
//!   diagonal support line (≈ 2° per stance, the support line ahead of the COM because the feet
//!   lag their sweeping targets), so the hind swing foot landed early and the front one late.
//! - speed: v̄ is the forward trunk speed (along the ground's walking direction) low-passed with
//!   time constant τ; after the ramp the stride scale s integrates ṡ = k_v (v* − v̄) / v*,
//!   clamped to `stride_scale_range`.
//! - heading: with yaw ψ, yaw rate ω, lateral offset y and the commanded heading ψ_r and turn
//!   rate ω_r, the heading error e = (ψ − ψ_r) + y / L + k_ω (ω − ω_r) (L = 0.5 m for the
//!   constant trot, `commands.lateral_trim_m` under a command schedule) is turned into a
//!   left/right stride difference d = clamp(k_h e, ±heading_trim_max): a robot yawed to the
//!   left of its command (e > 0) lengthens its left strides and turns back right.

use std::f64::consts::{PI, TAU};

use super::commands::Command;
use super::kinematics::LegGeometry;
use super::params::SimParams;

/// Lateral distance that gives a heading correction of 1 rad, m.
pub const LATERAL_TRIM_M: f64 = 0.5;

/// Time constant of the low-passed pitch of the pitch trim, s.
pub const PITCH_TAU_S: f64 = 0.5;

/// Phase offsets of the legs in data order FR, HR, FL, HL, in cycles.
pub const LEG_PHASE: [f64; 4] = [0.0, 0.5, 0.5, 0.0];

/// The part of the stance phase (fractions of β) in which the terrain estimate reads a diagonal
/// pair's feet: away from touch-down and lift-off, where a foot may not bear load yet.
pub const STANCE_READ_WINDOW: [f64; 2] = [0.2, 0.8];

/// Time constant of the low-passed terrain slope estimate, s.
pub const TERRAIN_TAU_S: f64 = 1.0;

/// Largest support-centring shift, m.
pub const CENTRING_MAX_M: f64 = 0.02;

/// What the gait needs to know about the trunk each step.
#[derive(Debug, Clone, Copy, Default)]
pub struct TrunkFeedback {
    /// Forward speed along the ground's walking direction, m/s.
    pub forward_speed: f64,
    /// Yaw (heading) of the trunk's x axis about world z, rad.
    pub yaw: f64,
    /// Yaw rate about world z, rad/s.
    pub yaw_rate: f64,
    /// Lateral (world y) position, m.
    pub lateral: f64,
    /// Trunk pitch (nose down positive, ZYX), rad.
    pub pitch: f64,
    /// Trunk roll (ZYX), rad.
    pub roll: f64,
    /// The 12 joint angles as the servos' encoders read them in the last step, data order, rad.
    pub joint_angles: [f64; 12],
}

/// The foot target of a leg at phase θ (cycles, in [0, 1)) relative to its nominal point:
/// (forward x, up z), m, for stride `stride` and clearance `height`.
pub fn foot_offset(theta: f64, duty: f64, stride: f64, height: f64) -> (f64, f64) {
    if theta < duty {
        (stride * (0.5 - theta / duty), 0.0)
    } else {
        let u = (theta - duty) / (1.0 - duty);
        (stride * (-0.5 + u - (TAU * u).sin() / TAU), height * (PI * u).sin())
    }
}

/// The oscillator and trim state.
#[derive(Debug, Clone)]
pub struct Gait {
    geom: LegGeometry,
    phase: f64,
    speed_lp: f64,
    pitch_lp: f64,
    stride: f64,
    diff: f64,
    terrain_slope: f64,
    centring: f64,
    targets: [f64; 12],
}

impl Gait {
    /// A gait at phase 0, stride scale 1, all targets 0 (nominal pose).
    pub fn new(p: &SimParams) -> Self {
        let mut targets = [0.0; 12];
        for l in 0..4 {
            targets[3 * l] = p.hip1_command_rad;
        }
        Gait { geom: LegGeometry::new(p), phase: 0.0, speed_lp: 0.0, pitch_lp: 0.0, stride: 1.0, diff: 0.0, terrain_slope: 0.0, centring: 0.0, targets }
    }

    /// Current joint targets, data order (leg-major: FR h1, h2, k, HR …), rad.
    pub fn targets(&self) -> &[f64; 12] {
        &self.targets
    }

    /// The current stride scale s of the speed trim.
    pub fn stride_scale(&self) -> f64 {
        self.stride
    }

    /// The current left/right stride difference d of the heading trim.
    pub fn stride_difference(&self) -> f64 {
        self.diff
    }

    /// The support-centring shift c of every foot target (forward positive), m.
    pub fn centring(&self) -> f64 {
        self.centring
    }

    /// The low-passed terrain slope along the trunk's x axis (rise per metre forward).
    pub fn terrain_slope(&self) -> f64 {
        self.terrain_slope
    }

    /// The slope of the ground along the trunk's x axis under a diagonal stance pair (rise per
    /// metre forward, from the hind foot to the front foot), from the measured joint angles
    /// (leg kinematics in the trunk frame) and the trunk's roll and pitch (an IMU), or `None`
    /// unless exactly one diagonal pair is in mid-stance.
    pub fn stance_slope(&self, p: &SimParams, duty: f64, fb: &TrunkFeedback) -> Option<f64> {
        let mid = |l: usize| {
            let th = self.leg_phase(l);
            th > STANCE_READ_WINDOW[0] * duty && th < STANCE_READ_WINDOW[1] * duty
        };
        let pairs = [(0usize, 3usize), (2, 1)]; // (front, hind): FR–HL, FL–HR
        let mut found = pairs.iter().copied().filter(|&(f, h)| mid(f) && mid(h));
        let (f, h) = found.next()?;
        if found.next().is_some() {
            return None;
        }
        // foot position in the trunk frame (x forward, y left, z up), hip1 at (±hip_x, ±hip_y, 0)
        let foot = |l: usize| {
            let (x, z) = self.geom.forward(fb.joint_angles[3 * l + 1], fb.joint_angles[3 * l + 2]);
            let (sx, sy) = (if l.is_multiple_of(2) { 1.0 } else { -1.0 }, if l >= 2 { 1.0 } else { -1.0 });
            [sx * p.hip_x_m + x, sy * (p.hip_y_m + p.hip_lateral_offset_m), -p.hip_offset_m + z]
        };
        let (a, b) = (foot(f), foot(h));
        let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        // world z of a trunk-frame vector (ZYX roll φ, pitch θ with θ > 0 nose down)
        let (sp, cp) = fb.pitch.sin_cos();
        let (sr, cr) = fb.roll.sin_cos();
        let dz = -sp * d[0] + cp * sr * d[1] + cp * cr * d[2];
        // the lateral part of the diagonal sees the ground's cross slope, not its pitch: the two
        // diagonals' lateral parts have opposite signs and cancel in the low-passed mean
        Some(dz / d[0])
    }

    /// Phase of leg `l` in cycles, [0, 1).
    pub fn leg_phase(&self, l: usize) -> f64 {
        (self.phase + LEG_PHASE[l]).fract()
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

    /// The constant command of `p` (the paper-like trot).
    pub fn constant_command(p: &SimParams) -> Command {
        Command {
            speed_m_s: p.target_speed_m_s,
            frequency_hz: p.gait_frequency_hz,
            duty: p.duty_factor,
            heading_rad: 0.0,
            turn_rate_rad_s: 0.0,
            amplitude: 1.0,
        }
    }

    /// Advance by one physics step `dt` at time `t` (end of the step) under command `cmd`, with
    /// frequency and target-speed factors from the condition schedule and lateral trim length
    /// `lateral_m`, and update the targets.
    #[allow(clippy::too_many_arguments)]
    pub fn step(&mut self, p: &SimParams, t: f64, dt: f64, cmd: &Command, freq_factor: f64, speed_factor: f64, lateral_m: f64, fb: TrunkFeedback) {
        let env = Self::envelope(p, t);
        let a = env * cmd.amplitude;
        let f = cmd.frequency_hz * freq_factor;
        if env > 0.0 {
            self.phase = (self.phase + f * dt).fract();
        }
        let duty = cmd.duty;
        let target = cmd.speed_m_s * speed_factor;
        self.speed_lp += (fb.forward_speed - self.speed_lp) * (dt / p.speed_trim_tau_s).min(1.0);
        self.pitch_lp += (fb.pitch - self.pitch_lp) * (dt / PITCH_TAU_S).min(1.0);
        let height = a * p.swing_height_m;
        if env >= 1.0 && cmd.amplitude > 0.5 {
            if target > 0.0 {
                let [lo, hi] = p.stride_scale_range;
                self.stride = (self.stride + p.speed_trim_gain * (target - self.speed_lp) / target * dt).clamp(lo, hi);
            }
            let e = (fb.yaw - cmd.heading_rad) + fb.lateral / lateral_m + p.yaw_rate_gain_s * (fb.yaw_rate - cmd.turn_rate_rad_s);
            self.diff = (p.heading_trim_gain * e).clamp(-p.heading_trim_max, p.heading_trim_max);
            // only while walking: the estimate needs the diagonal pairs to alternate
            if p.support_centring_tau_s > 0.0 && target > 0.0 && height > 0.0 {
                if let Some(slope) = self.stance_slope(p, duty, &fb) {
                    self.terrain_slope += (slope - self.terrain_slope) * (dt / TERRAIN_TAU_S).min(1.0);
                }
                // pitch relative to the ground (nose down positive): world pitch minus the ground's
                let relative = self.pitch_lp + self.terrain_slope.atan();
                self.centring = (self.centring + self.geom.depth() * relative.sin() * dt / p.support_centring_tau_s).clamp(-CENTRING_MAX_M, CENTRING_MAX_M);
            }
        }
        let base = a * self.stride * target / f * duty;
        let depth = self.geom.depth();
        let shift = p.pitch_compensation * depth * self.pitch_lp.sin() + self.centring;
        let max_change = p.servo.no_load_speed_rad_s * dt;
        for l in 0..4 {
            let side = if l >= 2 { 1.0 + self.diff } else { 1.0 - self.diff };
            let (x, z) = foot_offset(self.leg_phase(l), duty, base * side, height);
            let (q2, q3) = self.geom.inverse(x + shift, -depth + z);
            for (j, w) in [p.hip1_command_rad, q2, q3].iter().enumerate() {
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
    fn foot_trajectory_is_continuous_and_lifts_only_in_swing() {
        let (duty, s, h) = (0.6, 0.04, 0.015);
        let n = 10_000;
        let mut prev = foot_offset(0.0, duty, s, h);
        let mut top: f64 = 0.0;
        for i in 1..=n {
            let th = (i as f64 / n as f64).min(1.0 - 1e-12);
            let (x, z) = foot_offset(th, duty, s, h);
            assert!((x - prev.0).abs() < 1e-4 && (z - prev.1).abs() < 1e-4, "continuous at θ = {th}");
            if th < duty {
                assert_eq!(z, 0.0);
            }
            top = top.max(z);
            prev = (x, z);
        }
        assert!((top - h).abs() < 1e-6, "clearance {top}");
        assert!((foot_offset(0.0, duty, s, h).0 - s / 2.0).abs() < 1e-12);
        assert!((foot_offset(duty, duty, s, h).0 + s / 2.0).abs() < 1e-12);
    }

    #[test]
    fn trot_phases_and_ramp() {
        let p = SimParams { speed_trim_gain: 0.0, heading_trim_gain: 0.0, ..SimParams::default() };
        let cmd = Gait::constant_command(&p);
        let mut g = Gait::new(&p);
        let dt = 0.001;
        let mut t = 0.0;
        while t < p.stand_s {
            t += dt;
            g.step(&p, t, dt, &cmd, 1.0, 1.0, LATERAL_TRIM_M, TrunkFeedback::default());
        }
        assert!(g.targets().iter().all(|v| v.abs() < 1e-9), "standing still before the ramp");
        let mut knee_range = [f64::MAX, f64::MIN];
        for _ in 0..3000 {
            t += dt;
            g.step(&p, t, dt, &cmd, 1.0, 1.0, LATERAL_TRIM_M, TrunkFeedback::default());
            let tg = g.targets();
            // diagonal partners equal (FR = HL, HR = FL)
            assert!((tg[1] - tg[10]).abs() < 1e-9 && (tg[4] - tg[7]).abs() < 1e-9);
            assert!((tg[2] - tg[11]).abs() < 1e-9 && (tg[5] - tg[8]).abs() < 1e-9);
            knee_range = [knee_range[0].min(tg[2]), knee_range[1].max(tg[2])];
        }
        // The knee only bends (swing), never straightens past the nominal pose by much.
        assert!(knee_range[1] > 0.1, "knee flexes in swing: {knee_range:?}");
        assert!(g.leg_phase(0) != g.leg_phase(1));
        assert!(((g.leg_phase(0) - g.leg_phase(1)).rem_euclid(1.0) - 0.5).abs() < 1e-9);
    }
}
