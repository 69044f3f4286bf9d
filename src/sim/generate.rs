//! `generate`: run the robot and record a dataset (docs/robot.md §7 Datasets).
//!
//! Time line: t = 0 the robot is placed `CLEARANCE_M` above the ground in its nominal pose;
//! it stands for `stand_s`, ramps the gait in over `ramp_s`, and everything before `warmup_s`
//! is dropped. Sample k (k = 0 … n−1) is taken at simulated time warmup_s + (k+1)·Δ, from the
//! window of the Δ / dt physics steps before it, and written with t_s = k·Δ.
//!
//! Every physics step: the gait turns the command into 12 joint goals; each servo model reads
//! its joint angle, runs its position loop and motor side against the gear torque of the last
//! step and sets the joint's gear spring to its engaged flank (servo.rs); pushes act on the
//! trunk; rapier steps; the gear torques it applied are read back (motor impulse × substeps / dt).
//!
//! Deterministic: the physics runs single-threaded with rapier's `enhanced-determinism`, and
//! every random draw (torque noise, schedules, rough ground, friction patches, disturbances)
//! comes from `seed` through `seed::rng(seed, Purpose::Sim)` and its numbered sub-streams.
//! Same config → byte-identical CSV.

use ndarray::{Array1, Array2};
use rand_distr::{Distribution, Normal};
use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

use super::actuator::{Actuator, Feet};
use super::commands::CommandSchedule;
use super::conditions::{Conditions, Schedule};
use super::diagnostics::{ground_contacts, roll_pitch_yaw, sidecar, snapshot, v3, Diagnostics};
use super::disturbances::Disturbances;
use super::gait::{Gait, TrunkFeedback, LATERAL_TRIM_M};
use super::ground::{rough_extent, GroundHooks};
use super::params::SimParams;
use super::robot::{self, Robot};
use super::sensors::{self, SamplingSpec, Window};
use super::servo::{encoder_counts, Servo, ENCODER_COUNTS};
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
/// The extra CSV columns: the commanded gait phase of FR (and HL), cycles in [0, 1), and the
/// command (speed m/s, frequency Hz, turn rate rad/s, duty, amplitude).
pub const EXTRA_COLUMNS: [&str; 6] = ["cmd_phase", "cmd_speed_m_s", "cmd_freq_hz", "cmd_turn_rad_s", "cmd_duty", "cmd_amplitude"];

/// Everything that determines a dataset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimConfig {
    /// Robot, servo, gait and integrator figures.
    pub params: SimParams,
    /// Harder and realistic conditions (all off by default).
    pub conditions: Conditions,
    /// The ground.
    pub terrain: Terrain,
    /// Number of samples recorded after the warm-up.
    pub samples: usize,
    /// Master seed (every random draw of the run).
    pub seed: u64,
    /// Window mean or instantaneous sampling, per channel kind.
    pub sampling: SamplingSpec,
}

impl SimConfig {
    /// Defaults for `terrain`, `samples`, `seed`.
    pub fn new(terrain: Terrain, samples: usize, seed: u64) -> Self {
        SimConfig { params: SimParams::default(), conditions: Conditions::default(), terrain, samples, seed, sampling: SamplingSpec::default() }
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

    /// How far along +x the robot may walk, m (sizes rough ground).
    pub fn walk_length_m(&self) -> f64 {
        let v = match &self.conditions.commands {
            Some(c) => c.speed_m_s[1],
            None => self.params.target_speed_m_s,
        };
        let top = v * (1.0 + self.conditions.speed_change) * self.params.stride_scale_range[1];
        top * self.duration_s() + 1.0
    }
}

/// One joint's angle q, speed q̇ and world axis.
pub fn joint_state(world: &PhysicsWorld, h: ImpulseJointHandle) -> (f64, f64, Vec3) {
    let Some(j) = world.impulse_joints.get(h) else { return (0.0, 0.0, Vec3::X) };
    let (b1, b2) = (&world.bodies[j.body1()], &world.bodies[j.body2()]);
    let r1 = *b1.rotation() * j.data.local_frame1.rotation;
    let r2 = *b2.rotation() * j.data.local_frame2.rotation;
    let rel = r1.inverse() * r2;
    let half = (rel.x as f64).clamp(-1.0, 1.0).asin();
    let q = if rel.w < 0.0 { -2.0 * half } else { 2.0 * half };
    let axis = r1 * Vec3::X;
    let qdot = axis.dot(b2.angvel() - b1.angvel()) as f64;
    (q, qdot, axis)
}

/// The torque joint `h`'s motor (the servo's gear spring, or the position joint's motor)
/// applied to its child in the last step, about +axis, N·m (the motor impulse is the last
/// sub-step's, on body 1 about −axis).
pub fn gear_torque(world: &PhysicsWorld, h: ImpulseJointHandle, p: &SimParams) -> f64 {
    world.impulse_joints.get(h).map(|j| -(j.data.motors[JointAxis::AngX as usize].impulse as f64) * p.substeps as f64 / p.dt_s).unwrap_or(0.0)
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
    let ip = &mut world.integration_parameters;
    ip.dt = p.dt_s as f32;
    ip.num_solver_iterations = p.substeps;
    ip.num_internal_pgs_iterations = p.pgs_iterations;
    ip.warmstart_joints = p.warmstart_joints;
    // One friction constraint per contact point (a foot sphere has one): rapier then writes
    // each point's step-total friction impulse, the GRF readout's friction part (sensors.rs).
    // For the single-point foot contacts it solves the same as the default simplified model.
    ip.friction_model = FrictionModel::Coulomb;
    // Rubber feet: the foot's contact spring (docs/robot.md §4); rigid feet keep rapier's
    // default regularisation for contacts with a fixed body (`actuator::Feet`).
    if p.feet == Feet::Rubber {
        ip.static_contact_softness = SpringCoefficients::new(p.foot_contact_hz as f32, p.foot_contact_damping_ratio as f32);
    }
    // A recycled contact keeps stale user-facing impulses: the GRF readout needs fresh ones.
    ip.contact_recycling = false;
    let friction = c.ground_friction.unwrap_or(p.ground_friction);
    let length = cfg.walk_length_m();
    let robot = robot::build(&mut world, p, cfg.terrain, cfg.seed, length, c.payload_kg, friction, CLEARANCE_M);
    let hooks = GroundHooks { patches: c.friction_patches.map(|f| (f, cfg.seed)), foot_friction: p.foot_friction, ground: robot.ground };
    let forward = Rotation::from_axis_angle(Vec3::Y, cfg.terrain.pitch_about_y() as f32) * Vec3::X;

    let mut gait = Gait::new(p);
    let schedule = Schedule::new(c, cfg.seed, cfg.duration_s());
    let (commands, lateral_m) = match &c.commands {
        Some(cp) => (
            CommandSchedule::draw(cp, cfg.seed, cfg.duration_s(), p.warmup_s, (p.target_speed_m_s, p.gait_frequency_hz, p.duty_factor)),
            cp.lateral_trim_m,
        ),
        None => (CommandSchedule::constant(p.target_speed_m_s, p.gait_frequency_hz, p.duty_factor), LATERAL_TRIM_M),
    };
    let disturbances = Disturbances::draw(c.pushes.as_ref(), c.payload_steps.as_ref(), cfg.seed, p.warmup_s, cfg.duration_s());
    let mut noise_rng = rng(cfg.seed, Purpose::Sim);
    let sigma = c.torque_noise_pct / 100.0 * p.servo.stall_torque_nm;
    let noise = Normal::new(0.0, sigma.max(0.0)).map_err(|e| Error::param("torque_noise_pct", c.torque_noise_pct, &e.to_string()))?;
    let motor = p.servo.motor();
    let mut servos = [Servo::at(0.0); 12];
    let mut payload = c.payload_kg;

    let sps = p.steps_per_sample();
    let reads = sensors::bus_read_steps(sps, p.servo.bus_read_interval_s, p.dt_s);
    let warm_steps = (p.warmup_s / p.dt_s).round() as usize;
    let total_steps = warm_steps + cfg.samples * sps;
    let n = cfg.samples;
    let mut torques = Array2::<f64>::zeros((n, 12));
    let mut grf = Array2::<f64>::zeros((n, 4));
    let mut extra: Vec<Vec<f64>> = vec![Vec::with_capacity(n); EXTRA_COLUMNS.len()];
    let mut diag = Diagnostics {
        trunk_pos: Vec::with_capacity(n),
        trunk_rpy: Vec::with_capacity(n),
        stride_scale: Vec::with_capacity(n),
        contact_normal_z: Vec::with_capacity(n),
        mass_at_sample: Vec::with_capacity(n),
        amplitude: Vec::with_capacity(n),
        mass_kg: robot.mass_kg,
        gravity: p.gravity_m_s2,
        ..Diagnostics::default()
    };
    let (x_range, half_width) = rough_extent(length);
    let mut window = Window::default();
    let mut grf_sensor = sensors::GrfSensor::new(p.grf_sensor_cutoff_hz, p.dt_s);
    let mut contact_sum = [0.0f64; 4];
    let mut currents = [0.0f64; 12];
    let mut applied = [0.0f64; 12];
    let mut measured_q = [0.0f64; 12];
    let mut last_window_force = [[0.0f64; 3]; 4];
    let mut last_window_torque = [0.0f64; 12];
    let mut k = 0usize;
    for step in 1..=total_steps {
        let t = step as f64 * p.dt_s;
        let trunk = &world.bodies[robot.trunk];
        let rpy = roll_pitch_yaw(*trunk.rotation());
        let pos = trunk.translation();
        if matches!(cfg.terrain, Terrain::Rough { .. }) && !((x_range[0] as f32..x_range[1] as f32).contains(&pos.x) && pos.y.abs() < half_width as f32) {
            return Err(Error::numerical("sim::generate", format!("the robot left the rough ground at t = {t:.2} s (x = {:.2} m, y = {:.2} m)", pos.x, pos.y)));
        }
        let fb = TrunkFeedback {
            forward_speed: trunk.linvel().dot(forward) as f64,
            yaw: rpy[2],
            pitch: rpy[1],
            roll: rpy[0],
            yaw_rate: trunk.angvel().z as f64,
            lateral: pos.y as f64,
            joint_angles: measured_q,
        };
        let (ff, vf) = schedule.at(t);
        let cmd = commands.at(t);
        gait.step(p, t, p.dt_s, &cmd, ff, vf, lateral_m, fb);
        // servos: read the joints, run the loops, set the gear springs
        let (kg, cg) = (p.servo.gear_stiffness_nm_per_rad as f32, p.servo.gear_damping_nms_per_rad as f32);
        for (leg, handles) in robot.legs.iter().enumerate() {
            for (j, h) in handles.joints.iter().enumerate() {
                let i = 3 * leg + j;
                let (q, _, _) = joint_state(&world, *h);
                if let Actuator::PositionJoint(pj) = p.actuator {
                    // the paper's joint: the solver regulates it towards the goal (actuator.rs);
                    // the controller reads the simulator's joint angle, unquantised
                    measured_q[i] = q;
                    if let Some(joint) = world.impulse_joints.get_mut(*h, false) {
                        let v = pj.target_speed(gait.targets()[i], q);
                        joint.data.set_motor_velocity(JointAxis::AngX, v as f32, pj.motor_damping_nms_per_rad as f32);
                    }
                    continue;
                }
                measured_q[i] = encoder_counts(q) * std::f64::consts::TAU / ENCODER_COUNTS;
                let v = servos[i].voltage(&p.servo, gait.targets()[i], q, p.dt_s);
                let tau = servos[i].gear_torque;
                servos[i].drive(&p.servo, &motor, v, tau, p.dt_s);
                currents[i] = servos[i].current;
                let flank = servos[i].flank(&p.servo, q);
                if let Some(joint) = world.impulse_joints.get_mut(*h, false) {
                    match flank {
                        Some((rest, speed)) => joint.data.set_motor(JointAxis::AngX, rest as f32, speed as f32, kg, cg),
                        None => joint.data.set_motor(JointAxis::AngX, 0.0, 0.0, 0.0, 0.0),
                    };
                }
            }
        }
        let push = disturbances.push_at(t);
        let trunk = &mut world.bodies[robot.trunk];
        trunk.reset_forces(false);
        trunk.add_force(Vec3::new(push[0] as f32, push[1] as f32, 0.0), true);
        let m = disturbances.payload_at(t, c.payload_kg);
        if m != payload {
            payload = m;
            trunk.set_additional_mass(m as f32, true);
        }
        world.step_with_events(&hooks, &());
        if !world.quarantine().is_empty() {
            return Err(Error::numerical("sim::generate", format!("the physics state became non-finite at t = {t:.3} s")));
        }
        for (leg, handles) in robot.legs.iter().enumerate() {
            for (j, h) in handles.joints.iter().enumerate() {
                let tau = gear_torque(&world, *h, p);
                servos[3 * leg + j].gear_torque = tau;
                applied[3 * leg + j] = tau;
            }
        }
        // the foot force sensors run all the time, warm-up included
        let grf_out = grf_sensor.step(&sensors::read_grf(&world, &robot, p.dt_s, p.substeps));
        if step <= warm_steps {
            continue;
        }
        if step + sps > total_steps {
            for (leg, f) in last_window_force.iter_mut().enumerate() {
                let v = sensors::foot_force(&world, &robot, leg, p.dt_s, p.substeps);
                *f = [f[0] + v.x as f64 / sps as f64, f[1] + v.y as f64 / sps as f64, f[2] + v.z as f64 / sps as f64];
            }
            for (m, s) in last_window_torque.iter_mut().zip(&servos) {
                *m += s.gear_torque / sps as f64;
            }
        }
        window.push(&currents, &applied, &grf_out, &reads);
        diag.recorded_steps += 1;
        if ground_contacts(&world, &robot, p.dt_s, &mut contact_sum) {
            diag.link_contact_steps += 1;
        }
        if (step - warm_steps).is_multiple_of(sps) {
            let s = window.take(cfg.sampling, p.torque_readout, &p.servo);
            for (i, v) in s.torque.iter().enumerate() {
                torques[[k, i]] = if sigma > 0.0 { v + noise.sample(&mut noise_rng) } else { *v };
            }
            for (i, v) in s.grf.iter().enumerate() {
                grf[[k, i]] = *v;
            }
            for (col, v) in extra.iter_mut().zip([gait.leg_phase(0), cmd.speed_m_s * vf, cmd.frequency_hz * ff, cmd.turn_rate_rad_s, cmd.duty, cmd.amplitude]) {
                col.push(v);
            }
            let trunk = &world.bodies[robot.trunk];
            diag.trunk_pos.push(v3(trunk.translation()));
            diag.trunk_rpy.push(roll_pitch_yaw(*trunk.rotation()));
            diag.stride_scale.push(gait.stride_scale());
            diag.centring.push(gait.centring());
            diag.contact_normal_z.push(contact_sum.map(|v| v / sps as f64));
            diag.mass_at_sample.push(robot.mass_kg - c.payload_kg + payload);
            diag.amplitude.push(cmd.amplitude);
            contact_sum = [0.0; 4];
            k += 1;
            progress(k);
        }
    }
    let normal = Rotation::from_axis_angle(Vec3::Y, cfg.terrain.pitch_about_y() as f32) * Vec3::Z;
    diag.snapshot = core::array::from_fn(|leg| snapshot(&world, &robot, &servos, leg, p, normal, last_window_force[leg], &last_window_torque));
    let t_s = Array1::from_shape_fn(n, |i| i as f64 * p.sample_period_s);
    let mut ds = Dataset::new(format!("resbench simulate ({})", cfg.terrain.label()), t_s, torques, grf);
    ds.extra = EXTRA_COLUMNS.iter().map(|s| s.to_string()).zip(extra).collect();
    ds.sidecar = Some(sidecar(cfg, &diag, &EXTRA_COLUMNS));
    Ok((ds, diag))
}

/// The robot as built (for tests that need its handles).
pub fn build_robot(world: &mut PhysicsWorld, cfg: &SimConfig) -> Robot {
    robot::build(world, &cfg.params, cfg.terrain, cfg.seed, cfg.walk_length_m(), cfg.conditions.payload_kg, cfg.params.ground_friction, CLEARANCE_M)
}
