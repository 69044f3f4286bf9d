//! # resbench
//!
//! A benchmarking suite for reservoir computing in legged-robot state estimation: estimate the
//! vertical ground reaction force (GRF) under each foot of a trotting quadruped from its 12 joint
//! torques, with a NEST-exact spiking Liquid State Machine, an Echo State Network and honest
//! baselines, on identical data and protocol.
//!
//! ```text
//! sim (rapier3d quadruped) ──► datasets/*.csv ──► Dataset
//!                                                  │ split (chronological, one Split for every model)
//!                                                  ▼
//!                          MinMax::fit(train targets) · Encoding::fit(train torques)
//!                                                  │ scenario: faults on physical torques
//!                                                  ▼
//!                       Reservoir::run(encoded inputs) → states (washout dropped)
//!                                                  ▼
//!                          Ridge::fit(train states, targets) → predict
//!                                                  ▼
//!                  metrics (MSE, STD, R per leg) → results store → tables, figures, REPORT.md
//! ```

pub mod atomic_file;
pub mod cpu_time;
pub mod data;
pub mod error;
pub mod experiment;
pub mod metrics;
pub mod readout;
pub mod report;
pub mod reservoir;
pub mod scenario;
pub mod seed;
pub mod simd;
pub mod sim;
pub mod snn;

pub use error::{Error, Result};
