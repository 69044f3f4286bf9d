//! The dataset generator: a Lilibot-like quadruped trotting on rapier3d (the only module that
//! uses rapier3d). The robot, servo, sensing, gait and terrain model: `docs/robot.md`.
//!
//! ```text
//! params (SimParams) ─► robot (17 bodies, 12 servos, 4 foot sensors) on terrain (rotated ground)
//!                          ▲ joint targets                     │ motor impulses, sensor-joint forces
//!                 gait (trot oscillator + trims)               ▼
//!                          ▲ schedule        sensors (τ = impulse·substeps/dt, GRF_z; window mean)
//!                 conditions (noise, f/v changes, payload, μ)  ▼
//!                                          generate(&SimConfig) ─► Dataset + JSON sidecar
//! ```

pub mod conditions;
pub mod gait;
pub mod generate;
pub mod kinematics;
pub mod params;
pub mod robot;
pub mod sensors;
pub mod terrain;

pub use conditions::Conditions;
pub use generate::{generate, generate_with_diagnostics, Diagnostics, SimConfig};
pub use params::SimParams;
pub use sensors::Sampling;
pub use terrain::Terrain;
