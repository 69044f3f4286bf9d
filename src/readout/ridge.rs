//! Ridge regression readout, eq. (6) of the paper with a bias column (lsm-semantics §1.9):
//!
//! ```text
//! X̃ = [X | 1]                       (n × (p+1)), the bias is regularised too (IGITUGraz)
//! W = (X̃ᵀX̃ + k·I)⁻¹ X̃ᵀY               ((p+1) × outputs)
//! ŷ = X̃ W
//! ```
//!
//! Solved by Cholesky of X̃ᵀX̃ + k·I. Documented fallback: when k = 0 (plain least squares, as
//! IGITUGraz's `lstsq`), or when the Cholesky factorisation fails (rank-deficient states with a
//! vanishing k, e.g. silent neurons giving zero columns), the same minimiser is computed by SVD
//! least squares of the augmented system [X̃; √k·I] W = [Y; 0], which returns the minimum-norm
//! solution. Weights are checked finite; a non-finite result is an error, never NaN weights.

use ndarray::{concatenate, s, Array1, Array2, ArrayView2, Axis};
use ndarray_linalg::{FactorizeCInto, LeastSquaresSvdInto, SolveC, UPLO};

use crate::error::{Error, Result};

/// Ridge hyperparameters (ReservoirPy's `Ridge(ridge=…)`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ridge {
    /// Regularisation k ≥ 0 (default 1e-3). 0 means ordinary least squares (SVD).
    pub ridge: f64,
}

impl Default for Ridge {
    fn default() -> Self {
        Ridge { ridge: 1e-3 }
    }
}

/// How the weights were obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Solver {
    /// Normal equations, Cholesky.
    Cholesky,
    /// Augmented least squares by SVD (k = 0 or Cholesky failed).
    Svd,
}

/// A fitted ridge readout.
#[derive(Debug, Clone)]
pub struct FittedRidge {
    /// (p + 1) × outputs; the last row is the bias.
    pub weights: Array2<f64>,
    /// Which solver produced them.
    pub solver: Solver,
}

fn with_bias(x: ArrayView2<f64>) -> Array2<f64> {
    concatenate![Axis(1), x, Array2::<f64>::ones((x.nrows(), 1))]
}

impl Ridge {
    /// Validate the hyperparameters.
    pub fn validate(&self) -> Result<()> {
        crate::validate::non_negative("ridge", self.ridge)
    }

    /// Fit on states (n × p) and targets (n × outputs).
    pub fn fit(&self, x: ArrayView2<f64>, y: ArrayView2<f64>) -> Result<FittedRidge> {
        self.validate()?;
        if x.nrows() != y.nrows() || x.nrows() == 0 {
            return Err(Error::param(
                "readout rows",
                format!("{} states, {} targets", x.nrows(), y.nrows()),
                "the same, non-zero number of state and target rows",
            ));
        }
        if x.iter().chain(y.iter()).any(|v| !v.is_finite()) {
            return Err(Error::numerical("ridge fit", "states or targets contain NaN or infinity"));
        }
        crate::linalg::single_threaded();
        let xa = with_bias(x);
        let p = xa.ncols();
        let (weights, solver) = if self.ridge > 0.0 {
            match self.cholesky(&xa, y) {
                Some(w) => (w, Solver::Cholesky),
                None => (self.svd(&xa, y)?, Solver::Svd),
            }
        } else {
            (self.svd(&xa, y)?, Solver::Svd)
        };
        debug_assert_eq!(weights.nrows(), p);
        if weights.iter().any(|v| !v.is_finite()) {
            return Err(Error::numerical("ridge fit", "the solution is not finite"));
        }
        Ok(FittedRidge { weights, solver })
    }

    fn cholesky(&self, xa: &Array2<f64>, y: ArrayView2<f64>) -> Option<Array2<f64>> {
        let mut a = xa.t().dot(xa);
        a.diag_mut().mapv_inplace(|d| d + self.ridge);
        let b = xa.t().dot(&y);
        let l = a.factorizec_into(UPLO::Lower).ok()?;
        let mut w = Array2::<f64>::zeros(b.raw_dim());
        for (j, col) in b.columns().into_iter().enumerate() {
            let sol: Array1<f64> = l.solvec(&col.to_owned()).ok()?;
            w.column_mut(j).assign(&sol);
        }
        w.iter().all(|v| v.is_finite()).then_some(w)
    }

    fn svd(&self, xa: &Array2<f64>, y: ArrayView2<f64>) -> Result<Array2<f64>> {
        let p = xa.ncols();
        let (a, b) = if self.ridge > 0.0 {
            let sq = Array2::<f64>::eye(p) * self.ridge.sqrt();
            (concatenate![Axis(0), xa.view(), sq.view()], concatenate![Axis(0), y, Array2::zeros((p, y.ncols())).view()])
        } else {
            (xa.clone(), y.to_owned())
        };
        let r = a
            .least_squares_into(b)
            .map_err(|e| Error::numerical("ridge fit (SVD least squares)", e.to_string()))?;
        Ok(r.solution.slice(s![..p, ..]).to_owned())
    }
}

impl FittedRidge {
    /// Predict targets from states (n × p).
    pub fn predict(&self, x: ArrayView2<f64>) -> Array2<f64> {
        let p = self.weights.nrows() - 1;
        x.dot(&self.weights.slice(s![..p, ..])) + &self.weights.row(p)
    }

    /// Number of trainable weights (including the bias row).
    pub fn trainable_params(&self) -> usize {
        self.weights.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::{array, Array2};

    fn design(n: usize) -> Array2<f64> {
        Array2::from_shape_fn((n, 3), |(i, j)| ((i * (j + 2)) as f64 * 0.37).sin() + j as f64 * 0.1)
    }

    #[test]
    fn recovers_a_known_linear_map_as_ridge_vanishes() {
        let x = design(200);
        let w = array![[1.5, -2.0], [0.25, 3.0], [-0.75, 0.5]];
        let bias = array![0.3, -1.0];
        let y = x.dot(&w) + &bias;
        for k in [0.0, 1e-12] {
            let f = Ridge { ridge: k }.fit(x.view(), y.view()).unwrap();
            for i in 0..3 {
                for j in 0..2 {
                    assert!((f.weights[[i, j]] - w[[i, j]]).abs() < 1e-9, "k={k} {:?}", f.weights);
                }
            }
            assert!((f.weights[[3, 0]] - 0.3).abs() < 1e-9);
            let pred = f.predict(x.view());
            assert!((&pred - &y).iter().all(|e| e.abs() < 1e-9));
        }
    }

    #[test]
    fn zero_columns_give_finite_weights() {
        let mut x = design(50);
        x.column_mut(1).fill(0.0);
        let y = x.slice(s![.., 0..1]).to_owned();
        for k in [0.0, 1e-300, 5.0] {
            let f = Ridge { ridge: k }.fit(x.view(), y.view()).unwrap();
            assert!(f.weights.iter().all(|v| v.is_finite()), "k={k}");
        }
        let silent = Array2::<f64>::zeros((40, 4));
        let f = Ridge { ridge: 0.0 }.fit(silent.view(), y.slice(s![..40, ..])).unwrap();
        assert!(f.weights.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn large_ridge_shrinks_towards_zero_and_negative_is_rejected() {
        let x = design(100);
        let y = x.slice(s![.., 0..1]).to_owned();
        let f = Ridge { ridge: 1e12 }.fit(x.view(), y.view()).unwrap();
        assert!(f.weights.iter().all(|v| v.abs() < 1e-6));
        assert!(Ridge { ridge: -1.0 }.fit(x.view(), y.view()).unwrap_err().to_string().contains("ridge"));
    }
}

#[cfg(test)]
mod solver_agreement {
    use super::*;
    use ndarray::Array2;

    #[test]
    fn cholesky_and_svd_paths_give_the_same_ridge_solution() {
        let x = Array2::from_shape_fn((300, 5), |(i, j)| ((i * (j + 3)) as f64 * 0.11).cos() * (j + 1) as f64);
        let y = Array2::from_shape_fn((300, 2), |(i, j)| ((i + 7 * j) as f64 * 0.05).sin() * 10.0 + 3.0);
        let r = Ridge { ridge: 0.7 };
        let xa = with_bias(x.view());
        let c = r.cholesky(&xa, y.view()).unwrap();
        let s = r.svd(&xa, y.view()).unwrap();
        assert!((&c - &s).iter().all(|e| e.abs() < 1e-8), "{c:?}\n{s:?}");
    }
}
