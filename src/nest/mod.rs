//! NEST tooling: comparing this crate's spiking engine with NEST 3.10 on the same network.
//!
//! * [`export`]: write a built LSM, one run's inputs and its Poisson noise as a network directory
//!   (the format of `tests/fixtures/nest-replay-n200/`, see its README), for
//!   `scripts/peers/nest_lsm.py` to run in NEST (`resbench export-lsm`);
//! * [`replay`]: load such a directory, re-run it on `crate::snn` with the LSM's stimulus
//!   protocol (`crate::reservoir::lsm::stimulus`), and compare spikes, membrane traces, states and
//!   final synapse states with NEST's outputs (`resbench replay`).
//!
//! * [`lif`]: the same for the `lif` liquid (`resbench export-lif`, `scripts/peers/nest_lif.py`;
//!   `resbench replay` recognises its directories by `meta.json`).
//!
//! * [`report`]: what a replay matched, one report for both;
//! * `fixture` and `trace` (private): the one reader of every fixture file (by column name,
//!   errors naming file, row and column) with the one float formatter of the exports, and the one
//!   observer of a replayed run with its membrane comparison, for both replays.
//!
//! Nothing in the experiment pipeline depends on this module.

pub mod export;
mod fixture;
pub mod lif;
pub mod replay;
pub mod report;
mod trace;
