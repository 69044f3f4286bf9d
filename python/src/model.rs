//! `Model` (every registered kind; `resbench.Lsm`, `resbench.Esn`, … are its subclasses, made in
//! `resbench/__init__.py` from [`kinds`]) and `Stepper` (the streaming state).
//!
//! `Model.run(inputs)` is `Reservoir::run`: encoded inputs (n × input_dim) → states
//! (n × state_dim), float64, from a fresh state, the same bits as the command line. The states
//! array is handed to numpy without a copy; C-contiguous float64 inputs are read in place.

use std::sync::Arc;

use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLike1, PyArrayLike2, PyReadwriteArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use resbench::data::split::Split;
use resbench::reservoir::{self, ParamMap, Reservoir, REGISTRY};

use crate::convert::{params_dict, to_params};
use crate::dataset::Dataset;
use crate::errors::{guard, py};

mod docs {
    include!(concat!(env!("OUT_DIR"), "/param_docs.rs"));
}

/// A built reservoir of a registered kind (immutable; every `run` starts from a fresh state).
#[pyclass(module = "resbench._native", subclass, frozen)]
pub struct Model {
    pub kind: String,
    pub seed: u64,
    pub params: ParamMap,
    pub inner: Arc<dyn Reservoir>,
}

impl Model {
    /// Build a registered kind (the registry validates the parameters).
    pub fn build(kind: &str, params: ParamMap, input_dim: usize, seed: u64) -> PyResult<Model> {
        let m = guard(|| py(reservoir::build_for(kind, &params, input_dim, seed)))?;
        Ok(Model { kind: kind.to_string(), seed, params, inner: Arc::from(m) })
    }
}

#[pymethods]
impl Model {
    /// Build model `kind` (see `kinds()`) for `input_dim` channels with a master seed;
    /// `params` are the kind's hyperparameters (the same keys as a config's `params` table).
    #[new]
    #[pyo3(signature = (kind, seed = 1, input_dim = 12, params = None))]
    fn new(kind: &str, seed: u64, input_dim: usize, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Model::build(kind, to_params(params)?, input_dim, seed)
    }

    /// Map encoded inputs (n × input_dim) to states (n × state_dim), float64, from a fresh state.
    fn run<'py>(&self, py_: Python<'py>, inputs: PyArrayLike2<'py, f64, AllowTypeChange>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x = inputs.as_array();
        let model = &self.inner;
        let run = py_.detach(|| guard(|| py(model.run(x))))?;
        Ok(run.states.into_pyarray(py_))
    }

    /// A stepper at the fresh start of `run`: `step(row)` gives the rows of `run` one at a time.
    fn start(&self) -> PyResult<Stepper> {
        guard(|| {
            let s = OwnedStepper::try_new(Arc::clone(&self.inner), |model| py(model.start()))?;
            let state = vec![0.0; s.borrow_dependent().state_dim()];
            Ok(Stepper { inner: std::sync::Mutex::new(s), state })
        })
    }

    /// The dataset's torques encoded as this model's trials encode them: the scale fitted on the
    /// training part (the first ⌊train_frac·n⌋ samples), applied to every sample.
    #[pyo3(signature = (dataset, train_frac = 0.8))]
    fn encode<'py>(&self, py_: Python<'py>, dataset: &Dataset, train_frac: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let ds = &dataset.inner;
        let split = py(Split::chronological(ds.len(), train_frac, 0.0, 1))?;
        let enc = self.inner.encoding().fit_on(ds.torques.view(), split.train);
        Ok(enc.apply(ds.torques.view()).into_pyarray(py_))
    }

    /// Registry name of the kind.
    #[getter]
    fn kind(&self) -> &str {
        &self.kind
    }
    /// Master seed it was built with.
    #[getter]
    fn seed(&self) -> u64 {
        self.seed
    }
    /// The hyperparameters given (defaults omitted).
    #[getter]
    fn params<'py>(&self, py_: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        params_dict(py_, &self.params)
    }
    /// Input channels expected.
    #[getter]
    fn input_dim(&self) -> usize {
        self.inner.input_dim()
    }
    /// State features per sample.
    #[getter]
    fn state_dim(&self) -> usize {
        self.inner.state_dim()
    }
    /// Neurons or units simulated (0 for the baselines).
    #[getter]
    fn neurons(&self) -> usize {
        self.inner.neurons()
    }
    /// Leading samples left out of readout training.
    #[getter]
    fn washout(&self) -> usize {
        self.inner.washout()
    }
    /// True for spiking models.
    #[getter]
    fn spiking(&self) -> bool {
        self.inner.spiking()
    }
    /// The input encoding as (centre, half_range): `centre + half_range · τ / max|τ_train|`.
    #[getter]
    fn encoding(&self) -> (f64, f64) {
        let resbench::data::encoding::Encoding::Symmetric { centre, half_range } = self.inner.encoding();
        (centre, half_range)
    }

    fn __repr__(&self) -> String {
        let mut parts = vec![format!("seed={}", self.seed)];
        parts.extend(self.params.iter().map(|(k, v)| format!("{k}={v}")));
        format!("<resbench model {}({})>", self.kind, parts.join(", "))
    }
}

/// A stepper borrowing the model it steps, boxed with that model's `Arc`: the stepper lives in
/// the same cell as its owner (`self_cell`), so Python can hold it after the `Model` is gone.
type BoxedStepper<'a> = Box<dyn reservoir::Stepper + 'a>;

self_cell::self_cell!(
    struct OwnedStepper {
        owner: Arc<dyn Reservoir>,
        #[covariant]
        dependent: BoxedStepper,
    }
);

/// A reservoir's dynamic state, advanced one encoded sample at a time (exactly the rows of
/// `run`); a bad row is an error and leaves the state as it was.
#[pyclass(module = "resbench._native")]
pub struct Stepper {
    /// A `Mutex` only to make the class `Sync` for PyO3; `step` takes `&mut self`, so it never waits.
    inner: std::sync::Mutex<OwnedStepper>,
    state: Vec<f64>,
}

#[pymethods]
impl Stepper {
    /// Advance by one encoded sample (input_dim values); returns its state (state_dim values),
    /// or writes it into `out` (a float64 array of state_dim values) and returns None.
    #[pyo3(signature = (row, out = None))]
    fn step<'py>(
        &mut self,
        py_: Python<'py>,
        row: PyArrayLike1<'py, f64, AllowTypeChange>,
        out: Option<PyReadwriteArray1<'py, f64>>,
    ) -> PyResult<Option<Bound<'py, PyArray1<f64>>>> {
        let row = row.as_array();
        let owned;
        let input: &[f64] = match row.as_slice() {
            Some(s) => s,
            None => {
                owned = row.to_vec();
                &owned
            }
        };
        let inner = self.inner.get_mut().map_err(|_| PyRuntimeError::new_err("stepper poisoned by an earlier internal error"))?;
        let state = &mut self.state;
        guard(|| inner.with_dependent_mut(|_, s| py(s.step(input, state))))?;
        match out {
            None => Ok(Some(PyArray1::from_slice(py_, &self.state))),
            Some(mut o) => {
                let n = self.state.len();
                let dst = o.as_slice_mut().map_err(|_| PyValueError::new_err("parameter `out`: expected a contiguous float64 array"))?;
                if dst.len() != n {
                    return Err(PyValueError::new_err(format!("parameter `out` = {} values: expected {n} values", dst.len())));
                }
                dst.copy_from_slice(&self.state);
                Ok(None)
            }
        }
    }
    /// Input channels per sample.
    #[getter]
    fn input_dim(&self) -> usize {
        self.with(|s| s.input_dim())
    }
    /// State features per sample.
    #[getter]
    fn state_dim(&self) -> usize {
        self.state.len()
    }
    /// Samples stepped so far.
    #[getter]
    fn samples(&self) -> u64 {
        self.with(|s| s.samples())
    }
}

impl Stepper {
    fn with<T: Default>(&self, f: impl FnOnce(&dyn reservoir::Stepper) -> T) -> T {
        self.inner.lock().map(|s| f(s.borrow_dependent().as_ref())).unwrap_or_default()
    }
}

/// Every registered kind: (name, one-line description, parameter table as
/// [(name, Rust type, documentation)]), in registry order.
#[pyfunction]
pub fn kinds() -> Vec<(String, String, Vec<(String, String, String)>)> {
    REGISTRY
        .iter()
        .map(|s| {
            let table = docs::PARAM_DOCS
                .iter()
                .find(|(k, _)| *k == s.name)
                .map(|(_, f)| f.iter().map(|(a, b, c)| (a.to_string(), b.to_string(), c.to_string())).collect())
                .unwrap_or_default();
            (s.name.to_string(), s.about.to_string(), table)
        })
        .collect()
}
