//! The chronological split shared by every model (docs/protocol.md §2): the first
//! `train_frac` of the samples train, the rest test; optionally the last `val_frac` of the
//! training part is held out as a validation tail for hyperparameter selection (never the test).

use std::ops::Range;

use crate::error::{Error, Result};

/// Sample ranges of one split.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Split {
    /// Samples used to fit the readout (and scalers).
    pub train: Range<usize>,
    /// Validation tail of the training part (empty when none was asked for).
    pub val: Range<usize>,
    /// Held-out test samples.
    pub test: Range<usize>,
}

impl Split {
    /// Split `n` samples: train = first ⌊train_frac·n⌋ (minus the validation tail), test = rest.
    /// `train_frac` ∈ (0, 1); `val_frac` ∈ [0, 1) is a fraction of the training part.
    /// `min_part` is the fewest samples any non-empty part may have.
    pub fn chronological(n: usize, train_frac: f64, val_frac: f64, min_part: usize) -> Result<Split> {
        if !(train_frac > 0.0 && train_frac < 1.0) {
            return Err(Error::param("train_frac", train_frac, "a fraction in (0, 1)"));
        }
        if !(0.0..1.0).contains(&val_frac) {
            return Err(Error::param("val_frac", val_frac, "a fraction in [0, 1)"));
        }
        let n_fit = (train_frac * n as f64).floor() as usize;
        let n_val = (val_frac * n_fit as f64).floor() as usize;
        let n_train = n_fit - n_val;
        let n_test = n - n_fit;
        let min = min_part.max(1);
        if n_train < min || n_test < min || (val_frac > 0.0 && n_val < min) {
            return Err(Error::param(
                "samples",
                n,
                &format!(
                    "enough samples that train ({n_train}), validation ({n_val}) and test ({n_test}) each have ≥ {min}"
                ),
            ));
        }
        Ok(Split { train: 0..n_train, val: n_train..n_fit, test: n_fit..n })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_split_is_4000_1000() {
        let s = Split::chronological(5000, 0.8, 0.0, 10).unwrap();
        assert_eq!((s.train, s.val.len(), s.test), (0..4000, 0, 4000..5000));
        let v = Split::chronological(5000, 0.8, 0.25, 10).unwrap();
        assert_eq!((v.train.clone(), v.val.clone(), v.test.clone()), (0..3000, 3000..4000, 4000..5000));
    }

    #[test]
    fn bad_fractions_and_short_data_are_named() {
        assert!(Split::chronological(100, 1.0, 0.0, 1).unwrap_err().to_string().contains("train_frac"));
        assert!(Split::chronological(100, 0.8, -0.1, 1).unwrap_err().to_string().contains("val_frac"));
        assert!(Split::chronological(10, 0.8, 0.0, 5).unwrap_err().to_string().contains("samples"));
    }
}
