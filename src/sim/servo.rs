//! The servo: a Dynamixel XM430-W350-class actuator driving a free revolute joint
//! (docs/robot.md §2 Servos). Every figure is a field of [`ServoParams`] with its source.
//!
//! All quantities are referred to the output shaft (motor angle ÷ N, motor torque × N).
//!
//! ```text
//! position loop (firmware, every step):  e = goal − q̂   (q̂: 12-bit output encoder, counts)
//!     PWM = clamp(K_PP·e + K_PD·Δe + K_PI·Σe, ±PWM_limit)   (per control step),  K_PP = P/128, K_PD = D/16, K_PI = I/65536
//!     V = V_supply · PWM / 885
//! DC motor (output-referred, inductance neglected):
//!     i = clamp((V − K_m·ω_m) / R, ±I_limit)         R = V_nom / I_stall
//!     τ_drive = η·K_m·i
//! motor side (rotor + gear train, inertia J_r = J_rotor·N²):
//!     J_r·ω̇_m = τ_drive − τ_gear − b·ω_m − τ_c·sgn(ω_m)     (Coulomb friction with stiction)
//! backlash (dead band 2·h, h = backlash/2) and gear compliance between motor side and joint:
//!     d = δ − clamp(δ, −h, h),  δ = θ_m − q
//!     τ_gear = max(0, k_g·d + c_g·(ω_m − q̇)) if d > 0,  min(0, …) if d < 0,  0 in the gap
//! the joint's child link gets +τ_gear about the joint axis, the parent −τ_gear.
//! ```
//!
//! K_m, η and R follow from the data sheet: R = V/I_stall; at stall (ω = 0, the motor just
//! holding against the load) η·K_m·I_stall − τ_c = τ_stall; at no load
//! V = R·i₀ + K_m·ω₀ with η·K_m·i₀ = τ_c + b·ω₀. With those, the speed–torque line at the
//! nominal voltage passes exactly through (0, τ_stall) and (ω₀, 0): slope τ_stall/ω₀ ≈
//! 0.85 N·m·s/rad, the back-EMF damping η·K_m²/R + b.
//!
//! The motor side is integrated by semi-implicit Euler with an implicit Coulomb law (the
//! velocity is set to 0 when the step's friction impulse can stop it: true stiction). The
//! engaged gear train is stiff against the light links (the 0.02 kg femur between two gears
//! rings at ≈ 3000 rad/s), too stiff for an explicit torque at dt = 1 ms, so in the robot it is
//! solved implicitly: each step the joint gets rapier's spring constraint towards the engaged
//! flank, τ_gear = k_g·(θ_m ∓ h − q) + c_g·(ω_m − q̇) (none in the gap), and the gear torque rapier
//! applied is fed back to the motor side in the next step ([`Servo::flank`], [`Servo::drive`]).
//! Everything that makes the torque — position loop, PWM, motor, current limit, friction,
//! backlash — is this model; rapier only solves the passive gear spring.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::validate as check;

/// Encoder counts per turn of the output (12-bit absolute encoder; data sheet).
pub const ENCODER_COUNTS: f64 = 4096.0;
/// Goal PWM value of 100 % duty (e-manual: PWM Limit 885 = 100 %).
pub const PWM_FULL: f64 = 885.0;

/// The actuator's figures (like rapier's `IntegrationParameters`: one documented struct).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ServoParams {
    /// Supply voltage (default 12 V; the data sheet's rated voltage, the one its figures are for).
    pub supply_v: f64,
    /// Stall torque at `supply_v` (default 4.1 N·m; data sheet).
    pub stall_torque_nm: f64,
    /// Stall current at `supply_v` (default 2.3 A; data sheet).
    pub stall_current_a: f64,
    /// No-load speed at `supply_v` (default 4.8 rad/s = 46 rpm; data sheet).
    pub no_load_speed_rad_s: f64,
    /// Gear ratio N (default 353.5; data sheet).
    pub gear_ratio: f64,
    /// Rotor inertia on the motor shaft (default 9·10⁻⁸ kg·m²; estimate: a 17 mm coreless DC
    /// motor). Reflected to the output as J_rotor·N² ≈ 0.011 kg·m².
    pub rotor_inertia_kg_m2: f64,
    /// Gearbox Coulomb friction at the output, τ_c (default 0.23 N·m; the offset of the
    /// published torque–current fit τ ≈ 1.79 N·m/A·I − 0.23 N·m, i.e. the torque the current
    /// pays before any reaches the load).
    pub coulomb_friction_nm: f64,
    /// Gearbox viscous friction at the output, b (default 0.01 N·m·s/rad; estimate).
    pub viscous_friction_nms: f64,
    /// Total backlash (dead band) of the gear train at the output (default 0.25° = 0.00436 rad;
    /// estimate, the order quoted for this servo class).
    pub backlash_rad: f64,
    /// Torsional stiffness of the engaged gear train, k_g (default 150 N·m/rad; estimate).
    pub gear_stiffness_nm_per_rad: f64,
    /// Damping of the engaged gear train, c_g (default 0.05 N·m·s/rad; estimate).
    pub gear_damping_nms_per_rad: f64,
    /// Position P Gain register (default 800; e-manual default). K_PP = P/128 PWM units per count.
    pub position_p_gain: f64,
    /// Position I Gain register (default 0; e-manual default). K_PI = I/65536.
    pub position_i_gain: f64,
    /// Position D Gain register (default 0; e-manual default). K_PD = D/16.
    pub position_d_gain: f64,
    /// PWM Limit register (default 885 = 100 %; e-manual default).
    pub pwm_limit: f64,
    /// Current limit of the driver (default 3.209 A = Current Limit 1193 × 2.69 mA; e-manual default).
    pub current_limit_a: f64,
    /// Present Current unit (default 2.69 mA; e-manual).
    pub current_unit_a: f64,
    /// Torque per ampere the robot's software uses to turn Present Current into torque
    /// (default 1.79 N·m/A; the published fit's slope). The fit's −0.23 N·m offset is the
    /// friction of a driving motor and changes sign with the motion, so it is not applied.
    pub read_torque_per_a: f64,
    /// Time between the bus reads of two successive servos within a control cycle (default
    /// 1 ms; estimate: a sequential read of the 12 servos at 1 Mbps with the servos' return delay).
    pub bus_read_interval_s: f64,
}

impl Default for ServoParams {
    fn default() -> Self {
        ServoParams {
            supply_v: 12.0,
            stall_torque_nm: 4.1,
            stall_current_a: 2.3,
            no_load_speed_rad_s: 4.8,
            gear_ratio: 353.5,
            rotor_inertia_kg_m2: 9e-8,
            coulomb_friction_nm: 0.23,
            viscous_friction_nms: 0.01,
            backlash_rad: 0.25f64.to_radians(),
            gear_stiffness_nm_per_rad: 150.0,
            gear_damping_nms_per_rad: 0.05,
            position_p_gain: 800.0,
            position_i_gain: 0.0,
            position_d_gain: 0.0,
            pwm_limit: 885.0,
            current_limit_a: 1193.0 * 0.00269,
            current_unit_a: 0.00269,
            read_torque_per_a: 1.79,
            bus_read_interval_s: 0.001,
        }
    }
}

/// Constants derived from validated [`ServoParams`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    /// Winding resistance R, Ω.
    pub resistance_ohm: f64,
    /// Output-referred back-EMF (and torque) constant K_m = N·k, V·s/rad.
    pub km: f64,
    /// Gearbox efficiency η.
    pub efficiency: f64,
    /// Reflected rotor inertia J_r, kg·m².
    pub inertia: f64,
}

impl ServoParams {
    /// Check every figure; the error names it and its range.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("supply_v", self.supply_v),
            ("stall_torque_nm", self.stall_torque_nm),
            ("stall_current_a", self.stall_current_a),
            ("no_load_speed_rad_s", self.no_load_speed_rad_s),
            ("gear_ratio", self.gear_ratio),
            ("rotor_inertia_kg_m2", self.rotor_inertia_kg_m2),
            ("gear_stiffness_nm_per_rad", self.gear_stiffness_nm_per_rad),
            ("position_p_gain", self.position_p_gain),
            ("current_limit_a", self.current_limit_a),
            ("current_unit_a", self.current_unit_a),
            ("read_torque_per_a", self.read_torque_per_a),
        ] {
            check::positive(name, v)?;
        }
        for (name, v) in [
            ("coulomb_friction_nm", self.coulomb_friction_nm),
            ("viscous_friction_nms", self.viscous_friction_nms),
            ("backlash_rad", self.backlash_rad),
            ("gear_damping_nms_per_rad", self.gear_damping_nms_per_rad),
            ("position_i_gain", self.position_i_gain),
            ("position_d_gain", self.position_d_gain),
        ] {
            check::non_negative(name, v)?;
        }
        check::in_range("backlash_rad", self.backlash_rad, 0.0, 0.1)?;
        check::in_range("pwm_limit", self.pwm_limit, 1.0, PWM_FULL)?;
        check::in_range("bus_read_interval_s", self.bus_read_interval_s, 0.0, 0.004)?;
        check::in_range("coulomb_friction_nm", self.coulomb_friction_nm, 0.0, 0.5 * self.stall_torque_nm)?;
        let m = self.motor();
        if !(m.efficiency > 0.0 && m.efficiency <= 1.0 && m.km > 0.0) {
            return Err(Error::param(
                "stall_torque_nm",
                self.stall_torque_nm,
                &format!("figures giving a gearbox efficiency in (0, 1] (these give η = {:.3})", m.efficiency),
            ));
        }
        Ok(())
    }

    /// R, K_m, η and J_r from the data-sheet figures (see the module docs).
    pub fn motor(&self) -> Motor {
        let r = self.supply_v / self.stall_current_a;
        let eta_km = (self.stall_torque_nm + self.coulomb_friction_nm) / self.stall_current_a;
        let i0 = (self.coulomb_friction_nm + self.viscous_friction_nms * self.no_load_speed_rad_s) / eta_km;
        let km = (self.supply_v - r * i0) / self.no_load_speed_rad_s;
        Motor { resistance_ohm: r, km, efficiency: eta_km / km, inertia: self.rotor_inertia_kg_m2 * self.gear_ratio * self.gear_ratio }
    }

    /// Torque the robot reads from a Present Current value `i` (A).
    pub fn read_torque(&self, i: f64) -> f64 {
        self.read_torque_per_a * i
    }

    /// Present Current as the servo reports it: `i` rounded to whole units, in A.
    pub fn quantise_current(&self, i: f64) -> f64 {
        (i / self.current_unit_a).round() * self.current_unit_a
    }
}

/// One servo's dynamic state (output-referred).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Servo {
    /// Motor-side output angle θ_m, rad (0 = the joint's nominal pose, the gap centred).
    pub theta: f64,
    /// Motor-side output speed ω_m, rad/s.
    pub omega: f64,
    /// Motor current i of the last step, A.
    pub current: f64,
    /// Gear torque τ_gear on the joint for the coming step, N·m.
    pub gear_torque: f64,
    /// Sum of the encoder errors over the control steps, counts (for the I gain).
    integral: f64,
    /// Previous encoder error, counts (for the D gain).
    prev_error: f64,
}

/// Encoder reading of angle `q`, counts (quantised).
pub fn encoder_counts(q: f64) -> f64 {
    (q * ENCODER_COUNTS / std::f64::consts::TAU).round()
}

impl Servo {
    /// A servo at rest at joint angle `q`.
    pub fn at(q: f64) -> Self {
        Servo { theta: q, ..Servo::default() }
    }

    /// The PWM voltage of the position loop for goal `goal` and joint angle `q`, V.
    pub fn voltage(&mut self, p: &ServoParams, goal: f64, q: f64, dt: f64) -> f64 {
        let _ = dt;
        let e = encoder_counts(goal) - encoder_counts(q);
        self.integral += e;
        let de = e - self.prev_error;
        self.prev_error = e;
        let pwm = p.position_p_gain / 128.0 * e + p.position_d_gain / 16.0 * de + p.position_i_gain / 65536.0 * self.integral;
        p.supply_v * pwm.clamp(-p.pwm_limit, p.pwm_limit) / PWM_FULL
    }

    /// Gear torque on the joint for motor state (θ_m, ω_m) and joint state (q, q̇), N·m.
    pub fn gear_torque(p: &ServoParams, theta: f64, omega: f64, q: f64, qdot: f64) -> f64 {
        let h = 0.5 * p.backlash_rad;
        let delta = theta - q;
        let d = delta - delta.clamp(-h, h);
        let t = p.gear_stiffness_nm_per_rad * d + p.gear_damping_nms_per_rad * (omega - qdot);
        if d > 0.0 {
            t.max(0.0)
        } else if d < 0.0 {
            t.min(0.0)
        } else {
            0.0
        }
    }

    /// Advance the motor side by `dt` under voltage `v` with the joint at (q, q̇), with an
    /// explicit gear torque (for a stiff test load integrated at a small step); updates the
    /// current and the gear torque the joint takes over the same step.
    pub fn step_voltage(&mut self, p: &ServoParams, m: &Motor, v: f64, q: f64, qdot: f64, dt: f64) {
        let i = ((v - m.km * self.omega) / m.resistance_ohm).clamp(-p.current_limit_a, p.current_limit_a);
        self.current = i;
        let tau_gear = Self::gear_torque(p, self.theta, self.omega, q, qdot);
        let free = self.omega + dt / m.inertia * (m.efficiency * m.km * i - tau_gear - p.viscous_friction_nms * self.omega);
        let stop = dt / m.inertia * p.coulomb_friction_nm;
        self.omega = if free.abs() <= stop { 0.0 } else { free - stop * free.signum() };
        self.theta += dt * self.omega;
        // the joint takes the same torque the motor side felt (action = reaction)
        self.gear_torque = tau_gear;
    }

    /// Advance the motor side by `dt` under voltage `v` against the gear torque `tau_gear` the
    /// joint took in the last step; updates the current.
    pub fn drive(&mut self, p: &ServoParams, m: &Motor, v: f64, tau_gear: f64, dt: f64) {
        let i = ((v - m.km * self.omega) / m.resistance_ohm).clamp(-p.current_limit_a, p.current_limit_a);
        self.current = i;
        self.gear_torque = tau_gear;
        let free = self.omega + dt / m.inertia * (m.efficiency * m.km * i - tau_gear - p.viscous_friction_nms * self.omega);
        let stop = dt / m.inertia * p.coulomb_friction_nm;
        self.omega = if free.abs() <= stop { 0.0 } else { free - stop * free.signum() };
        self.theta += dt * self.omega;
    }

    /// The engaged flank for joint angle `q`: the spring's rest angle θ_m ∓ h and speed ω_m, or
    /// `None` in the gap.
    pub fn flank(&self, p: &ServoParams, q: f64) -> Option<(f64, f64)> {
        let h = 0.5 * p.backlash_rad;
        let delta = self.theta - q;
        if delta > h {
            Some((self.theta - h, self.omega))
        } else if delta < -h {
            Some((self.theta + h, self.omega))
        } else {
            None
        }
    }

    /// One control step with an explicit gear torque: position loop then motor side.
    pub fn step(&mut self, p: &ServoParams, m: &Motor, goal: f64, q: f64, qdot: f64, dt: f64) {
        let v = self.voltage(p, goal, q, dt);
        self.step_voltage(p, m, v, q, qdot, dt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rigid load of inertia `j` with an external torque `load(ω)` against the servo at fixed voltage.
    fn run_at_voltage(p: &ServoParams, v: f64, j: f64, load: impl Fn(f64) -> f64, seconds: f64) -> (Servo, f64) {
        let m = p.motor();
        let dt = 1e-4;
        let (mut q, mut qd) = (0.0, 0.0);
        let mut s = Servo::at(0.0);
        let steps = (seconds / dt) as usize;
        let mut mean = 0.0;
        for k in 0..steps {
            s.step_voltage(p, &m, v, q, qd, dt);
            qd += dt / j * (s.gear_torque - load(qd));
            q += dt * qd;
            if k >= steps / 2 {
                mean += qd / (steps - steps / 2) as f64;
            }
        }
        // the steady speed: the mean over the second half (the light load rings in the gear)
        (s, mean)
    }

    #[test]
    fn no_load_speed_and_stall_torque_match_the_data_sheet() {
        let p = ServoParams::default();
        p.validate().unwrap();
        // No load: a light output shaft spins up to the no-load speed (data sheet 4.8 rad/s).
        let (_, w) = run_at_voltage(&p, p.supply_v, 1e-3, |_| 0.0, 3.0);
        assert!((w / p.no_load_speed_rad_s - 1.0).abs() < 0.01, "no-load speed {w} rad/s");
        // Stall: a load just above the stall torque stops the motor; just below it does not.
        let (_, w_below) = run_at_voltage(&p, p.supply_v, 1e-3, |_| 0.97 * p.stall_torque_nm, 3.0);
        assert!(w_below > 0.01, "0.97 τ_stall is lifted: ω = {w_below}");
        let m = p.motor();
        let stall_i = p.supply_v / m.resistance_ohm;
        assert!((stall_i - p.stall_current_a).abs() < 1e-12);
        // Holding a load at zero speed: the output torque the stalled motor delivers.
        let tau_stall = m.efficiency * m.km * stall_i - p.coulomb_friction_nm;
        assert!((tau_stall - p.stall_torque_nm).abs() < 1e-9, "stall torque {tau_stall}");
    }

    #[test]
    fn speed_torque_line_has_the_data_sheet_slope() {
        let p = ServoParams::default();
        // Steady speed under constant loads (the load balances the delivered torque).
        let speeds: Vec<(f64, f64)> = [0.5, 1.5, 2.5, 3.5]
            .iter()
            .map(|&tau| (tau, run_at_voltage(&p, p.supply_v, 1e-3, move |_| tau, 3.0).1))
            .collect();
        let slope = (speeds[3].0 - speeds[0].0) / (speeds[3].1 - speeds[0].1);
        let expected = -p.stall_torque_nm / p.no_load_speed_rad_s; // ≈ −0.854 N·m·s/rad
        assert!((slope / expected - 1.0).abs() < 0.02, "slope {slope} vs {expected}");
        for (tau, w) in &speeds {
            let line = p.no_load_speed_rad_s * (1.0 - tau / p.stall_torque_nm);
            assert!((w - line).abs() < 0.03, "τ = {tau}: ω = {w}, line {line}");
        }
    }

    #[test]
    fn published_current_fit_agrees_with_the_model_within_ten_percent() {
        // τ ≈ 1.79 N·m/A·I − 0.23 N·m at (0.60 A, 0.84 N·m) and (1.50 A, 2.45 N·m): the model's
        // delivered torque at those currents while driving a load forward.
        let p = ServoParams::default();
        let m = p.motor();
        for (i, tau) in [(0.60, 0.84), (1.50, 2.45)] {
            let model = m.efficiency * m.km * i - p.coulomb_friction_nm;
            assert!((model / tau - 1.0).abs() < 0.1, "I = {i} A: model {model} N·m, fit {tau} N·m");
        }
        assert!(m.efficiency > 0.6 && m.efficiency < 0.9, "gearbox efficiency {}", m.efficiency);
    }

    #[test]
    fn slow_reversal_shows_backlash_hysteresis() {
        // Drive the motor side slowly back and forth against a light link with viscous load
        // friction: the link is dragged by one gear flank, then by the other, so it trails the
        // motor by half the backlash on the way up and leads it by as much on the way down.
        let p = ServoParams::default();
        let c_load = 0.5; // N·m·s/rad
        let (j, dt) = (1e-3, 1e-4);
        let (mut q, mut qd) = (0.0f64, 0.0f64);
        let mut gaps = [f64::NAN; 2];
        for i in 0..200_000 {
            let t = i as f64 * dt;
            let theta = 0.05 * (std::f64::consts::TAU * 0.1 * t).sin();
            let omega = 0.05 * std::f64::consts::TAU * 0.1 * (std::f64::consts::TAU * 0.1 * t).cos();
            let tau = Servo::gear_torque(&p, theta, omega, q, qd);
            qd += dt / j * (tau - c_load * qd);
            q += dt * qd;
            // crossing zero motor angle upwards (t = 10 s) and downwards (t = 5 s, 15 s)
            if (t - 10.0).abs() < dt / 2.0 {
                gaps[0] = theta - q;
            }
            if (t - 15.0).abs() < dt / 2.0 {
                gaps[1] = theta - q;
            }
        }
        let h = p.backlash_rad / 2.0;
        // the gear deflects by the drag torque / k_g ≈ 10⁻⁴ rad on top of the gap
        assert!((gaps[0] - h).abs() < 0.1 * h, "rising: motor leads by {} (h = {h})", gaps[0]);
        assert!((gaps[1] + h).abs() < 0.1 * h, "falling: motor trails by {} (h = {h})", gaps[1]);
    }

    #[test]
    fn position_loop_is_the_e_manual_p_gain() {
        // PWM = P/128 per encoder count; 1° of error = 11.4 counts.
        let p = ServoParams::default();
        let mut s = Servo::default();
        let counts = encoder_counts(1f64.to_radians());
        let v = s.voltage(&p, 1f64.to_radians(), 0.0, 1e-3);
        assert!((v - p.supply_v * 800.0 / 128.0 * counts / PWM_FULL).abs() < 1e-9);
        assert!(ServoParams { backlash_rad: 0.2, ..ServoParams::default() }.validate().unwrap_err().to_string().contains("backlash_rad"));
    }
}
