//! What drives the joints, what the torque channel records and what the feet are
//! (docs/robot.md §2 Servos, §3 Sensing, §4 Feet, §8 The paper's conditions and the ladder).
//!
//! Two actuators:
//! - `servo` (default): the XM430-W350-class servo model of `servo.rs` — position loop, PWM,
//!   DC motor with back-EMF and current limit, gearbox friction, backlash, gear compliance —
//!   coupled to the free revolute joint by rapier's implicit gear spring.
//! - `position_joint`: the joint of the paper's simulator. The paper's data come from the
//!   Lilibot in CoppeliaSim, whose joints in dynamic mode with position control are regulated
//!   by the physics engine at every dynamics step (CoppeliaSim manual, "Joint modes"). Its
//!   built-in controller (CoppeliaSim's source, coppeliaSimLib `CJoint::handleDynJointControl`)
//!   turns the position error into the velocity that would close it in one dynamics step and
//!   hands the engine a velocity motor with the joint's maximum torque:
//!
//!   ```text
//!   v* = clamp(P·(q* − q) / Δt_dyn, ±v_max),   then the engine drives q̇ → v* with |τ| ≤ τ_max
//!   ```
//!
//!   Here v* is computed every physics step with k_v = P/Δt_dyn = 200 s⁻¹ (P = 1 over
//!   CoppeliaSim's default 5 ms dynamics step: the ideal position joint, which closes its error
//!   within one dynamics step unless the torque limit binds) and handed to rapier's joint motor
//!   as a velocity target
//!   (stiffness 0, damping c_v, impulse clamped to τ_max), solved with the constraints. c_v is
//!   the regularisation of that velocity constraint: large enough that the velocity error of
//!   the leg's links (≈ 10⁻³ kg·m² about a hip) decays within a fraction of the 1 ms step. No
//!   motor current, gear, friction or backlash exists. The Lilibot scene's own P, velocity
//!   limit and torque limit are not public (*estimates*, docs/robot.md §8): CoppeliaSim's
//!   default P = 0.1 (20 s⁻¹) and P = 0.5 do not hold this robot's heading on the ±5° slopes,
//!   nor does a 4.8 rad/s joint speed cap (the robot turns by 1.4–2.9 rad within 30 s, while
//!   the paper's robot trotted straight), so the joint is the ideal one, P = 1, and is not
//!   speed-capped beyond the gait's own 4.8 rad/s slew limit of its targets (§5).
//!
//! Two torque readouts:
//! - `present_current` (default): what the robot's software computes from the servo's Present
//!   Current register (`sensors.rs`): motor-side torque, quantised (servo only).
//! - `applied`: the torque the joint applied to its child link about +axis, as the solver
//!   applied it (the joint motor's impulse / dt; for the servo, the gear spring's): what
//!   CoppeliaSim's `sim.getJointForce` returns, the force or torque the joint exerted, averaged
//!   by CoppeliaSim over the dynamics steps of one simulation step (`mean` sampling).
//!
//! Two feet: `rubber` (default: rapier's contact softness at `SimParams::foot_contact_hz` and
//! `foot_contact_damping_ratio`, §4) and `rigid` (rapier's own default contact regularisation
//! for contacts with a fixed body, 60 Hz and damping ratio 10: the stiffest contact this solver
//! offers; CoppeliaSim's Vortex contact parameters for the Lilibot scene are not public).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::validate;

/// What drives each joint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Actuator {
    /// The XM430-W350-class servo model (`servo.rs`, docs/robot.md §2).
    #[default]
    Servo,
    /// An ideal position-controlled joint (the paper's simulator, see the module docs).
    PositionJoint(PositionJoint),
}

/// The ideal position-controlled joint's figures (CoppeliaSim's built-in position control).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PositionJoint {
    /// Velocity gain k_v = P/Δt_dyn, the speed commanded per radian of position error (200 s⁻¹:
    /// P = 1 over CoppeliaSim's default 5 ms dynamics step, the ideal position joint; the
    /// Lilibot scene's gain is not public, estimate, module docs; range (0, 1000]).
    pub velocity_gain_per_s: f64,
    /// Largest commanded speed v_max (100 rad/s: no cap within the trot, whose targets the gait
    /// already slew-limits at the XM430's 4.8 rad/s; the scene's "upper velocity limit" is not
    /// public, estimate, module docs; range (0, 1000]).
    pub max_speed_rad_s: f64,
    /// Maximum torque τ_max (4.1 N·m: the XM430-W350's stall torque at 12 V, data sheet; a
    /// CoppeliaSim joint's "maximum torque" is set to the motor's, estimate; range (0, 100]).
    pub max_torque_nm: f64,
    /// Damping c_v of rapier's velocity motor, the regularisation of the velocity constraint
    /// (10 N·m·s/rad: a leg's ≈ 10⁻³ kg·m² about its joint reaches the commanded speed with a
    /// time constant of ≈ 0.1 ms, within one 1 ms step; range (0, 10⁴]).
    pub motor_damping_nms_per_rad: f64,
}

impl Default for PositionJoint {
    fn default() -> Self {
        PositionJoint { velocity_gain_per_s: 200.0, max_speed_rad_s: 100.0, max_torque_nm: 4.1, motor_damping_nms_per_rad: 10.0 }
    }
}

impl PositionJoint {
    /// The commanded speed for goal `goal` at joint angle `q`, rad/s.
    pub fn target_speed(&self, goal: f64, q: f64) -> f64 {
        (self.velocity_gain_per_s * (goal - q)).clamp(-self.max_speed_rad_s, self.max_speed_rad_s)
    }
}

impl Actuator {
    /// The paper's joint with the default figures.
    pub fn position_joint() -> Actuator {
        Actuator::PositionJoint(PositionJoint::default())
    }

    /// Check the figures; the error names the field and its range.
    pub fn validate(&self) -> Result<()> {
        if let Actuator::PositionJoint(p) = self {
            validate::in_range("actuator.velocity_gain_per_s", p.velocity_gain_per_s, 1e-6, 1000.0)?;
            validate::in_range("actuator.max_speed_rad_s", p.max_speed_rad_s, 1e-6, 1000.0)?;
            validate::in_range("actuator.max_torque_nm", p.max_torque_nm, 1e-6, 100.0)?;
            validate::in_range("actuator.motor_damping_nms_per_rad", p.motor_damping_nms_per_rad, 1e-6, 1e4)?;
        }
        Ok(())
    }

    /// One line for the sidecar's `robot` field.
    pub fn describe(&self) -> &'static str {
        match self {
            Actuator::Servo => "12 XM430-W350-class servo models (docs/robot.md §2) on free revolute joints",
            Actuator::PositionJoint(_) => {
                "12 ideal position-controlled joints (CoppeliaSim's built-in position control: a velocity motor towards k_v·error with a torque limit, params.actuator; docs/robot.md §8)"
            }
        }
    }
}

/// What the torque channel records.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TorqueReadout {
    /// The servo's Present Current × the software's torque constant (servo only).
    #[default]
    PresentCurrent,
    /// The torque the joint applied to its child link (the solver's joint impulse / dt).
    Applied,
}

impl TorqueReadout {
    /// Check that the readout exists for `actuator`.
    pub fn validate(&self, actuator: &Actuator) -> Result<()> {
        if *self == TorqueReadout::PresentCurrent && *actuator != Actuator::Servo {
            return Err(Error::param(
                "torque_readout",
                "present_current",
                "`applied` for a position_joint actuator (only a servo has a motor current to read)",
            ));
        }
        Ok(())
    }

    /// The sidecar's `torque_readout` text.
    pub fn describe(&self) -> &'static str {
        match self {
            TorqueReadout::PresentCurrent => {
                "present_current: motor current read per servo (mean: the cycle's mean current; instant: at its bus instant), quantised to 2.69 mA, × read_torque_per_a (motor-side torque on the child link about +axis)"
            }
            TorqueReadout::Applied => {
                "applied: the torque the joint applied to its child link about +axis, the solver's joint-motor impulse / dt (CoppeliaSim's sim.getJointForce; mean: averaged over the cycle's physics steps, instant: the last step's)"
            }
        }
    }
}

/// The feet's contact with the ground.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Feet {
    /// Rubber tips: rapier's contact softness at `foot_contact_hz`, `foot_contact_damping_ratio`.
    #[default]
    Rubber,
    /// Rigid feet: rapier's default contact regularisation for a fixed body.
    Rigid,
}

impl Feet {
    /// One phrase for the sidecar's `robot` field.
    pub fn describe(&self) -> &'static str {
        match self {
            Feet::Rubber => "rubber sphere feet on the tibiae",
            Feet::Rigid => "rigid sphere feet on the tibiae (rapier's default contact)",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn present_current_needs_a_servo_and_bad_figures_name_their_field() {
        assert!(TorqueReadout::PresentCurrent.validate(&Actuator::Servo).is_ok());
        let e = TorqueReadout::PresentCurrent.validate(&Actuator::position_joint()).unwrap_err().to_string();
        assert!(e.contains("torque_readout") && e.contains("applied"), "{e}");
        assert!(TorqueReadout::Applied.validate(&Actuator::position_joint()).is_ok());
        let bad = Actuator::PositionJoint(PositionJoint { max_torque_nm: -1.0, ..PositionJoint::default() });
        assert!(bad.validate().unwrap_err().to_string().contains("actuator.max_torque_nm"));
        // CoppeliaSim's controller: the speed that closes P·error in one 5 ms step (P = 1),
        // clamped to the speed limit
        let j = PositionJoint::default();
        assert!((j.target_speed(0.01, 0.0) - 1.0 * 0.01 / 0.005).abs() < 1e-12);
        assert_eq!(j.target_speed(1.0, 0.0), 100.0);
        assert_eq!(PositionJoint { max_speed_rad_s: 4.8, ..j }.target_speed(-1.0, 0.0), -4.8);
        // the serialised form is the documented one
        let j = serde_json::to_value(Actuator::position_joint()).unwrap();
        assert_eq!(j["kind"], "position_joint");
        assert_eq!(j["max_torque_nm"], 4.1);
        let back: Actuator = serde_json::from_value(j).unwrap();
        assert_eq!(back, Actuator::position_joint());
        assert_eq!(serde_json::from_value::<Actuator>(serde_json::json!({"kind": "servo"})).unwrap(), Actuator::Servo);
    }
}
