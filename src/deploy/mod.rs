//! Deployment: a trained estimator that can be saved, loaded elsewhere and fed one torque sample
//! at a time, as on the robot.
//!
//! ```text
//! train:    Dataset ─► experiment::fit_trial (the benchmark's own protocol: encoding fitted on the
//!           training torques, one run from a fresh state, min–max GRF scaling, ridge or RLS on
//!           the training states minus the washout) ─► + contact classifier on the same states
//!           ─► Estimator { body (format.rs), model }
//! save/load: JSON (format.rs: bit-exact numbers, checksum, format version); loading rebuilds the
//!           reservoir from (kind, params, seed) and checks the probe (probe.rs)
//! estimate: OnlineEstimator (online.rs): encode row → Stepper::step → readouts, no look-ahead
//! ```
//!
//! The GRF prediction of row t is the same arithmetic as the batch `FittedRidge::predict` of
//! row t, so streaming a dataset through an estimator reproduces `run`'s predictions bit for bit
//! (`tests/deploy.rs`).

pub mod format;
pub mod online;
pub mod probe;
pub mod stream;
pub mod train;

use std::path::Path;

use crate::error::{Error, Result};
use crate::reservoir::{self, Reservoir};

pub use format::Body;
pub use online::{Estimate, OnlineEstimator};
pub use stream::{run_imported, run_stream, run_stream_with, Sinks, StreamOptions, StreamSummary};
pub use train::{train, TrainSpec};

/// A trained estimator: its description and the rebuilt reservoir.
pub struct Estimator {
    /// Everything the file holds.
    pub body: Body,
    model: Box<dyn Reservoir>,
}

impl std::fmt::Debug for Estimator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Estimator").field("body", &self.body).finish_non_exhaustive()
    }
}

impl Estimator {
    /// Wrap a body and its model, checking that they agree (dimensions, encoding, probe).
    pub fn new(body: Body, model: Box<dyn Reservoir>, file: &Path, writer: &str) -> Result<Estimator> {
        let bad = |m: String| Error::data(file, m);
        let (p, q) = (model.state_dim(), crate::data::channels::N_LEGS);
        if model.input_dim() != body.input_dim || p != body.state_dim {
            return Err(bad(format!(
                "the rebuilt `{}` has {} inputs and {p} state features; the file says {} and {}",
                body.kind,
                model.input_dim(),
                body.input_dim,
                body.state_dim
            )));
        }
        if model.encoding() != body.encoding.encoding {
            return Err(bad(format!("the rebuilt `{}` wants encoding {:?}; the file has {:?}", body.kind, model.encoding(), body.encoding.encoding)));
        }
        let lens = [
            ("encoding.scale", body.encoding.scale.0.len(), body.input_dim),
            ("grf_scaling.min", body.grf_scaling.min.0.len(), q),
            ("grf_scaling.span", body.grf_scaling.span.0.len(), q),
            ("grf.weights", body.grf.weights.0.len(), (p + 1) * q),
            ("contact.readout.weights", body.contact.readout.weights.0.len(), (p + 1) * q),
            ("contact.threshold_n", body.contact.threshold_n.0.len(), 1),
        ];
        for (name, got, want) in lens {
            if got != want {
                return Err(bad(format!("field `{name}` has {got} values; expected {want}")));
            }
        }
        let probe = probe::probe_hash(model.as_ref())?;
        if probe != body.probe.states_hash {
            return Err(bad(format!(
                "the rebuilt `{}` reservoir (seed {}) does not give the trained states (probe {probe}, file {}): \
                 the file was written by resbench {writer}, this is {}, and the model changed between them; retrain with `resbench train`",
                body.kind,
                body.seed,
                body.probe.states_hash,
                format::RESBENCH_VERSION
            )));
        }
        Ok(Estimator { body, model })
    }

    /// The reservoir.
    pub fn model(&self) -> &dyn Reservoir {
        self.model.as_ref()
    }

    /// Write the estimator file.
    pub fn save(&self, path: &Path) -> Result<()> {
        crate::atomic_file::write(path, format::to_text(&self.body)?.as_bytes())
    }

    /// Read an estimator file, rebuild its registered reservoir and check it.
    pub fn load(path: &Path) -> Result<Estimator> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let (body, writer) = format::from_text(path, &text)?;
        let model = reservoir::build_for(&body.kind, &body.params, body.input_dim, body.seed)
            .map_err(|e| Error::data(path, format!("cannot rebuild the model of field `kind` = \"{}\": {e}", body.kind)))?;
        Estimator::new(body, model, path, &writer)
    }

    /// A fresh streaming estimator (reservoir at its fresh start). `adapt`: update the GRF
    /// readout by RLS with these hyperparameters whenever a measured GRF arrives.
    pub fn online(&self, adapt: Option<crate::readout::Rls>) -> Result<OnlineEstimator<'_>> {
        OnlineEstimator::new(self, adapt)
    }
}
