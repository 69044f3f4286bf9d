//! Scenarios: which sensors fail, and when. Faults act on physical torques (N·m), before any
//! encoding (docs/protocol.md §8), so a faulty channel reads 0 N·m, which each model's
//! encoding then maps to its centre (25 pA for the spiking models, 0 for rate models).

pub mod fault;
pub mod scenarios;

pub use fault::Fault;
pub use scenarios::Scenario;
