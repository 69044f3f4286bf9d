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
//!
//! Layers point one way (each uses only those below it; `docs/architecture.md`):
//!
//! ```text
//! report        tables, figures, REPORT.md, from <out>/ files alone
//! experiment    harness: plan, runner, trials, frontier stages (writes <out>/)
//! selection     pure choices over result rows: grid, search, ridge, successive halving
//! results       on-disk formats: results.csv, timings.csv, traces, spike traces
//! config        the experiment TOML, validated
//! reservoir     the Reservoir trait, models (lsm, esn, identity, tdl), kinds, search spaces
//! readout · snn · sim · scenario · data · metrics · linalg · validate · seed · error
//! nest          NEST export/replay tooling (beside the pipeline, on snn and reservoir::lsm)
//! ```

pub mod atomic_file;
pub mod bag;
pub mod config;
pub mod cpu_time;
pub mod csv_io;
pub mod data;
pub mod deploy;
pub mod diagnostics;
pub mod error;
pub mod experiment;
pub mod linalg;
pub mod metrics;
pub mod nest;
pub mod readout;
pub mod report;
pub mod reservoir;
pub mod results;
pub mod scenario;
pub mod seed;
pub mod selection;
pub mod simd;
pub mod sim;
pub mod snn;
pub mod validate;

pub use error::{Error, Result};
