//! What the tests and the sidecar need to know about a run beside the dataset: trunk pose per
//! sample, contacts, a static-balance snapshot of every leg, and the JSON sidecar itself.

use rapier3d::prelude::*;

use super::generate::{SimConfig, RAPIER_VERSION};
use super::params::SimParams;
use super::robot::Robot;
use super::sensors;
use super::servo::Servo;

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
    /// The ground's whole contact force on the foot (normal + friction, the GRF readout),
    /// mean over the run's last sample window, N. A single step's contact impulse is not a
    /// static force: at rest the solver shares a foot's impulse unevenly between successive
    /// steps (one step ≈ 0.5 N, the next ≈ 11 N, every few steps), while the window mean is the
    /// force the leg balances (momentum over the window; docs/robot.md §3).
    pub foot_force: [f64; 3],
    /// The same force in the last physics step alone, N.
    pub foot_force_last_step: [f64; 3],
    /// The true joint torque of hip1, hip2, knee (the gear torque on the child about +axis),
    /// mean over the same window as `foot_force`, N·m.
    pub torque: [f64; 3],
    /// The motor current of hip1, hip2, knee in the last step, A.
    pub current: [f64; 3],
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
    /// Support-centring shift of the foot targets at each sample (forward positive), m.
    pub centring: Vec<f64>,
    /// Vertical component of each foot's contact normal force, window-mean at each sample, N.
    pub contact_normal_z: Vec<[f64; 4]>,
    /// Total robot mass (payload included) at each sample, kg.
    pub mass_at_sample: Vec<f64>,
    /// Commanded gait amplitude at each sample (0 standing, 1 walking).
    pub amplitude: Vec<f64>,
    /// Recorded physics steps in which a collider other than a foot touched the ground.
    pub link_contact_steps: usize,
    /// Physics steps recorded.
    pub recorded_steps: usize,
    /// Total robot mass with the initial payload, kg.
    pub mass_kg: f64,
    /// Gravity, m/s².
    pub gravity: f64,
    /// Static-balance inputs per leg at the last step.
    pub snapshot: [LegSnapshot; 4],
}

/// World-frame f64 copy of a vector.
pub fn v3(v: Vec3) -> [f64; 3] {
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

/// Add each foot's vertical contact normal force to `sum`; true if any other collider touches
/// the ground (a contact point at distance ≤ 0).
pub fn ground_contacts(world: &PhysicsWorld, robot: &Robot, dt: f64, sum: &mut [f64; 4]) -> bool {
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

/// The static-balance snapshot of leg `leg` (servos in data order).
/// `foot_force_mean` is the leg's mean foot force and `torque_mean` the 12 mean gear torques
/// over the last sample window.
#[allow(clippy::too_many_arguments)]
pub fn snapshot(world: &PhysicsWorld, robot: &Robot, servos: &[Servo; 12], leg: usize, p: &SimParams, ground_normal: Vec3, foot_force_mean: [f64; 3], torque_mean: &[f64; 12]) -> LegSnapshot {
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
        s.torque[j] = torque_mean[3 * leg + j];
        s.current[j] = servos[3 * leg + j].current;
    }
    let centre = world.bodies[h.links[2]].position().transform_point(h.foot_local);
    s.foot_centre = v3(centre);
    s.contact_point = v3(centre - ground_normal * p.foot_radius_m as f32);
    s.foot_force = foot_force_mean;
    s.foot_force_last_step = v3(sensors::foot_force(world, robot, leg, p.dt_s, p.substeps));
    if let Some(pair) = world.contact_pair(robot.ground, h.foot_collider) {
        let sign = if pair.collider1 == robot.ground { 1.0 } else { -1.0 };
        s.contact_normal_force = v3(pair.total_impulse() * (sign / p.dt_s) as f32);
    }
    s
}

/// The JSON sidecar: everything `reproduce --regenerate-datasets` needs, and how it was made.
pub fn sidecar(cfg: &SimConfig, diag: &Diagnostics, extra_columns: &[&str]) -> serde_json::Value {
    let m = cfg.params.servo.motor();
    let slope = cfg.terrain.radians();
    let tilt = diag.trunk_rpy.iter().map(|r| r[0].abs().max((r[1] + slope).abs())).fold(0.0f64, f64::max).to_degrees();
    let mut side = serde_json::json!({
        "generator": "resbench simulate",
        "version": env!("CARGO_PKG_VERSION"),
        "physics": format!("rapier3d {RAPIER_VERSION} (f32, enhanced-determinism, single-threaded)"),
        "robot": format!("Lilibot-like quadruped, 13 bodies, {}, {}", cfg.params.actuator.describe(), cfg.params.feet.describe()),
        "terrain": cfg.terrain,
        "slope_deg": cfg.terrain.degrees(),
        "samples": cfg.samples,
        "sample_period_s": cfg.params.sample_period_s,
        "seed": cfg.seed,
        "sampling": cfg.sampling,
        "torque_readout": cfg.params.torque_readout.describe(),
        "grf_readout": sensors::GRF_READOUT,
        "torque_sign": "torque on the child link about the joint's +axis (hip1 +x, hip2/knee +y of the trunk)",
        "leg_order": ["FR", "HR", "FL", "HL"],
        "extra_columns": extra_columns,
        "warmup_dropped_s": cfg.params.warmup_s,
        "mass_kg": diag.mass_kg,
        "servo_derived": {
            "resistance_ohm": m.resistance_ohm,
            "back_emf_v_s_per_rad": m.km,
            "gear_efficiency": m.efficiency,
            "reflected_inertia_kg_m2": m.inertia,
        },
        "link_ground_contact_steps": diag.link_contact_steps,
        "max_tilt_deg": tilt,
        "params": cfg.params,
        "conditions": cfg.conditions,
    });
    if let (Some(rung), Some(map)) = (super::ladder::identify(cfg), side.as_object_mut()) {
        map.insert("ladder".into(), rung);
    }
    side
}
