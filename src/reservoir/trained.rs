//! Models whose own weights are trained (`gru`), and how the trial protocol trains them.
//!
//! Every other model is a fixed reservoir: only the ridge readout learns. A trained network does
//! not fit that contract directly, so the protocol has one hook (`docs/models.md` §1): a model
//! that says [`Reservoir::trains`] is given, in each trial, the encoded inputs and the scaled
//! targets of the trial's **training rows only** ([`Supervision`]; never its validation tail or
//! its test rows), trains on them ([`Reservoir::train`], which may hold out its own tail for
//! early stopping), and returns the trained model. The trial then runs the trained model over
//! every sample like any reservoir, and the same ridge readout is fitted on its states (for a
//! GRU: its hidden states), so every model is scored by one readout and one protocol. Nothing
//! above this layer names a kind: the harness asks the model.
//!
//! [`Reservoir::trains`]: super::Reservoir::trains
//! [`Reservoir::train`]: super::Reservoir::train

use ndarray::ArrayView2;

use super::Reservoir;

/// What a trained model may learn from in one trial: the training part of the trial's encoded
/// inputs and of its targets (min–max scaled per leg on the same rows, as the readout's).
#[derive(Debug, Clone, Copy)]
pub struct Supervision<'a> {
    /// n × input_dim encoded inputs, the trial's training rows in order.
    pub inputs: ArrayView2<'a, f64>,
    /// n × outputs scaled targets of the same rows.
    pub targets: ArrayView2<'a, f64>,
}

/// One epoch of training.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Epoch {
    /// 1, 2, …
    pub epoch: usize,
    /// Mean squared error on the rows trained on, over the epoch's updates.
    pub train_mse: f64,
    /// Mean squared error on the model's own held-out tail after the epoch.
    pub val_mse: f64,
    /// Learning rate used during the epoch.
    pub lr: f64,
}

/// A trained model and its training curve.
pub struct Trained {
    /// The trained model: same kind, sizes, encoding and washout as the untrained one.
    pub model: Box<dyn Reservoir>,
    /// One entry per epoch run.
    pub curve: Vec<Epoch>,
    /// The epoch whose weights were kept (lowest held-out error).
    pub best_epoch: usize,
}
