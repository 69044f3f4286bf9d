//! The Lilibot-like robot as rapier bodies and joints (docs/robot.md §1 Robot, §4 Feet and contact).
//!
//! 13 bodies: the trunk box and, per leg, hip link, femur and tibia; the foot sphere is a second
//! collider of the tibia body (its mass adds to the tibia's). Per leg three free revolute
//! impulse joints (hip1 about the trunk's x axis, hip2 and knee about its y axis), each driven
//! by the torque of its servo model (servo.rs, applied by generate.rs). The GRF is read from the foot's ground contact (sensors.rs): a separate foot
//! body on a fixed "sensor" joint was tried first, but its joint impulses did not balance the
//! contact forces horizontally (the 0.01 kg foot body, sign and offset errors of ≈ 0.7 N), and
//! the static torque check against them failed by up to 36 %; against the contact forces the
//! servo torques agree with statics within ≈ 2 % (tests/sim_physics.rs).
//!
//! Geometry in the robot frame (x forward, y left, z up; leg l has hip1 at (±hip_x, ±hip_y, 0)
//! from the trunk centre): hip2 = hip1 + (0, ±hip_lateral_offset, −hip_offset) (outward); knee = hip2 + L₁ (sin α, 0, −cos α)
//! with α the nominal femur angle; foot = knee + L₂ (−sin β, 0, −cos β) with L₁ sin α = L₂ sin β,
//! so the foot is straight below hip2. Every body is built with the same rotation (the
//! terrain's, so the robot stands square to a slope) and its origin at its proximal joint, so
//! all joint angles are 0 in this nominal pose and the gait's targets are offsets from it.
//!
//! Collision: only feet and ground produce contact forces (solver groups); the other links
//! still *detect* contact with the ground (collision groups), so a link that reaches the
//! ground is reported by the diagnostics instead of silently carrying load (a link provably
//! clear of the ground is not even tested, `ground::GroundHooks`). The robot's own links never
//! interact with each other.

use rapier3d::prelude::*;

use super::actuator::Actuator;
use super::ground;
use super::params::SimParams;
use super::terrain::Terrain;

const GROUND: Group = Group::GROUP_1;
const FEET: Group = Group::GROUP_2;
const LINKS: Group = Group::GROUP_3;

/// Largest torque the gear-train spring may carry, N·m (far above the servo's stall torque:
/// the gear train itself does not limit the torque).
pub const GEAR_MAX_TORQUE_NM: f32 = 100.0;

/// Leg position signs in data order FR, HR, FL, HL: (longitudinal, lateral).
pub const LEG_SIGNS: [(f32, f32); 4] = [(1.0, -1.0), (-1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];

/// The handles of one leg.
#[derive(Debug, Clone, Copy)]
pub struct LegHandles {
    /// Hip link, femur, tibia (the three bodies moved by hip1, hip2 and knee).
    pub links: [RigidBodyHandle; 3],
    /// hip1, hip2, knee joints (parent = the proximal body, child = the link itself).
    pub joints: [ImpulseJointHandle; 3],
    /// The parent body of each joint (trunk, hip link, femur).
    pub parents: [RigidBodyHandle; 3],
    /// The foot sphere's centre in the tibia body's frame, m.
    pub foot_local: Vec3,
    /// The foot's collider (on the tibia body).
    pub foot_collider: ColliderHandle,
}

/// The built robot.
#[derive(Debug, Clone)]
pub struct Robot {
    /// The trunk body.
    pub trunk: RigidBodyHandle,
    /// Legs in data order FR, HR, FL, HL.
    pub legs: [LegHandles; 4],
    /// Every collider that must not touch the ground (trunk and links).
    pub link_colliders: Vec<ColliderHandle>,
    /// The ground collider.
    pub ground: ColliderHandle,
    /// Total mass including payload, kg.
    pub mass_kg: f64,
}

/// Nominal (joint angles 0) positions in the robot frame, relative to hip1: hip2, knee, foot;
/// `lateral_sign` is +1 for a left leg, −1 for a right leg.
pub fn nominal_leg_points(p: &SimParams, lateral_sign: f32) -> [Vec3; 3] {
    let a = p.nominal_femur_angle_rad;
    let b = (p.femur_m * a.sin() / p.tibia_m).asin();
    let hip2 = Vec3::new(0.0, lateral_sign * p.hip_lateral_offset_m as f32, -p.hip_offset_m as f32);
    let knee = hip2 + Vec3::new((p.femur_m * a.sin()) as f32, 0.0, (-p.femur_m * a.cos()) as f32);
    let foot = knee + Vec3::new((-p.tibia_m * b.sin()) as f32, 0.0, (-p.tibia_m * b.cos()) as f32);
    [hip2, knee, foot]
}

/// Height of the trunk centre above the ground in the nominal pose, m.
pub fn nominal_height(p: &SimParams) -> f64 {
    -nominal_leg_points(p, 1.0)[2].z as f64 + p.foot_radius_m
}

/// Add the ground and the robot to `world`. The robot starts in its nominal pose, square to the
/// ground, `clearance` metres above it, trunk centre above the world origin. `seed` and
/// `length_m` (how far the robot may walk) shape rough ground.
#[allow(clippy::too_many_arguments)]
pub fn build(world: &mut PhysicsWorld, p: &SimParams, terrain: Terrain, seed: u64, length_m: f64, payload_kg: f64, ground_friction: f64, clearance: f64) -> Robot {
    let rot = Rotation::from_axis_angle(Vec3::Y, terrain.pitch_about_y() as f32);
    let frame = |v: Vec3| rot * v;
    let ground = ground::build(
        world,
        terrain,
        seed,
        length_m,
        ground_friction,
        (
            InteractionGroups::new(GROUND, FEET | LINKS, InteractionTestMode::And),
            InteractionGroups::new(GROUND, FEET, InteractionTestMode::And),
        ),
    );
    let link_groups = (
        InteractionGroups::new(LINKS, GROUND, InteractionTestMode::And),
        InteractionGroups::new(LINKS, Group::NONE, InteractionTestMode::And),
    );
    let h0 = (nominal_height(p) + clearance) as f32;
    let body_at = |world: &mut PhysicsWorld, at: Vec3| {
        world.insert_body(RigidBodyBuilder::dynamic().pose(Pose::from_parts(frame(at), rot)).can_sleep(false))
    };
    let [sx, sy, sz] = p.trunk_size_m.map(|v| v as f32 / 2.0);
    let trunk_at = Vec3::new(0.0, 0.0, h0);
    let trunk = world.insert_body(
        RigidBodyBuilder::dynamic()
            .pose(Pose::from_parts(frame(trunk_at), rot))
            .additional_mass(payload_kg as f32)
            .can_sleep(false),
    );
    let mut link_colliders = Vec::with_capacity(13);
    let link = |b: ColliderBuilder, mass: f64| {
        b.mass(mass as f32).collision_groups(link_groups.0).solver_groups(link_groups.1)
    };
    link_colliders.push(world.insert_collider(link(ColliderBuilder::cuboid(sx, sy, sz), p.trunk_mass_kg), Some(trunk)));
    let r = p.link_radius_m as f32;
    // The joint's motor is the implicit gear-train spring of the servo model (servo.rs), or the
    // paper's position-controlled joint (actuator.rs) with its torque limit; generate.rs sets
    // its rest angle, stiffness and damping every step.
    let max_torque = match p.actuator {
        Actuator::Servo => GEAR_MAX_TORQUE_NM,
        Actuator::PositionJoint(j) => j.max_torque_nm as f32,
    };
    let motor = |axis: Vec3, anchor1: Vec3| {
        RevoluteJointBuilder::new(axis)
            .local_anchor1(anchor1)
            .local_anchor2(Vec3::ZERO)
            .motor_model(MotorModel::ForceBased)
            .motor_position(0.0, 0.0, 0.0)
            .motor_max_force(max_torque)
            .contacts_enabled(false)
    };
    let legs = LEG_SIGNS.map(|(fx, fy)| {
        let hip1_at = Vec3::new(fx * p.hip_x_m as f32, fy * p.hip_y_m as f32, 0.0);
        let [hip2, knee, foot] = nominal_leg_points(p, fy);
        let hip_b = body_at(world, trunk_at + hip1_at);
        link_colliders.push(world.insert_collider(link(ColliderBuilder::capsule_from_endpoints(Vec3::ZERO, hip2, r), p.hip_mass_kg), Some(hip_b)));
        let femur_b = body_at(world, trunk_at + hip1_at + hip2);
        link_colliders.push(world.insert_collider(link(ColliderBuilder::capsule_from_endpoints(Vec3::ZERO, knee - hip2, r), p.femur_mass_kg), Some(femur_b)));
        let tibia_b = body_at(world, trunk_at + hip1_at + knee);
        // The tibia capsule stops one foot radius short of the foot centre, inside the foot sphere's shadow.
        let shin = foot - knee;
        let shin_end = shin * (1.0 - p.foot_radius_m as f32 / shin.length());
        link_colliders.push(world.insert_collider(link(ColliderBuilder::capsule_from_endpoints(Vec3::ZERO, shin_end, r), p.tibia_mass_kg), Some(tibia_b)));
        let foot_collider = world.insert_collider(
            ColliderBuilder::ball(p.foot_radius_m as f32)
                .mass(p.foot_mass_kg as f32)
                .friction(p.foot_friction as f32)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .restitution(0.0)
                .collision_groups(InteractionGroups::new(FEET, GROUND, InteractionTestMode::And))
                .solver_groups(InteractionGroups::new(FEET, GROUND, InteractionTestMode::And))
                .translation(foot - knee),
            Some(tibia_b),
        );
        let j1 = world.insert_impulse_joint(trunk, hip_b, motor(Vec3::X, hip1_at));
        let j2 = world.insert_impulse_joint(hip_b, femur_b, motor(Vec3::Y, hip2));
        let j3 = world.insert_impulse_joint(femur_b, tibia_b, motor(Vec3::Y, knee - hip2));
        LegHandles { links: [hip_b, femur_b, tibia_b], joints: [j1, j2, j3], parents: [trunk, hip_b, femur_b], foot_local: foot - knee, foot_collider }
    });
    let mass_kg = p.robot_mass_kg() + payload_kg;
    Robot { trunk, legs, link_colliders, ground, mass_kg }
}
