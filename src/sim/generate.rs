//! `generate`: run the robot and record a dataset (docs/protocol.md §1).
//!
//! Time line: t = 0 the robot is placed `CLEARANCE_M` above the ground in its nominal pose;
//! it stands for `stand_s`, ramps the gait in over `ramp_s`, and everything before `warmup_s`
//! is dropped. Sample k (k = 0 … n−1) is taken at simulated time warmup_s + (k+1)·Δ, from the
//! window of the Δ / dt physics steps before it, and written with t_s = k·Δ.
//!
//! Deterministic: the physics runs single-threaded with rapier's `enhanced-determinism`, and
//! the only randomness (torque noise, frequency/speed schedule) comes from `seed` through
//! `seed::rng(seed, Purpose::Sim)` and its sub-stream `conditions::SCHEDULE_STREAM`. Same
//! config → byte-identical CSV.

use ndarray::{Array1, Array2};
use rand_distr::{Distribution, Normal};
use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

use super::conditions::{Conditions, Schedule};
use super::gait::{Gait, TrunkFeedback};
use super::params::SimParams;
use super::robot::{self, Robot};
use super::sensors::{self, Reading, Sampling, Window};
use super::terrain::Terrain;
use crate::data::Dataset;
use crate::error::{Error, Result};
use crate::seed::{rng, Purpose};

/// Height above the ground at which the robot is dropped, m.
pub const CLEARANCE_M: f64 = 0.002;
/// The rapier3d version this generator was written and checked against (Cargo.toml).
pub const RAPIER_VERSION: &str = "0.36.1";
/// Most samples one run may produce (≈ 14 simulated hours at 50 ms).
pub const MAX_SAMPLES: usize = 1_000_000;

/// Everything that determines a dataset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimConfig {
    /// Robot, servo, gait and integrator figures.
    pub params: SimParams,
    /// Harder conditions (all off by default).
    pub conditions: Conditions,
    /// The ground.
    pub terrain: Terrain,
    /// Number of samples recorded after the warm-up.
    pub samples: usize,
    /// Master seed (torque noise and the frequency/speed schedule).
    pub seed: u64,
    /// Window mean or instantaneous sampling.
    pub sampling: Sampling,
}

impl SimConfig {
    /// Defaults for `terrain`, `samples`, `seed`.
    pub fn new(terrain: Terrain, samples: usize, seed: u64) -> Self {
        SimConfig { params: SimParams::default(), conditions: Conditions::default(), terrain, samples, seed, sampling: Sampling::Mean }
    }

    /// Check everything before running.
    pub fn validate(&self) -> Result<()> {
        self.params.validate()?;
        self.conditions.validate()?;
        if self.samples == 0 || self.samples > MAX_SAMPLES {
            return Err(Error::param("samples", self.samples, &format!("an integer in [1, {MAX_SAMPLES}]")));
        }
        Ok(())
    }

    /// Simulated duration of the whole run, warm-up included, s.
    pub fn duration_s(&self) -> f64 {
        self.params.warmup_s + self.samples as f64 * self.params.sample_period_s
    }
}

/// The static-balance inputs of one leg at the end of a run (world frame, SI units).
#[derive(Debug, Clone, Copy, Default)]
pub struct LegSnapshot {
    /// hip1, hip2, knee joint points.
    pub joint_point: [[f64; 3]; 3],
    /// hip1, hip2, knee joint axes (unit, as fixed in the parent).
    pub joint_axis: [[f64; 3]; 3],
    /// Centres of mass of hip link, femur, tibia.
    pub link_com: [[f64; 3]; 3],
    /// Masses of hip link, femur, tibia, kg.
    pub link_mass: [f64; 3],
    /// Centre of the foot sphere, m.
    pub foot_centre: [f64; 3],
    /// Point of the foot sphere touching the ground (centre − radius · ground normal), m.
    pub contact_point: [f64; 3],
    /// The ground's whole contact force on the foot (normal + friction, the GRF readout), N.
    pub foot_force: [f64; 3],
    /// The last step's torque readout of hip1, hip2, knee (on the child, about +axis), N·m.
    pub torque: [f64; 3],
    /// The ground contact's normal force on the foot (pair total impulse / dt), N.
    pub contact_normal_force: [f64; 3],
}

/// What the tests and the sidecar need to know about a run, beside the dataset.
#[derive(Debug, Clone, Default)]
pub struct Diagnostics {
    /// Trunk centre position at each sample, world, m.
    pub trunk_pos: Vec<[f64; 3]>,
    /// Trunk roll, pitch, yaw at each sample (ZYX, world), rad.
    pub trunk_rpy: Vec<[f64; 3]>,
    /// Speed-trim stride scale at each sample.
    pub stride_scale: Vec<f64>,
    /// Vertical component of each foot's contact normal force, window-mean at each sample, N.
    pub contact_normal_z: Vec<[f64; 4]>,
    /// Recorded physics steps in which a collider other than a foot touched the ground.
    pub link_contact_steps: usize,
    /// Physics steps recorded.
    pub recorded_steps: usize,
    /// Total robot mass with payload, kg.
    pub mass_kg: f64,
    /// Gravity, m/s².
    pub gravity: f64,
    /// Static-balance inputs per leg at the last step.
    pub snapshot: [LegSnapshot; 4],
}

fn v3(v: Vec3) -> [f64; 3] {
    [v.x as f64, v.y as f64, v.z as f64]
}

/// Roll, pitch, yaw (ZYX) of a rotation.
pub fn roll_pitch_yaw(q: Rotation) -> [f64; 3] {
    let (x, y, z) = (q * Vec3::X, q * Vec3::Y, q * Vec3::Z);
    let roll = (y.z as f64).atan2(z.z as f64);
    let pitch = (-(x.z as f64)).clamp(-1.0, 1.0).asin();
    let yaw = (x.y as f64).atan2(x.x as f64);
    [roll, pitch, yaw]
}

/// Generate a dataset; `progress` is called with the number of samples done.
pub fn generate(cfg: &SimConfig, progress: impl FnMut(usize)) -> Result<Dataset> {
    generate_with_diagnostics(cfg, progress).map(|(ds, _)| ds)
}

/// Generate a dataset and the run's diagnostics.
pub fn generate_with_diagnostics(cfg: &SimConfig, mut progress: impl FnMut(usize)) -> Result<(Dataset, Diagnostics)> {
    cfg.validate()?;
    let p = &cfg.params;
    let c = &cfg.conditions;
    let mut world = PhysicsWorld::new();
    world.gravity = Vec3::new(0.0, 0.0, -p.gravity_m_s2 as f32);
    world.integration_parameters.dt = p.dt_s as f32;
    world.integration_parameters.num_solver_iterations = p.substeps;
    world.integration_parameters.num_internal_pgs_iterations = p.pgs_iterations;
    world.integration_parameters.warmstart_joints = p.warmstart_joints;
    // A recycled contact keeps stale user-facing impulses: the GRF readout needs fresh ones.
    world.integration_parameters.contact_recycling = false;
    let friction = c.ground_friction.unwrap_or(p.ground_friction);
    let robot = robot::build(&mut world, p, cfg.terrain, c.payload_kg, friction, CLEARANCE_M);
    let forward = Rotation::from_axis_angle(Vec3::Y, cfg.terrain.pitch_about_y() as f32) * Vec3::X;

    let mut gait = Gait::new(p);
    let schedule = Schedule::new(c, cfg.seed, cfg.duration_s());
    let mut noise_rng = rng(cfg.seed, Purpose::Sim);
    let sigma = c.torque_noise_pct / 100.0 * p.servo_max_torque_nm;
    let noise = Normal::new(0.0, sigma.max(0.0)).map_err(|e| Error::param("torque_noise_pct", c.torque_noise_pct, &e.to_string()))?;

    let sps = p.steps_per_sample();
    let warm_steps = (p.warmup_s / p.dt_s).round() as usize;
    let total_steps = warm_steps + cfg.samples * sps;
    let n = cfg.samples;
    let mut torques = Array2::<f64>::zeros((n, 12));
    let mut grf = Array2::<f64>::zeros((n, 4));
    let mut diag = Diagnostics {
        trunk_pos: Vec::with_capacity(n),
        trunk_rpy: Vec::with_capacity(n),
        stride_scale: Vec::with_capacity(n),
        contact_normal_z: Vec::with_capacity(n),
        mass_kg: robot.mass_kg,
        gravity: p.gravity_m_s2,
        ..Diagnostics::default()
    };
    let (stiff, damp) = (p.servo_stiffness_nm_per_rad as f32, p.servo_damping_nms_per_rad as f32);
    let mut window = Window::default();
    let mut contact_sum = [0.0f64; 4];
    let mut k = 0usize;
    for step in 1..=total_steps {
        let t = step as f64 * p.dt_s;
        let trunk = &world.bodies[robot.trunk];
        let rpy = roll_pitch_yaw(*trunk.rotation());
        let fb = TrunkFeedback {
            forward_speed: trunk.linvel().dot(forward) as f64,
            yaw: rpy[2],
            pitch: rpy[1],
            yaw_rate: trunk.angvel().z as f64,
            lateral: trunk.translation().y as f64,
        };
        let (ff, vf) = schedule.at(t);
        gait.step(p, t, p.dt_s, ff, vf, fb);
        for (leg, handles) in robot.legs.iter().enumerate() {
            for (j, h) in handles.joints.iter().enumerate() {
                if let Some(joint) = world.impulse_joints.get_mut(*h, false) {
                    joint.data.set_motor_position(JointAxis::AngX, gait.targets()[3 * leg + j] as f32, stiff, damp);
                }
            }
        }
        world.step();
        if !world.quarantine().is_empty() {
            return Err(Error::numerical("sim::generate", format!("the physics state became non-finite at t = {t:.3} s")));
        }
        if step <= warm_steps {
            continue;
        }
        let reading = sensors::read(&world, &robot, p.dt_s, p.substeps);
        window.push(&reading);
        diag.recorded_steps += 1;
        if ground_contacts(&world, &robot, p.dt_s, &mut contact_sum) {
            diag.link_contact_steps += 1;
        }
        if (step - warm_steps) % sps == 0 {
            let s: Reading = window.take(cfg.sampling);
            for (i, v) in s.torque.iter().enumerate() {
                torques[[k, i]] = if sigma > 0.0 { v + noise.sample(&mut noise_rng) } else { *v };
            }
            for (i, v) in s.grf.iter().enumerate() {
                grf[[k, i]] = *v;
            }
            let trunk = &world.bodies[robot.trunk];
            diag.trunk_pos.push(v3(trunk.translation()));
            diag.trunk_rpy.push(roll_pitch_yaw(*trunk.rotation()));
            diag.stride_scale.push(gait.stride_scale());
            diag.contact_normal_z.push(contact_sum.map(|v| v / sps as f64));
            contact_sum = [0.0; 4];
            k += 1;
            progress(k);
        }
    }
    let normal = Rotation::from_axis_angle(Vec3::Y, cfg.terrain.pitch_about_y() as f32) * Vec3::Z;
    diag.snapshot = core::array::from_fn(|leg| snapshot(&world, &robot, leg, p, normal));
    let t_s = Array1::from_shape_fn(n, |i| i as f64 * p.sample_period_s);
    let mut ds = Dataset::new(format!("resbench simulate ({})", cfg.terrain.label()), t_s, torques, grf);
    ds.sidecar = Some(sidecar(cfg, &diag));
    Ok((ds, diag))
}

/// Add each foot's vertical contact normal force to `sum`; true if any other collider touches
/// the ground (a contact point at distance ≤ 0).
fn ground_contacts(world: &PhysicsWorld, robot: &Robot, dt: f64, sum: &mut [f64; 4]) -> bool {
    let mut link_contact = false;
    for pair in world.contact_pairs_with(robot.ground) {
        let other = if pair.collider1 == robot.ground { pair.collider2 } else { pair.collider1 };
        if let Some(leg) = robot.legs.iter().position(|l| l.foot_collider == other) {
            sum[leg] += (pair.total_impulse().z as f64).abs() / dt;
        } else if pair.manifolds().iter().any(|m| m.points.iter().any(|pt| pt.dist <= 0.0)) {
            link_contact = true;
        }
    }
    link_contact
}

fn snapshot(world: &PhysicsWorld, robot: &Robot, leg: usize, p: &SimParams, ground_normal: Vec3) -> LegSnapshot {
    let h = &robot.legs[leg];
    let mut s = LegSnapshot::default();
    for j in 0..3 {
        if let Some(joint) = world.impulse_joints.get(h.joints[j]) {
            let parent = &world.bodies[joint.body1()];
            let f1 = joint.data.local_frame1;
            s.joint_point[j] = v3(parent.position().transform_point(f1.translation));
            s.joint_axis[j] = v3(*parent.rotation() * (f1.rotation * Vec3::X));
        }
        let b = &world.bodies[h.links[j]];
        s.link_com[j] = v3(b.center_of_mass());
        s.link_mass[j] = b.mass() as f64;
        s.torque[j] = sensors::joint_torque(world, robot, leg, j, p.dt_s, p.substeps);
    }
    let centre = world.bodies[h.links[2]].position().transform_point(h.foot_local);
    s.foot_centre = v3(centre);
    s.contact_point = v3(centre - ground_normal * p.foot_radius_m as f32);
    s.foot_force = v3(sensors::foot_force(world, robot, leg, p.dt_s, p.substeps));
    if let Some(pair) = world.contact_pair(robot.ground, h.foot_collider) {
        let sign = if pair.collider1 == robot.ground { 1.0 } else { -1.0 };
        s.contact_normal_force = v3(pair.total_impulse() * (sign / p.dt_s) as f32);
    }
    s
}

fn sidecar(cfg: &SimConfig, diag: &Diagnostics) -> serde_json::Value {
    serde_json::json!({
        "generator": "resbench simulate",
        "version": env!("CARGO_PKG_VERSION"),
        "physics": format!("rapier3d {RAPIER_VERSION} (f32, enhanced-determinism, single-threaded)"),
        "robot": "Lilibot-like quadruped, 13 bodies, 12 ForceBased position servos, sphere feet on the tibiae",
        "terrain": cfg.terrain,
        "slope_deg": cfg.terrain.degrees(),
        "samples": cfg.samples,
        "sample_period_s": cfg.params.sample_period_s,
        "seed": cfg.seed,
        "sampling": cfg.sampling,
        "torque_readout": sensors::TORQUE_READOUT,
        "grf_readout": sensors::GRF_READOUT,
        "torque_sign": "torque the servo applies to the child link about the joint's +axis (hip1 +x, hip2/knee +y of the trunk)",
        "leg_order": ["FR", "HR", "FL", "HL"],
        "warmup_dropped_s": cfg.params.warmup_s,
        "mass_kg": diag.mass_kg,
        "link_ground_contact_steps": diag.link_contact_steps,
        "params": cfg.params,
        "conditions": cfg.conditions,
    })
}
