//! What the dataset records (docs/robot.md §3 Sensing): 12 joint torques as the robot reads
//! them from its servos' motor currents, and 4 vertical GRFs, each per 50 ms control cycle.
//!
//! - Torque (`present_current`): servo i's motor current is read over the bus once per cycle,
//!   at its own instant t_k − (11 − i)·Δ_bus (the 12 servos are read one after the other and the
//!   last one at the sample time t_k), quantised to the Present Current unit (2.69 mA) and turned
//!   into torque with the robot software's constant: τ̂ = k_read · I. This is the motor-side
//!   torque: it contains the gearbox friction, the rotor's inertia torque and the backlash, not
//!   just the joint's torque. `mean` sampling uses the current averaged over the cycle instead
//!   of the instant value (quantised after averaging).
//! - Vertical GRF (`contact`): the world-z component of the ground's whole contact force on the
//!   foot, normal plus friction, F = (Σ n·λₙ + Σ λₜ) / dt. rapier accumulates the normal impulse
//!   over the sub-steps (`ContactPair::total_impulse`), exact; with the Coulomb friction model
//!   (one friction constraint per contact point) rapier also accumulates the friction impulse
//!   over the sub-steps (`ContactData::tangent_impulse`, in the point's tangent basis), exact
//!   too; contact recycling is off so that these are fresh every step. On flat ground friction has no
//!   vertical part; on a slope the normal alone would sum to m·g·cos²θ and only normal +
//!   friction balances m·g (docs/robot.md §3), as a force sensor between tibia and foot measures
//!   in statics.
//! - The foot force sensor's bandwidth (`GrfSensor`): the per-step contact force is a solver
//!   quantity whose impulse rapier shares unevenly between successive 1 ms steps (a standing
//!   foot reads 0.5 N and 11 N on consecutive steps), which no load cell sees. The sensor's
//!   output is a first-order low-pass of it, τ·ẏ = F − y, τ = 1/(2π·f_c) with the cutoff
//!   `SimParams::grf_sensor_cutoff_hz` (default 15 Hz, a published setting of a foot-sized
//!   3-axis force sensor's DAQ, docs/robot.md §3), discretised exactly for the step-wise
//!   constant force (each step's impulse / dt): y_n = y_{n−1} + α·(F_n − y_{n−1}),
//!   α = 1 − exp(−dt/τ). It runs from t = 0 (the dropped foot reads 0), warm-up included.
//!   `instant` is the sensor's output at the sample time t_k, `mean` the mean of its output over
//!   the cycle: a robot can only average what its sensor outputs. The two means differ by a
//!   boundary term only, Σₙ yₙ/N = Σₙ Fₙ/N − (1−α)/α·(y_N − y_0)/N (a delay of ≈ τ), so the
//!   mean keeps the force balance. f_c = 0 turns the filter off (the raw per-step force).
//!   A (rare) negative value is clipped to 0: the schema requires GRF ≥ 0.
//!
//! Torque and GRF sampling are chosen independently (`SamplingSpec`).

use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

use super::actuator::TorqueReadout;
use super::robot::Robot;
use super::servo::ServoParams;

/// Name of the GRF readout, for the sidecar.
pub const GRF_READOUT: &str = "contact: world-z component of the ground's contact force on the foot, normal + Coulomb friction, each the step's total impulse / dt, through the foot force sensor's first-order low-pass of cutoff params.grf_sensor_cutoff_hz (0 = none); instant = the sensor output at the sample time, mean = its mean over the cycle";

/// How a sample summarises its window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Sampling {
    /// Mean over the sample window (default).
    #[default]
    Mean,
    /// The value at the sample time (torque: at the servo's bus instant; GRF: the force
    /// sensor's output after the last physics step before the sample time).
    Instant,
}

/// Sampling of the torque and the GRF channels, chosen independently.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SamplingSpec {
    /// Torque channels (default `mean`).
    pub torque: Sampling,
    /// GRF channels (default `mean`).
    pub grf: Sampling,
}

impl SamplingSpec {
    /// The same sampling for both.
    pub fn both(s: Sampling) -> Self {
        SamplingSpec { torque: s, grf: s }
    }
}

/// One window's readings.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Reading {
    /// Joint torques, N·m, data order (FR h1, h2, k, HR …).
    pub torque: [f64; 12],
    /// Vertical GRFs, N, legs FR, HR, FL, HL.
    pub grf: [f64; 4],
}

/// The world-frame force (N) of the ground on the foot of `leg` (normal + friction), zero when
/// the foot is in the air.
pub fn foot_force(world: &PhysicsWorld, robot: &Robot, leg: usize, dt: f64, substeps: usize) -> Vec3 {
    let Some(pair) = world.contact_pair(robot.ground, robot.legs[leg].foot_collider) else { return Vec3::ZERO };
    // Both impulses act on collider 1; the foot is collider 2 unless the pair is stored the other way.
    let sign = if pair.collider1 == robot.ground { -1.0f32 } else { 1.0 };
    // Coulomb friction model (generate.rs): one friction constraint per contact point, whose
    // step total (all sub-steps) rapier writes to `tangent_impulse` in the point's tangent
    // basis (t₁, n₁ × t₁), t₁ = `tangent_basis(n₁)`, n₁ = −manifold normal; like the normal
    // impulse, it acts on collider 1.
    let mut friction = Vec3::ZERO;
    for m in pair.solver_manifolds() {
        let n1 = -m.data.normal;
        let t1 = tangent_basis(n1);
        let t2 = n1.cross(t1);
        for pt in &m.points {
            friction += t1 * pt.data.tangent_impulse.x + t2 * pt.data.tangent_impulse.y;
        }
    }
    let _ = substeps;
    // total_impulse() is the impulse pushing the colliders apart along the normal from 1 to 2.
    (pair.total_impulse() * (-sign) + friction * sign) / dt as f32
}

/// The first friction direction rapier's solver uses for a contact of force direction `n`
/// (unit): the branchless orthonormal vector of Duff et al., "Building an orthonormal basis,
/// revisited" (JCGT 2017), as in rapier's `OrthonormalBasis::orthonormal_vector`.
pub fn tangent_basis(n: Vec3) -> Vec3 {
    let sign = 1.0f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    Vec3::new(b, sign + n.y * n.y * a, -n.y)
}

/// The 4 vertical GRFs after a physics step, N.
pub fn read_grf(world: &PhysicsWorld, robot: &Robot, dt: f64, substeps: usize) -> [f64; 4] {
    core::array::from_fn(|leg| foot_force(world, robot, leg, dt, substeps).z as f64)
}

/// The foot force sensors' bandwidth: a first-order low-pass of each foot's per-step vertical
/// force (module docs). Its state is the four sensors' outputs, N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrfSensor {
    /// Weight of the new force per step, α = 1 − exp(−2π·f_c·dt); 1 = no filter.
    alpha: f64,
    /// The sensors' outputs after the last step, N (legs FR, HR, FL, HL).
    output: [f64; 4],
}

impl GrfSensor {
    /// Sensors of cutoff `cutoff_hz` (0 = no filter) read every `dt` s, at rest at 0 N.
    pub fn new(cutoff_hz: f64, dt: f64) -> Self {
        GrfSensor { alpha: Self::alpha(cutoff_hz, dt), output: [0.0; 4] }
    }

    /// α = 1 − exp(−dt/τ), τ = 1/(2π·f_c): the exact step of τ·ẏ = F − y under a force held
    /// constant over the step; 1 for `cutoff_hz` = 0.
    pub fn alpha(cutoff_hz: f64, dt: f64) -> f64 {
        if cutoff_hz > 0.0 {
            -(-std::f64::consts::TAU * cutoff_hz * dt).exp_m1()
        } else {
            1.0
        }
    }

    /// Advance by one physics step whose (raw) foot forces were `force`; returns the outputs.
    pub fn step(&mut self, force: &[f64; 4]) -> [f64; 4] {
        if self.alpha >= 1.0 {
            // no filter: the raw force itself, bit for bit
            self.output = *force;
        } else {
            for (y, f) in self.output.iter_mut().zip(force) {
                *y += self.alpha * (f - *y);
            }
        }
        self.output
    }
}

/// The physics step within a cycle of `steps` steps (1-based, the last = the sample time) at
/// which each servo is read, for a bus interval `interval_s` and step `dt`.
pub fn bus_read_steps(steps: usize, interval_s: f64, dt: f64) -> [usize; 12] {
    core::array::from_fn(|i| {
        let back = ((11 - i) as f64 * interval_s / dt).round() as usize;
        steps.saturating_sub(back).max(1)
    })
}

/// Accumulates the readings of one sample window.
#[derive(Debug, Clone, Default)]
pub struct Window {
    current_sum: [f64; 12],
    current_read: [f64; 12],
    applied_sum: [f64; 12],
    applied_last: [f64; 12],
    grf_sum: [f64; 4],
    grf_last: [f64; 4],
    n: usize,
}

impl Window {
    /// Add one physics step's motor currents (A), the joint torques the solver applied (N·m)
    /// and the GRF sensor outputs (N); `read_steps` are the bus instants.
    pub fn push(&mut self, current: &[f64; 12], applied: &[f64; 12], grf: &[f64; 4], read_steps: &[usize; 12]) {
        self.n += 1;
        for i in 0..12 {
            self.current_sum[i] += current[i];
            if read_steps[i] == self.n {
                self.current_read[i] = current[i];
            }
            self.applied_sum[i] += applied[i];
        }
        self.applied_last = *applied;
        for l in 0..4 {
            self.grf_sum[l] += grf[l];
        }
        self.grf_last = *grf;
    }

    /// The window's sample (torques by `readout`, GRF clipped at 0), and reset. The applied
    /// torque's `instant` is the last physics step's (the sample time); the current's, each
    /// servo's bus instant.
    pub fn take(&mut self, spec: SamplingSpec, readout: TorqueReadout, servo: &ServoParams) -> Reading {
        let k = 1.0 / self.n.max(1) as f64;
        let mut out = Reading::default();
        for i in 0..12 {
            out.torque[i] = match (readout, spec.torque) {
                (TorqueReadout::PresentCurrent, Sampling::Mean) => servo.read_torque(servo.quantise_current(self.current_sum[i] * k)),
                (TorqueReadout::PresentCurrent, Sampling::Instant) => servo.read_torque(servo.quantise_current(self.current_read[i])),
                (TorqueReadout::Applied, Sampling::Mean) => self.applied_sum[i] * k,
                (TorqueReadout::Applied, Sampling::Instant) => self.applied_last[i],
            };
        }
        for l in 0..4 {
            let f = match spec.grf {
                Sampling::Mean => self.grf_sum[l] * k,
                Sampling::Instant => self.grf_last[l],
            };
            out.grf[l] = f.max(0.0);
        }
        *self = Window::default();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_mean_instant_and_bus_instants() {
        let servo = ServoParams::default();
        let reads = bus_read_steps(50, 0.001, 0.001);
        assert_eq!((reads[0], reads[11]), (39, 50), "servo 0 read 11 ms before the sample time");
        let mut w = Window::default();
        for step in 1..=50 {
            let mut c = [0.0; 12];
            c[0] = step as f64 * 0.01; // a ramp: 0.39 A at its bus instant, mean 0.255 A
            c[11] = 1.0;
            let applied = core::array::from_fn(|i| if i == 0 { step as f64 * 0.1 } else { 0.0 });
            w.push(&c, &applied, &[if step == 50 { -1.0 } else { 2.0 }; 4], &reads);
        }
        // the applied joint torque: the cycle's mean (CoppeliaSim's average over the steps of
        // one simulation step) or the last step's
        let a = w.clone().take(SamplingSpec::both(Sampling::Mean), TorqueReadout::Applied, &servo);
        assert!((a.torque[0] - 0.1 * 25.5).abs() < 1e-12 && a.torque[1] == 0.0, "{:?}", a.torque);
        let a = w.clone().take(SamplingSpec::both(Sampling::Instant), TorqueReadout::Applied, &servo);
        assert!((a.torque[0] - 5.0).abs() < 1e-12);
        let i = w.clone().take(SamplingSpec::both(Sampling::Instant), TorqueReadout::PresentCurrent, &servo);
        assert!((i.torque[0] - 1.79 * (0.39f64 / 0.00269).round() * 0.00269).abs() < 1e-12);
        assert_eq!(i.grf[0], 0.0, "negative instant GRF is clipped");
        let m = w.take(SamplingSpec { torque: Sampling::Mean, grf: Sampling::Mean }, TorqueReadout::PresentCurrent, &servo);
        assert!((m.torque[0] - 1.79 * (0.255f64 / 0.00269).round() * 0.00269).abs() < 1e-12);
        assert!((m.grf[1] - (49.0 * 2.0 - 1.0) / 50.0).abs() < 1e-12);
        // quantisation: a reading is a whole number of 2.69 mA units
        assert!(((m.torque[11] / 1.79 / 0.00269) - (m.torque[11] / 1.79 / 0.00269).round()).abs() < 1e-9);
    }

    #[test]
    fn grf_sensor_step_response_is_the_first_order_closed_form() {
        // τ·ẏ = F − y with F = 1 N from t = 0: y(t) = 1 − exp(−t/τ), τ = 1/(2π·f_c), at every
        // step instant t = n·dt (the discretisation is exact for a force held over the step).
        for (fc, dt) in [(15.0, 1e-3), (50.0, 1e-3), (7.3, 2e-4)] {
            let tau = 1.0 / (std::f64::consts::TAU * fc);
            let mut s = GrfSensor::new(fc, dt);
            for n in 1..=2000 {
                let y = s.step(&[1.0, 2.0, 0.0, -1.0]);
                let closed = 1.0 - (-(n as f64) * dt / tau).exp();
                assert!((y[0] - closed).abs() < 1e-12, "f_c {fc}, n {n}: {} vs {closed}", y[0]);
                assert!((y[1] - 2.0 * closed).abs() < 2e-12 && y[2] == 0.0 && (y[3] + closed).abs() < 1e-12);
            }
        }
        // 15 Hz at 1 ms: 63.2 % after τ = 10.6 ms, i.e. between steps 10 and 11
        let mut s = GrfSensor::new(15.0, 1e-3);
        let y: Vec<f64> = (0..11).map(|_| s.step(&[1.0; 4])[0]).collect();
        assert!(y[9] < 1.0 - (-1.0f64).exp() && y[10] > 1.0 - (-1.0f64).exp(), "{y:?}");
    }

    #[test]
    fn grf_sensor_damps_the_step_to_step_alternation_and_keeps_the_mean() {
        let (fc, dt) = (15.0, 1e-3);
        let a = GrfSensor::alpha(fc, dt);
        // An alternation F = m ± d (the Nyquist frequency of the physics step) settles to
        // m ± d·α/(2 − α): the gain of y_n = (1−α)·y_{n−1} + α·F_n at z = −1.
        let mut s = GrfSensor::new(fc, dt);
        let mut last = [0.0; 2];
        for n in 0..2000 {
            let y = s.step(&[if n % 2 == 0 { 11.0 } else { 1.0 }; 4])[0];
            last[n % 2] = y;
        }
        let amp = 0.5 * (last[0] - last[1]);
        assert!((amp - 5.0 * a / (2.0 - a)).abs() < 1e-9, "amplitude {amp}");
        assert!((0.5 * (last[0] + last[1]) - 6.0).abs() < 1e-9, "centre {}", 0.5 * (last[0] + last[1]));
        // Over any window, Σ y/N = Σ F/N − (1−α)/α · (y_N − y_0)/N (sum of the recursion).
        let mut s = GrfSensor::new(fc, dt);
        let mut x = 0.3f64;
        for _ in 0..37 {
            x = (x * 3.9 * (1.0 - x)).clamp(0.0, 1.0); // an irregular (logistic-map) force
            s.step(&[20.0 * x; 4]);
        }
        let y0 = s.step(&[0.0; 4])[0];
        let (mut sum_f, mut sum_y, mut y_n) = (0.0, 0.0, y0);
        let n = 50;
        for _ in 0..n {
            x = (x * 3.9 * (1.0 - x)).clamp(0.0, 1.0);
            let f = 20.0 * x;
            y_n = s.step(&[f; 4])[0];
            sum_f += f;
            sum_y += y_n;
        }
        let predicted = sum_f / n as f64 - (1.0 - a) / a * (y_n - y0) / n as f64;
        assert!((sum_y / n as f64 - predicted).abs() < 1e-10, "{} vs {predicted}", sum_y / n as f64);
        // f_c = 0: no filter, the raw force bit for bit
        let mut raw = GrfSensor::new(0.0, dt);
        assert_eq!(raw.step(&[0.1, 0.7, 3.3, 1e-9]), [0.1, 0.7, 3.3, 1e-9]);
        assert_eq!(raw.step(&[0.3, 0.2, 0.0, 5.0]), [0.3, 0.2, 0.0, 5.0]);
    }
}
