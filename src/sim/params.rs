//! Every figure of the simulated robot, its servos, its feet, its gait and the integrator, in
//! one struct (docs/robot.md §1 Robot, §4 Feet and contact, §5 Gait and commands; the servo's
//! own figures are `servo::ServoParams`, §2).
//!
//! Each field says its default, its unit and where the figure comes from: a published value
//! (the Lilibot paper: Sun, Xiong, Dai, Manoonpong 2020; the XM430-W350 data sheet and
//! e-manual), a figure checked on this simulator, or "estimate" (from public parts lists and
//! photos, not published). The sidecar of every generated dataset records the whole struct.

use serde::{Deserialize, Serialize};

use super::actuator::{Actuator, Feet, TorqueReadout};
use super::servo::ServoParams;
use crate::error::{Error, Result};
use crate::validate;

/// The robot, servo, gait and integrator parameters (rapier's `IntegrationParameters` style).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimParams {
    // ── body ────────────────────────────────────────────────────────────────
    /// Trunk mass (default 1.62 kg; estimate, so that the robot weighs 2.5 kg in total).
    pub trunk_mass_kg: f64,
    /// Trunk box length × width × height (default 0.26 × 0.16 × 0.05 m; estimate from the
    /// published 30 × 17.5 × 20 cm standing size).
    pub trunk_size_m: [f64; 3],
    /// Longitudinal distance of each hip1 joint from the trunk centre (default 0.10 m; estimate).
    pub hip_x_m: f64,
    /// Lateral distance of each hip1 joint from the trunk centre (default 0.065 m; estimate).
    pub hip_y_m: f64,
    /// Vertical offset hip1 → hip2 (default 0.045 m; estimate).
    pub hip_offset_m: f64,
    /// Lateral (outward) offset hip1 → hip2, which sets the stance width (default 0.03 m, feet
    /// 0.19 m apart; estimate: Lilibot's hip2 servo sits outside the hip1 servo).
    pub hip_lateral_offset_m: f64,
    /// Femur length hip2 → knee (default 0.070 m; the lab's kinematics).
    pub femur_m: f64,
    /// Tibia length knee → foot centre (default 0.085 m; the lab's kinematics).
    pub tibia_m: f64,
    /// Hip link mass, one per leg (default 0.10 kg; estimate: the hip servos' share).
    pub hip_mass_kg: f64,
    /// Femur mass (default 0.02 kg; estimate).
    pub femur_mass_kg: f64,
    /// Tibia mass, including the knee servo (default 0.09 kg; estimate).
    pub tibia_mass_kg: f64,
    /// Foot mass, below the force sensor (default 0.01 kg; estimate).
    pub foot_mass_kg: f64,
    /// Foot sphere radius (default 0.012 m; estimate: rubber tip).
    pub foot_radius_m: f64,
    /// Radius of the link capsules (default 0.008 m, smaller than the foot; estimate).
    pub link_radius_m: f64,
    /// Foot friction coefficient (default 0.8; estimate: rubber). The contact uses the smaller
    /// of the foot's and the ground's coefficient.
    pub foot_friction: f64,
    /// Ground friction coefficient (default 0.8; estimate). `--friction` overrides it.
    pub ground_friction: f64,
    /// Nominal femur angle from the vertical, knee ahead of the hip (default 0.6 rad; estimate:
    /// gives a standing height ≈ 0.2 m with the foot straight below hip2). The tibia angle
    /// follows from "foot below hip2". Joint angle 0 of hip2 and knee is this nominal pose.
    pub nominal_femur_angle_rad: f64,

    // ── servos (Dynamixel XM430-W350-R) and feet ────────────────────────────
    /// What drives the joints (default `servo`, the XM430 model; `position_joint` is the
    /// paper's simulator's ideal joint; `actuator.rs`, docs/robot.md §8).
    pub actuator: Actuator,
    /// The 12 servos' figures (docs/robot.md §2; unused by a `position_joint` actuator).
    pub servo: ServoParams,
    /// What the torque channel records (default `present_current`; `applied` = the torque the
    /// joint applied, as CoppeliaSim's `sim.getJointForce`; `actuator.rs`, docs/robot.md §3).
    pub torque_readout: TorqueReadout,
    /// The feet (default `rubber`: the contact softness below; `rigid`: rapier's default
    /// contact; `actuator.rs`, docs/robot.md §4).
    pub feet: Feet,
    /// Natural frequency of the rubber foot's contact spring, rapier's contact softness for
    /// contacts with the fixed ground (default 40 Hz; estimate: with a quarter of the robot's
    /// mass, 0.63 kg, a stiffness of ≈ 40 kN/m, 0.15 mm of static compression; rapier's own
    /// default is 60 Hz).
    pub foot_contact_hz: f64,
    /// Damping ratio of the foot's contact spring (default 1.0: critically damped rubber,
    /// estimate; rapier's default is 10, which makes a touch-down a slow sink without impact).
    pub foot_contact_damping_ratio: f64,
    /// Cutoff of the foot force sensors' first-order low-pass, f_c (default 15 Hz; 0 = no
    /// filter, the raw per-step contact force; otherwise in [1, 1/(2·dt_s)]). 15 Hz is a
    /// published filter setting of a foot-sized 3-axis force sensor (OptoForce OMD-20 on its
    /// DAQ: 1.5, 5, 15, 50, 150 or 500 Hz at up to 1 kHz sampling; OptoForce DAQ user manual),
    /// the lowest one that passes the band a 50 ms read can represent (≤ 10 Hz, −1.6 dB at
    /// 10 Hz). The filter's first-order shape is an estimate. docs/robot.md §3, `sensors.rs`.
    pub grf_sensor_cutoff_hz: f64,

    // ── gait (open-loop trot) ───────────────────────────────────────────────
    /// Trot frequency (default 1.9 Hz, period 526.3 ms: not a multiple of the sample period;
    /// estimate: faster than the lab's 1.2–1.35 Hz because this model's diagonal support rocks
    /// at 1.33 Hz (diagonal GRF r ≈ 0.5, yaw drift > 30°) and trots cleanly at 1.7–2.1 Hz).
    pub gait_frequency_hz: f64,
    /// Stance fraction of each foot's cycle, β (default 0.6, range [0.5, 0.9); estimate: a
    /// trot with a short four-foot support phase, like the lab's open-loop trot).
    pub duty_factor: f64,
    /// Swing-foot clearance at mid-swing (default 0.015 m, range [0, 0.05]; estimate: 1–2 cm).
    pub swing_height_m: f64,
    /// Constant hip1 (abduction) command (default 0 rad; the lab's trot).
    pub hip1_command_rad: f64,
    /// Time standing still before the gait starts (default 0.5 s; estimate).
    pub stand_s: f64,
    /// Amplitude ramp-in duration after standing (default 1.0 s; estimate).
    pub ramp_s: f64,
    /// Target forward speed, sets the stride S = v*·β/f (default 0.08 m/s, range [0, 0.3];
    /// estimate: the lab's open-loop trot walks at ≈ 0.1 m/s). 0 makes the robot stand still.
    pub target_speed_m_s: f64,
    /// Integral gain of the speed trim on the stride scale, per relative speed error
    /// (default 0.2 s⁻¹; estimate). 0 disables the trim.
    pub speed_trim_gain: f64,
    /// Time constant of the low-pass forward-speed estimate the trim uses (default 1.5 s; estimate).
    pub speed_trim_tau_s: f64,
    /// Stride-scale range of the speed trim (default [0.7, 1.3]; estimate: wider strides tip the robot over).
    pub stride_scale_range: [f64; 2],
    /// Proportional heading-trim gain: left/right stride difference per rad of yaw error
    /// (default 2.0 rad⁻¹; estimate). 0 disables the trim.
    pub heading_trim_gain: f64,
    /// Largest left/right stride difference of the heading trim (default 0.3; estimate).
    pub heading_trim_max: f64,
    /// Pitch trim: fraction of the trunk's (low-passed) pitch by which the feet are shifted to
    /// stand vertically, Δx = k·h·sin(pitch) (default 1.0, range [0, 2]; estimate). 0 disables it.
    pub pitch_compensation: f64,
    /// Support centring: time constant of the integral trim that shifts every foot target
    /// until the trunk's mean pitch relative to the ground (ground slope estimated from the
    /// stance feet) is zero, i.e. until the support pattern is centred under the COM, s
    /// (default 1.0 s; estimate, slower than the 0.53 s gait cycle; 0 disables it). See `gait.rs`.
    pub support_centring_tau_s: f64,
    /// Yaw-rate term of the heading error, e = ψ + y/0.5 m + k_ω·ω (default 0.5 s; estimate:
    /// damps the heading loop).
    pub yaw_rate_gain_s: f64,

    // ── integrator and sampling ─────────────────────────────────────────────
    /// Physics time step (default 0.001 s; checked on this simulator: 5 ms collapses through the ground, docs/robot.md §1).
    pub dt_s: f64,
    /// rapier sub-steps per step, `num_solver_iterations` (default 4; docs/robot.md §1).
    pub substeps: usize,
    /// PGS iterations per sub-step, `num_internal_pgs_iterations` (default 2, range [1, 16];
    /// rapier's default 1 leaves the 5-link joint chains visibly unconverged).
    pub pgs_iterations: usize,
    /// Warm-start the joint impulses from the previous step, `warmstart_joints` (default true;
    /// rapier's default false restarts every sub-step from zero, which leaves the light links'
    /// joint forces unconverged).
    pub warmstart_joints: bool,
    /// Dataset sample period (default 0.05 s; CoppeliaSim's default simulation step).
    pub sample_period_s: f64,
    /// Simulated time dropped before recording, standing and ramp included (default 3.0 s,
    /// must be ≥ 2 s and ≥ stand + ramp).
    pub warmup_s: f64,
    /// Gravitational acceleration, along −z (default 9.81 m/s²).
    pub gravity_m_s2: f64,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            trunk_mass_kg: 1.62,
            trunk_size_m: [0.26, 0.16, 0.05],
            hip_x_m: 0.10,
            hip_y_m: 0.065,
            hip_offset_m: 0.045,
            hip_lateral_offset_m: 0.03,
            femur_m: 0.070,
            tibia_m: 0.085,
            hip_mass_kg: 0.10,
            femur_mass_kg: 0.02,
            tibia_mass_kg: 0.09,
            foot_mass_kg: 0.01,
            foot_radius_m: 0.012,
            link_radius_m: 0.008,
            foot_friction: 0.8,
            ground_friction: 0.8,
            nominal_femur_angle_rad: 0.6,
            actuator: Actuator::Servo,
            servo: ServoParams::default(),
            torque_readout: TorqueReadout::PresentCurrent,
            feet: Feet::Rubber,
            foot_contact_hz: 40.0,
            foot_contact_damping_ratio: 1.0,
            grf_sensor_cutoff_hz: 15.0,
            gait_frequency_hz: 1.9,
            duty_factor: 0.5,
            swing_height_m: 0.015,
            hip1_command_rad: 0.0,
            stand_s: 0.5,
            ramp_s: 1.0,
            target_speed_m_s: 0.08,
            speed_trim_gain: 0.2,
            speed_trim_tau_s: 1.5,
            stride_scale_range: [0.7, 1.3],
            heading_trim_gain: 2.0,
            heading_trim_max: 0.3,
            pitch_compensation: 1.0,
            support_centring_tau_s: 1.0,
            yaw_rate_gain_s: 0.5,
            dt_s: 0.001,
            substeps: 4,
            pgs_iterations: 2,
            warmstart_joints: true,
            sample_period_s: 0.05,
            warmup_s: 3.0,
            gravity_m_s2: 9.81,
        }
    }
}

impl SimParams {
    /// Mass of one leg (hip link, femur, tibia, foot), kg.
    pub fn leg_mass_kg(&self) -> f64 {
        self.hip_mass_kg + self.femur_mass_kg + self.tibia_mass_kg + self.foot_mass_kg
    }

    /// Total robot mass without payload, kg (2.5 kg by default).
    pub fn robot_mass_kg(&self) -> f64 {
        self.trunk_mass_kg + 4.0 * self.leg_mass_kg()
    }

    /// Physics steps per sample (50 by default).
    pub fn steps_per_sample(&self) -> usize {
        (self.sample_period_s / self.dt_s).round() as usize
    }

    /// Check every figure; the error names the parameter and its allowed range.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("trunk_mass_kg", self.trunk_mass_kg),
            ("hip_offset_m", self.hip_offset_m),
            ("femur_m", self.femur_m),
            ("tibia_m", self.tibia_m),
            ("hip_mass_kg", self.hip_mass_kg),
            ("femur_mass_kg", self.femur_mass_kg),
            ("tibia_mass_kg", self.tibia_mass_kg),
            ("foot_mass_kg", self.foot_mass_kg),
            ("foot_radius_m", self.foot_radius_m),
            ("link_radius_m", self.link_radius_m),
            ("hip_x_m", self.hip_x_m),
            ("hip_y_m", self.hip_y_m),
            ("foot_contact_hz", self.foot_contact_hz),
            ("gait_frequency_hz", self.gait_frequency_hz),
            ("speed_trim_tau_s", self.speed_trim_tau_s),
            ("gravity_m_s2", self.gravity_m_s2),
        ] {
            validate::positive(name, v)?;
        }
        for (name, v) in self.trunk_size_m.iter().enumerate() {
            validate::positive(&format!("trunk_size_m[{name}]"), *v)?;
        }
        for (name, v) in [
            ("foot_contact_damping_ratio", self.foot_contact_damping_ratio),
            ("hip_lateral_offset_m", self.hip_lateral_offset_m),
            ("yaw_rate_gain_s", self.yaw_rate_gain_s),
            ("support_centring_tau_s", self.support_centring_tau_s),
            ("stand_s", self.stand_s),
            ("ramp_s", self.ramp_s),
            ("target_speed_m_s", self.target_speed_m_s),
            ("speed_trim_gain", self.speed_trim_gain),
            ("heading_trim_gain", self.heading_trim_gain),
            ("heading_trim_max", self.heading_trim_max),
        ] {
            validate::non_negative(name, v)?;
        }
        self.servo.validate()?;
        self.actuator.validate()?;
        self.torque_readout.validate(&self.actuator)?;
        validate::in_range("foot_contact_hz", self.foot_contact_hz, 1.0, 1000.0)?;
        validate::in_range("foot_friction", self.foot_friction, 0.0, 10.0)?;
        validate::in_range("ground_friction", self.ground_friction, 0.0, 10.0)?;
        validate::in_range("nominal_femur_angle_rad", self.nominal_femur_angle_rad, -1.2, 1.2)?;
        validate::in_range("hip1_command_rad", self.hip1_command_rad, -0.5, 0.5)?;
        validate::in_range("pitch_compensation", self.pitch_compensation, 0.0, 2.0)?;
        validate::in_range("duty_factor", self.duty_factor, 0.5, 0.9)?;
        validate::in_range("swing_height_m", self.swing_height_m, 0.0, 0.05)?;
        validate::in_range("target_speed_m_s", self.target_speed_m_s, 0.0, 0.3)?;
        if self.link_radius_m > self.foot_radius_m {
            return Err(Error::param("link_radius_m", self.link_radius_m, "a radius ≤ foot_radius_m (only feet may reach the ground)"));
        }
        if self.femur_m * self.nominal_femur_angle_rad.sin().abs() >= self.tibia_m {
            return Err(Error::param("nominal_femur_angle_rad", self.nominal_femur_angle_rad, "an angle with femur_m·|sin α| < tibia_m (foot below hip2)"));
        }
        let [lo, hi] = self.stride_scale_range;
        if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo <= hi && hi <= 3.0) {
            return Err(Error::param("stride_scale_range", format!("[{lo}, {hi}]"), "[lo, hi] with 0 ≤ lo ≤ hi ≤ 3"));
        }
        validate::in_range("dt_s", self.dt_s, 1e-5, 0.002)?;
        if self.substeps == 0 || self.substeps > 64 {
            return Err(Error::param("substeps", self.substeps, "an integer in [1, 64]"));
        }
        if self.pgs_iterations == 0 || self.pgs_iterations > 16 {
            return Err(Error::param("pgs_iterations", self.pgs_iterations, "an integer in [1, 16]"));
        }
        validate::in_range("sample_period_s", self.sample_period_s, self.dt_s, 10.0)?;
        let ratio = self.sample_period_s / self.dt_s;
        if (ratio - ratio.round()).abs() > 1e-6 {
            return Err(Error::param("sample_period_s", self.sample_period_s, "a whole multiple of dt_s"));
        }
        let cycles = 1.0 / (self.gait_frequency_hz * self.sample_period_s);
        if (cycles - cycles.round()).abs() < 1e-3 {
            return Err(Error::param(
                "gait_frequency_hz",
                self.gait_frequency_hz,
                "a frequency whose period is not a whole multiple of sample_period_s (so successive cycles are sampled at different phases)",
            ));
        }
        if self.grf_sensor_cutoff_hz != 0.0 {
            let nyquist = 0.5 / self.dt_s;
            if !(self.grf_sensor_cutoff_hz.is_finite() && (1.0..=nyquist).contains(&self.grf_sensor_cutoff_hz)) {
                return Err(Error::param(
                    "grf_sensor_cutoff_hz",
                    self.grf_sensor_cutoff_hz,
                    &format!("0 (no filter) or a frequency in [1, {nyquist}] Hz (up to half the physics step rate 1/dt_s)"),
                ));
            }
        }
        validate::in_range("warmup_s", self.warmup_s, 2.0f64.max(self.stand_s + self.ramp_s), 1e4)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_lilibot_like_and_valid() {
        let p = SimParams::default();
        p.validate().unwrap();
        assert!((p.robot_mass_kg() - 2.5).abs() < 1e-9);
        assert_eq!(p.steps_per_sample(), 50);
    }

    #[test]
    fn period_multiple_of_sample_is_rejected() {
        let p = SimParams { gait_frequency_hz: 1.25, ..SimParams::default() }; // 0.8 s = 16 × 50 ms
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("gait_frequency_hz"), "{e}");
        let p = SimParams { warmup_s: 1.0, ..SimParams::default() };
        assert!(p.validate().unwrap_err().to_string().contains("warmup_s"));
        for bad in [0.5, 501.0, f64::NAN, -15.0] {
            let p = SimParams { grf_sensor_cutoff_hz: bad, ..SimParams::default() };
            let e = p.validate().unwrap_err().to_string();
            assert!(e.contains("grf_sensor_cutoff_hz") && e.contains("500"), "{bad}: {e}");
        }
        for ok in [0.0, 1.0, 500.0] {
            SimParams { grf_sensor_cutoff_hz: ok, ..SimParams::default() }.validate().unwrap();
        }
    }
}
