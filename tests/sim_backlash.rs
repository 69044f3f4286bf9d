//! A slow joint sweep on the assembled robot shows the servo's backlash as hysteresis
//! (docs/robot.md §2 Servos, "Backlash on the robot").
//!
//! The robot of the dataset generator (`build_robot`, rapier world, the servo models coupled to
//! the free revolute joints exactly as `generate` couples them every step) is held by its
//! trunk, 0.5 m above the ground, with gravity along the trunk's x axis: that is hip1's axis,
//! so gravity has no torque about it and cannot hold one gear flank. FR's hip1 goal sweeps
//! ±10° at 0.1 Hz; the leg's links carry a viscous load (rapier's body damping, the leg moved
//! through a viscous medium), whose torque opposes the motion, so the gear changes flank at
//! every reversal. On the way up the motor side leads the joint by half the backlash plus the
//! gear's elastic deflection, θ_m − q = b/2 + τ/k_g; on the way down it trails by as much.
//! The loop's width at mid-sweep, (θ_m − q)↑ − (θ_m − q)↓, is therefore
//! b + (τ̄↑ − τ̄↓)/k_g with the gear torques rapier applied, and with b = 0 only the elastic part
//! remains. Run with `cargo test --release --test sim_backlash`.

use rapier3d::prelude::*;
use resbench::sim::generate::{build_robot, gear_torque, joint_state};
use resbench::sim::{SimConfig, Terrain};
use resbench::sim::servo::Servo;

/// Sweep amplitude (rad) and frequency (Hz) of FR hip1's goal.
const AMPLITUDE: f64 = 0.1745;
const FREQUENCY: f64 = 0.1;
/// Linear and angular damping of the leg's links, s⁻¹ (≈ 0.2 N·m·s/rad about hip1: a load
/// torque ≈ 0.02 N·m at the mid-sweep speed, 100× the leg's inertia torque there).
const LEG_DAMPING: f32 = 90.0;

/// The mid-sweep means (|θ_m| < A/5) of θ_m − q and of the gear torque, rising and falling,
/// and the largest |θ_m| reached.
struct Loop {
    gap: [f64; 2],
    torque: [f64; 2],
    theta_max: f64,
}

fn sweep(backlash_rad: f64) -> Loop {
    let mut cfg = SimConfig::new(Terrain::Flat, 1, 1);
    cfg.params.servo.backlash_rad = backlash_rad;
    let p = cfg.params.clone();
    let mut world = PhysicsWorld::new();
    // along hip1's axis (the trunk's x): no gravity torque about it, full torque on hip2 and knee
    world.gravity = Vec3::new(-p.gravity_m_s2 as f32, 0.0, 0.0);
    let ip = &mut world.integration_parameters;
    ip.dt = p.dt_s as f32;
    ip.num_solver_iterations = p.substeps;
    ip.num_internal_pgs_iterations = p.pgs_iterations;
    ip.warmstart_joints = p.warmstart_joints;
    let robot = build_robot(&mut world, &cfg);
    let lift = Vec3::new(0.0, 0.0, 0.5);
    let mut bodies = vec![robot.trunk];
    for leg in &robot.legs {
        bodies.extend(leg.links);
    }
    for h in &bodies {
        let b = &mut world.bodies[*h];
        let at = b.translation();
        b.set_translation(at + lift, true);
        if *h != robot.trunk {
            b.set_linear_damping(LEG_DAMPING);
            b.set_angular_damping(LEG_DAMPING);
        }
    }
    world.bodies[robot.trunk].set_body_type(RigidBodyType::Fixed, true);

    let motor = p.servo.motor();
    let (kg, cg) = (p.servo.gear_stiffness_nm_per_rad as f32, p.servo.gear_damping_nms_per_rad as f32);
    let mut servos = [Servo::at(0.0); 12];
    let period = 1.0 / FREQUENCY;
    let steps = (2.0 * period / p.dt_s).round() as usize;
    let (mut gap, mut torque, mut n) = ([0.0f64; 2], [0.0f64; 2], [0usize; 2]);
    let mut theta_max = 0.0f64;
    for step in 0..steps {
        let t = step as f64 * p.dt_s;
        let w = std::f64::consts::TAU * FREQUENCY;
        let mut goals = [0.0f64; 12];
        goals[0] = AMPLITUDE * (w * t).sin();
        // the second cycle, mid-sweep: record FR hip1's state before the step
        let (q0, _, _) = joint_state(&world, robot.legs[0].joints[0]);
        let theta0 = servos[0].theta;
        if t >= period {
            theta_max = theta_max.max(theta0.abs());
            if theta0.abs() < AMPLITUDE / 5.0 {
                let k = if (w * t).cos() > 0.0 { 0 } else { 1 };
                gap[k] += theta0 - q0;
                torque[k] += servos[0].gear_torque;
                n[k] += 1;
            }
        }
        // the generator's per-step coupling (generate.rs): position loop, motor side against
        // the last step's gear torque, the engaged flank as rapier's gear spring
        for (leg, handles) in robot.legs.iter().enumerate() {
            for (j, h) in handles.joints.iter().enumerate() {
                let i = 3 * leg + j;
                let (q, _, _) = joint_state(&world, *h);
                let v = servos[i].voltage(&p.servo, goals[i], q, p.dt_s);
                let tau = servos[i].gear_torque;
                servos[i].drive(&p.servo, &motor, v, tau, p.dt_s);
                let flank = servos[i].flank(&p.servo, q);
                let joint = world.impulse_joints.get_mut(*h, false).unwrap();
                match flank {
                    Some((rest, speed)) => joint.data.set_motor(JointAxis::AngX, rest as f32, speed as f32, kg, cg),
                    None => joint.data.set_motor(JointAxis::AngX, 0.0, 0.0, 0.0, 0.0),
                };
            }
        }
        world.step();
        for (leg, handles) in robot.legs.iter().enumerate() {
            for (j, h) in handles.joints.iter().enumerate() {
                servos[3 * leg + j].gear_torque = gear_torque(&world, *h, &p);
            }
        }
    }
    assert!(n[0] > 100 && n[1] > 100, "mid-sweep samples rising/falling: {n:?}");
    Loop { gap: [gap[0] / n[0] as f64, gap[1] / n[1] as f64], torque: [torque[0] / n[0] as f64, torque[1] / n[1] as f64], theta_max }
}

#[test]
fn slow_sweep_on_the_robot_shows_the_backlash_as_hysteresis() {
    let servo = resbench::sim::ServoParams::default();
    let b = servo.backlash_rad;
    let k = servo.gear_stiffness_nm_per_rad;
    for backlash in [b, 0.0] {
        let l = sweep(backlash);
        // the servo follows the sweep: its motor side reaches the amplitude within the
        // position loop's friction dead band (τ_c over the P gain's ≈ 0.03 N·m per count)
        assert!(l.theta_max > 0.9 * AMPLITUDE && l.theta_max < 1.05 * AMPLITUDE, "motor side reaches {} rad of {AMPLITUDE}", l.theta_max);
        // the load reverses with the motion: the gear pushes forward on the way up, back on the way down
        assert!(l.torque[0] > 0.0 && l.torque[1] < 0.0, "backlash {backlash}: mid-sweep gear torques {:?} N·m", l.torque);
        let width = l.gap[0] - l.gap[1];
        let elastic = (l.torque[0] - l.torque[1]) / k;
        // The elastic part is small against the default backlash (the loop is the gap), and the
        // width is backlash + elastic within 10 % of the default backlash: rapier solves the
        // gear spring in 4 sub-steps with 2 PGS iterations, not exactly (a few 10⁻⁵ rad), and
        // the stick-slip of the motor side under Coulomb friction ripples θ_m − q.
        assert!(elastic < 0.2 * b, "elastic deflection {elastic} rad against the backlash {b} rad");
        assert!(
            (width - (backlash + elastic)).abs() < 0.1 * b,
            "backlash {backlash} rad: loop width {width} rad (rising {} / falling {}), expected {} + elastic {elastic}",
            l.gap[0],
            l.gap[1],
            backlash
        );
    }
}
