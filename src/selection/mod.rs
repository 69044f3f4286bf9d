//! Model selection, pure over the results rows: which candidates to run, and which one won.
//! Below the harness (which runs what is pending) and the report (which recomputes the same
//! choices from `results.csv` alone), so neither needs the other.
//!
//! * [`index`]: the one row index ([`RowIndex`]) and the one choice rule ([`choose`]): lowest
//!   mean validation MSE over the seeds, ties to the earlier candidate;
//! * [`stages`]: the structural selection (Fig. 4 grid, random search) and the readout ridge;
//! * [`frontier`]: the frontier's successive halving and its references.

pub mod frontier;
pub mod index;
pub mod stages;

pub use index::{choose, ranking, Choice, RowIndex, Score};
