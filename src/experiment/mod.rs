//! Experiments: one trial (model × dataset × scenario × seed) with stage timings, and the
//! harness built on it: config (TOML) → plan (ordered trials with stable keys) → runner (rayon,
//! results appended to `results.csv`) with fair model selection (grid, search, ridge) on a
//! validation tail.

pub mod config;
pub mod harness;
pub mod kinds;
pub mod plan;
pub mod regenerate;
pub mod runner;
pub mod selection;
pub mod spike_trace;
pub mod trial;

pub use config::Config;
pub use harness::{Harness, SpikeHook, Summary};
pub use kinds::Kinds;
pub use trial::{run_trial, TrialOutcome, TrialSpec};
