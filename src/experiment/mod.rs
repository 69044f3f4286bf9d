//! Experiments: one trial (model × dataset × scenario × seed) with stage timings; the harness
//! (config, plan, runner, search) builds on it.

pub mod trial;

pub use trial::{run_trial, TrialOutcome, TrialSpec};
