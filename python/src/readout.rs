//! `Ridge` (the suite's readout: ridge regression with a bias column, Cholesky with an
//! order-fixed fallback, `resbench::readout`) and the metrics of `resbench::metrics`:
//!
//! ```text
//! e = y − ŷ;  mse = mean(e²);  std_pct = 100·std(|e|);  signed_std = std(e);  r = Pearson(y, ŷ)
//! ```

use numpy::{AllowTypeChange, IntoPyArray, PyArray2, PyArrayLike2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use resbench::data::channels::LEGS;
use resbench::metrics::{LegMetrics, Metrics};
use resbench::readout::ridge::FittedRidge;

use crate::errors::{guard, py};

/// Ridge regression readout `W = (X̃ᵀX̃ + k·I)⁻¹ X̃ᵀY` with `X̃ = [X | 1]` (ReservoirPy's
/// `Ridge(ridge=…)`); `ridge` = k ≥ 0 (0: least squares, minimum norm).
#[pyclass(module = "resbench._native")]
pub struct Ridge {
    ridge: resbench::readout::Ridge,
    fitted: Option<FittedRidge>,
}

#[pymethods]
impl Ridge {
    #[new]
    #[pyo3(signature = (ridge = 1e-3))]
    fn new(ridge: f64) -> PyResult<Self> {
        let r = resbench::readout::Ridge { ridge };
        py(r.validate())?;
        Ok(Ridge { ridge: r, fitted: None })
    }

    /// Fit on states (n × p) and targets (n × outputs); returns self.
    fn fit<'py>(
        mut slf: PyRefMut<'py, Self>,
        states: PyArrayLike2<'py, f64, AllowTypeChange>,
        targets: PyArrayLike2<'py, f64, AllowTypeChange>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let (x, y) = (states.as_array(), targets.as_array());
        let r = slf.ridge;
        let f = slf.py().detach(|| guard(|| py(r.fit(x, y))))?;
        slf.fitted = Some(f);
        Ok(slf)
    }

    /// Predict targets from states (n × p).
    fn predict<'py>(&self, py_: Python<'py>, states: PyArrayLike2<'py, f64, AllowTypeChange>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let f = self.fitted.as_ref().ok_or_else(|| PyRuntimeError::new_err("Ridge.predict before Ridge.fit"))?;
        let x = states.as_array();
        let p = f.weights.nrows() - 1;
        if x.ncols() != p {
            return Err(PyValueError::new_err(format!("parameter `states` = {} columns: expected {p} columns (as fitted)", x.ncols())));
        }
        let out = guard(|| Ok(f.predict(x)))?;
        Ok(out.into_pyarray(py_))
    }

    /// The regularisation k.
    #[getter]
    fn ridge(&self) -> f64 {
        self.ridge.ridge
    }

    /// Fitted weights, (p + 1) × outputs, the last row the bias (None before `fit`).
    #[getter]
    fn weights<'py>(&self, py_: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.fitted.as_ref().map(|f| f.weights.clone().into_pyarray(py_))
    }

    /// `"cholesky"` or `"svd"` (minimum-norm least-squares fallback), None before `fit`.
    #[getter]
    fn solver(&self) -> Option<&'static str> {
        self.fitted.as_ref().map(|f| match f.solver {
            resbench::readout::ridge::Solver::Cholesky => "cholesky",
            resbench::readout::ridge::Solver::Svd => "svd",
            // not reachable from `Ridge.fit`; named for completeness
            resbench::readout::ridge::Solver::Rls => "rls",
        })
    }

    fn __repr__(&self) -> String {
        format!("Ridge(ridge={:?}{})", self.ridge.ridge, if self.fitted.is_some() { ", fitted" } else { "" })
    }
}

fn leg_dict<'py>(py_: Python<'py>, m: &LegMetrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py_);
    d.set_item("mse", m.mse)?;
    d.set_item("std_pct", m.std_pct)?;
    d.set_item("signed_std", m.signed_std)?;
    d.set_item("r", m.r)?;
    Ok(d)
}

/// Metrics as a dict: the leg mean's `mse`, `std_pct`, `signed_std`, `r`, and `legs` (FR, HR,
/// FL, HL → the same four).
pub fn metrics_dict<'py>(py_: Python<'py>, m: &Metrics, n_legs: usize) -> PyResult<Bound<'py, PyDict>> {
    let d = leg_dict(py_, &m.mean)?;
    let legs = PyDict::new(py_);
    for (name, lm) in LEGS.iter().zip(m.legs.iter()).take(n_legs) {
        legs.set_item(*name, leg_dict(py_, lm)?)?;
    }
    d.set_item("legs", legs)?;
    Ok(d)
}

/// Metrics of predictions against targets (both n × legs, legs ≤ 4, in the scaled target units):
/// a dict with the leg means `mse`, `std_pct` (%), `signed_std`, `r` and `legs` per leg.
#[pyfunction]
pub fn metrics<'py>(
    py_: Python<'py>,
    target: PyArrayLike2<'py, f64, AllowTypeChange>,
    prediction: PyArrayLike2<'py, f64, AllowTypeChange>,
) -> PyResult<Bound<'py, PyDict>> {
    let (y, p) = (target.as_array(), prediction.as_array());
    // shapes are checked by the library (an internal check: a mismatch raises RuntimeError)
    let m = guard(|| Ok(resbench::metrics::metrics(y, p)))?;
    metrics_dict(py_, &m, y.ncols().min(LEGS.len()))
}
