//! What the dataset records: 12 joint torques and 4 vertical GRFs, read from the solver each
//! physics step and averaged over each sample window or taken at the sample time
//! (docs/robot.md "Sensing").
//!
//! - Joint torque (`motor_impulse`): the ForceBased motor's impulse of the last sub-step over
//!   the sub-step length, τ = impulse · substeps / dt, signed as the torque the servo applies to
//!   the child link about the joint's +axis. No joint limits are set, so the motor is the only
//!   torque about the axis (what CoppeliaSim's `getJointForce` reports).
//! - Vertical GRF (`contact`): the world-z component of the ground's whole contact force on the
//!   foot, normal plus friction, F = (Σ n·λₙ + Σ λₜ) / dt. rapier accumulates the normal impulse
//!   over the sub-steps (`ContactPair::total_impulse`), exact; the friction impulse is the last
//!   sub-step's (`warmstart_tangent_world`, on collider 1, one per manifold) × substeps; contact
//!   recycling is off so that these are fresh every step. On flat ground friction
//!   has no vertical part; on a slope the normal alone would sum to m·g·cos²θ and only normal
//!   + friction balances m·g (docs/robot.md "Sensing"), as CoppeliaSim's tibia–foot
//!   force sensor measures in statics (it differs from the contact force by the foot's own
//!   weight and inertia, which the 0.01 kg foot makes ≲ 0.1 N).
//! - Window: `mean` averages the per-step values over the sample window (the steps after the
//!   previous sample up to this one); `instant` takes the last step's value. A (rare) negative
//!   window mean of the GRF is clipped to 0: the schema requires GRF ≥ 0.

use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

use super::robot::Robot;

/// Name of the torque readout, for the sidecar.
pub const TORQUE_READOUT: &str = "motor_impulse: ForceBased motor impulse of the last sub-step × substeps / dt, torque on the child link about +axis";
/// Name of the GRF readout, for the sidecar.
pub const GRF_READOUT: &str = "contact: world-z component of the ground's contact force on the foot, normal (total impulse / dt) + friction (last sub-step's impulse × substeps / dt)";

/// Sign that turns rapier's motor impulse into the torque on the child about +axis.
const MOTOR_SIGN: f64 = -1.0;

/// How a sample summarises its window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Sampling {
    /// Mean over the sample window (default).
    #[default]
    Mean,
    /// The value of the last physics step before the sample time.
    Instant,
}

/// One step's (or one window's) readings.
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
    // rapier's default (simplified) friction model solves one friction impulse per manifold and
    // writes the same world vector to each of its points: count it once per manifold.
    let friction: Vec3 = pair.solver_manifolds().iter().filter_map(|m| m.points.first()).map(|pt| pt.data.warmstart_tangent_world).sum();
    // total_impulse() is the impulse pushing the colliders apart along the normal from 1 to 2.
    (pair.total_impulse() * (-sign) + friction * (sign * substeps as f32)) / dt as f32
}

/// The torque (N·m) the servo of leg `leg`, joint `joint` applies to its child link.
pub fn joint_torque(world: &PhysicsWorld, robot: &Robot, leg: usize, joint: usize, dt: f64, substeps: usize) -> f64 {
    world
        .impulse_joints
        .get(robot.legs[leg].joints[joint])
        .map(|j| MOTOR_SIGN * j.data.motors[JointAxis::AngX as usize].impulse as f64 * substeps as f64 / dt)
        .unwrap_or(0.0)
}

/// Read all 16 channels after a physics step.
pub fn read(world: &PhysicsWorld, robot: &Robot, dt: f64, substeps: usize) -> Reading {
    let mut r = Reading::default();
    for leg in 0..4 {
        for joint in 0..3 {
            r.torque[3 * leg + joint] = joint_torque(world, robot, leg, joint, dt, substeps);
        }
        r.grf[leg] = foot_force(world, robot, leg, dt, substeps).z as f64;
    }
    r
}

/// Accumulates the readings of one sample window.
#[derive(Debug, Clone, Default)]
pub struct Window {
    sum: Reading,
    last: Reading,
    n: usize,
}

impl Window {
    /// Add one step's reading.
    pub fn push(&mut self, r: &Reading) {
        for (s, v) in self.sum.torque.iter_mut().zip(r.torque) {
            *s += v;
        }
        for (s, v) in self.sum.grf.iter_mut().zip(r.grf) {
            *s += v;
        }
        self.last = *r;
        self.n += 1;
    }

    /// The window's sample (GRF clipped at 0), and reset for the next window.
    pub fn take(&mut self, sampling: Sampling) -> Reading {
        let mut out = match sampling {
            Sampling::Instant => self.last,
            Sampling::Mean => {
                let k = 1.0 / self.n.max(1) as f64;
                let mut m = self.sum;
                m.torque.iter_mut().for_each(|v| *v *= k);
                m.grf.iter_mut().for_each(|v| *v *= k);
                m
            }
        };
        out.grf.iter_mut().for_each(|v| *v = v.max(0.0));
        *self = Window::default();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_mean_and_instant() {
        let mut w = Window::default();
        let mut a = Reading::default();
        a.torque[3] = 1.0;
        a.grf[1] = 2.0;
        let mut b = Reading::default();
        b.torque[3] = 3.0;
        b.grf[1] = -4.0;
        w.push(&a);
        w.push(&b);
        let m = w.clone().take(Sampling::Mean);
        assert_eq!(m.torque[3], 2.0);
        assert_eq!(m.grf[1], 0.0, "negative mean GRF is clipped");
        let i = w.take(Sampling::Instant);
        assert_eq!(i.torque[3], 3.0);
        assert_eq!(i.grf[1], 0.0);
    }
}
