//! The dataset generator: a Lilibot-like quadruped trotting on rapier3d (the only module that
//! uses rapier3d). The robot, its servos, sensing, feet, gait and terrain are documented in
//! `docs/robot.md`; each file cites its section.
//!
//! ```text
//! params (SimParams, ServoParams) ─► robot (13 bodies, 12 free revolute joints) on ground (plane / heightfield)
//!        ▲ joint goals                    │ joint angles q, q̇        ▲ gear torques
//! gait (trot oscillator + trims)          ▼                          │
//!        ▲ command                   servo models (P loop → PWM → DC motor → friction → backlash)
//! commands (seeded schedule)              │ motor currents, contact forces
//! conditions, disturbances                ▼
//! (noise, pushes, payload, patches)  sensors (Present Current → τ̂ at bus instants; GRF_z → sensor low-pass; mean/instant)
//!                                         ▼
//!                              generate(&SimConfig) ─► Dataset (+ command columns) + JSON sidecar
//! ```

pub mod actuator;
pub mod commands;
pub mod conditions;
pub mod diagnostics;
pub mod disturbances;
pub mod gait;
pub mod generate;
pub mod ground;
pub mod kinematics;
pub mod ladder;
pub mod params;
pub mod robot;
pub mod sensors;
pub mod servo;
pub mod terrain;

pub use actuator::{Actuator, Feet, PositionJoint, TorqueReadout};
pub use commands::CommandParams;
pub use conditions::Conditions;
pub use diagnostics::Diagnostics;
pub use generate::{generate, generate_with_diagnostics, SimConfig};
pub use params::SimParams;
pub use sensors::{Sampling, SamplingSpec};
pub use servo::ServoParams;
pub use terrain::Terrain;
