//! `gru` hyperparameters: the network's size and its training schedule. Every field has a
//! default, a unit and a range; [`GruParams::validate`] names the field that is out of range.

use crate::error::Result;
use crate::validate;

/// Largest accepted hidden size.
pub const MAX_HIDDEN: usize = 2_000;

/// `gru` hyperparameters.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct GruParams {
    /// H, hidden units (the state handed to the readout). Default 50; 1 ..= 2 000. The frontier
    /// sets it to the neuron budget (18, 50, 100, 200).
    pub hidden: usize,
    /// Largest number of epochs (passes over the training rows). Default 30; 1 ..= 10 000.
    pub epochs: usize,
    /// Early stopping: training ends after this many epochs without a lower held-out MSE, and
    /// the weights of the best epoch are kept. Default 5; 1 ..= 1 000.
    pub patience: usize,
    /// Adam's initial learning rate; halved after every 2 consecutive epochs without a lower
    /// held-out MSE. Default 0.01; (0, 1].
    pub lr: f64,
    /// T, samples per truncated-BPTT segment (gradients flow back at most T − 1 steps; the
    /// hidden state itself is carried across segments). Default 10 (0.5 s of 50 ms samples);
    /// 2 ..= 10 000.
    pub window: usize,
    /// B, parallel streams per update: the rows trained on are cut into B contiguous streams,
    /// stepped side by side. Default 16; 1 ..= 1 024.
    pub batch: usize,
    /// Fraction of the trial's training rows held out at their end for early stopping and the
    /// learning-rate schedule (never the trial's validation or test rows, which the model does
    /// not see). Default 0.2; [0.05, 0.5].
    pub val_frac: f64,
    /// Largest Euclidean norm of the gradient of one update (all parameters together); larger
    /// gradients are scaled down to it. Default 1.0; > 0.
    pub clip: f64,
    /// Leading samples after a zero hidden state that neither train the network (the first rows
    /// of every stream at the start of an epoch) nor the readout (`washout()`). Default 5
    /// (0.25 s); 0 ..= 10 000, and below `window`.
    pub washout: usize,
}

impl Default for GruParams {
    fn default() -> Self {
        GruParams { hidden: 50, epochs: 30, patience: 5, lr: 0.01, window: 10, batch: 16, val_frac: 0.2, clip: 1.0, washout: 5 }
    }
}

impl GruParams {
    /// Range checks; errors name the field.
    pub fn validate(&self) -> Result<()> {
        validate::count("hidden", self.hidden, 1, MAX_HIDDEN)?;
        validate::count("epochs", self.epochs, 1, 10_000)?;
        validate::count("patience", self.patience, 1, 1_000)?;
        validate::in_range("lr", self.lr, f64::MIN_POSITIVE, 1.0)?;
        validate::count("window", self.window, 2, 10_000)?;
        validate::count("batch", self.batch, 1, 1_024)?;
        validate::in_range("val_frac", self.val_frac, 0.05, 0.5)?;
        validate::positive("clip", self.clip)?;
        validate::count("washout", self.washout, 0, self.window - 1)
    }

    /// Trained parameters of the recurrent part for `inputs` channels: W_ih (3H × D), W_hh
    /// (3H × H) and the two bias vectors b_ih, b_hh (3H each).
    pub fn recurrent_params(&self, inputs: usize) -> usize {
        3 * self.hidden * (inputs + self.hidden) + 6 * self.hidden
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_bad_fields_are_named() {
        GruParams::default().validate().unwrap();
        let cases: Vec<(GruParams, &str)> = vec![
            (GruParams { hidden: 0, ..Default::default() }, "hidden"),
            (GruParams { epochs: 0, ..Default::default() }, "epochs"),
            (GruParams { patience: 0, ..Default::default() }, "patience"),
            (GruParams { lr: 0.0, ..Default::default() }, "lr"),
            (GruParams { lr: f64::NAN, ..Default::default() }, "lr"),
            (GruParams { window: 1, ..Default::default() }, "window"),
            (GruParams { batch: 0, ..Default::default() }, "batch"),
            (GruParams { val_frac: 0.9, ..Default::default() }, "val_frac"),
            (GruParams { clip: -1.0, ..Default::default() }, "clip"),
            (GruParams { washout: 25, ..Default::default() }, "washout"),
        ];
        for (p, name) in cases {
            let e = p.validate().unwrap_err().to_string();
            assert!(e.contains(name), "{name}: {e}");
        }
        assert_eq!(GruParams::default().recurrent_params(12), 3 * 50 * 62 + 300);
    }
}
