//! `EsnParams`: the ESN's hyperparameters, with ReservoirPy's names (`reservoirpy.nodes.Reservoir`)
//! and, unless said otherwise, its defaults.
//!
//! | field | default | ReservoirPy | range |
//! |---|---|---|---|
//! | `units` | 100 | `units` (no default) | 1 ..= 10 000 |
//! | `sr` | 0.9 | `sr` (0.4: 1.0) | ≥ 0 |
//! | `lr` | 1.0 | `lr` = 1.0 | (0, 1] |
//! | `input_scaling` | 1.0 | `input_scaling` = 1.0 | ≥ 0 |
//! | `bias` | 1.0 | 0.3: `bias_scaling` = 1.0 (with `input_bias = True`) | ≥ 0 |
//! | `rc_connectivity` | 0.1 | `rc_connectivity` = 0.1 | (0, 1] |
//! | `input_connectivity` | 0.1 | `input_connectivity` = 0.1 | (0, 1] |
//! | `washout` | 100 | `warmup` of `ESN.fit` (0) | 0 ..= 1 000 000 |
//! | `include_input` | false | `input_to_readout` of `ESN` (False) | |
//! | `storage` | `"auto"` | — | `"auto"`, `"dense"`, `"sparse"` |
//!
//! `sr` = 0.9 is this project's choice (the ESN literature's usual "just below 1"); ReservoirPy
//! 0.4 defaults to 1.0 and 0.3 to no rescaling. `bias` follows ReservoirPy 0.3 (a bias column
//! drawn like an input column, scaled by `bias_scaling`); 0.4 replaced it by a constant that
//! defaults to 0.

use crate::error::{Error, Result};
use crate::validate;

/// Largest reservoir accepted: the spectral radius is computed from all eigenvalues of a dense
/// copy of W (O(units³) time, O(units²) memory; ≈ 10 s at 2 000 units on one core).
pub const MAX_UNITS: usize = 10_000;

/// How the recurrent and input matrices are stored for the step loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Storage {
    /// Dense when the density exceeds [`super::matrix::SPARSE_MAX_DENSITY`], sparse otherwise.
    #[default]
    Auto,
    /// Always dense (row-major, stored by columns for the step kernel).
    Dense,
    /// Always sparse (CSR sliced into 8-row chunks, see [`super::matrix`]).
    Sparse,
}

/// ESN hyperparameters (see the module table for defaults and ranges).
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct EsnParams {
    /// Number of tanh units. Default 100; 1 ..= [`MAX_UNITS`].
    pub units: usize,
    /// Spectral radius of W after rescaling (largest |eigenvalue|). Default 0.9; ≥ 0 (0 removes
    /// the recurrence). Values ≥ 1 are allowed (ReservoirPy allows them) but lose the echo state
    /// property for small inputs.
    pub sr: f64,
    /// Leak rate: x(t) = (1 − lr)·x(t−1) + lr·tanh(…). Default 1.0; (0, 1].
    pub lr: f64,
    /// Scale of the ±1 input weights (dimensionless: inputs are encoded to [−1, 1]). Default 1.0; ≥ 0.
    pub input_scaling: f64,
    /// Scale of the ±1 bias weights (the column of W_in acting on the constant 1). Default 1.0;
    /// ≥ 0 (0 removes the bias).
    pub bias: f64,
    /// Fraction of W's units² entries that are non-zero. Default 0.1; (0, 1].
    pub rc_connectivity: f64,
    /// Fraction of W_in's entries (inputs and bias column) that are non-zero. Default 0.1; (0, 1].
    pub input_connectivity: f64,
    /// Leading samples (50 ms each in the GRF data) left out of readout training. Default 100
    /// (5 s); 0 ..= 1 000 000.
    pub washout: usize,
    /// Append the input u(t) to the state handed to the readout: [x(t); u(t)]. Default false.
    pub include_input: bool,
    /// Storage of W and W_in in the step loop. Default `"auto"`. Changes speed, not states.
    pub storage: Storage,
}

impl Default for EsnParams {
    fn default() -> Self {
        EsnParams {
            units: 100,
            sr: 0.9,
            lr: 1.0,
            input_scaling: 1.0,
            bias: 1.0,
            rc_connectivity: 0.1,
            input_connectivity: 0.1,
            washout: 100,
            include_input: false,
            storage: Storage::Auto,
        }
    }
}

/// `0 < v ≤ 1`.
fn unit_interval_open_left(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 && v <= 1.0 {
        Ok(())
    } else {
        Err(Error::param(name, v, "a number in (0, 1]"))
    }
}

impl EsnParams {
    /// Check every field against its range; the error names the first bad field.
    pub fn validate(&self) -> Result<()> {
        validate::count("units", self.units, 1, MAX_UNITS)?;
        validate::non_negative("sr", self.sr)?;
        unit_interval_open_left("lr", self.lr)?;
        validate::non_negative("input_scaling", self.input_scaling)?;
        validate::non_negative("bias", self.bias)?;
        unit_interval_open_left("rc_connectivity", self.rc_connectivity)?;
        unit_interval_open_left("input_connectivity", self.input_connectivity)?;
        validate::count("washout", self.washout, 0, 1_000_000)?;
        Ok(())
    }
}
