//! `esn`: the leaky-integrator tanh Echo State Network (Jaeger 2001; the 100-unit ESN the paper
//! compares with, its reference \[21\]), with ReservoirPy's hyperparameter names.
//!
//! ```text
//! x(t) = (1 − lr)·x(t−1) + lr·tanh( W_in·[1; u(t)] + W·x(t−1) ),   x(−1) = 0
//! state handed to the readout: x(t), or [x(t); u(t)] with `include_input`
//! ```
//!
//! u(t) are the torques encoded with [`Encoding::UNIT`] ([−1, 1], 0 N·m ↦ 0). W is sparse
//! (N(0, 1) entries, density `rc_connectivity`) rescaled so that its largest |eigenvalue| (from
//! all its eigenvalues, `crate::linalg`) equals `sr`; W_in = [bias | inputs] has ±`bias` /
//! ±`input_scaling` entries with density `input_connectivity` ([`weights`]). For sr < 1 and tanh's slope ≤ 1 the network
//! forgets its initial state (echo state property); the first `washout` states are transients.
//!
//! **Hyperparameters of \[21\] are not published.** The defaults here are ReservoirPy's (and
//! sr = 0.9); the values used in the tables are chosen by the harness's validation-split search
//! (the same search and budget every model gets), not tuned by hand on the test set.
//!
//! Cost per step: `W.work() + W_in.work()` multiply-adds (dense: all entries; sparse: the non-zeros and padding,
//! see [`matrix`] for the storage rule) plus `units` for the leak, and `units` tanh evaluations.
//! `Run::ops.multiply_adds` counts exactly these multiply-adds. tanh is this crate's own
//! vectorised one ([`tanh`], within 4 ulp of glibc's, the same bits on every CPU). The step
//! loop allocates nothing:
//! the state row t − 1 is read from, and row t written into, the output matrix itself. The
//! stepper ([`Reservoir::start`]) keeps x(t−1) and runs the same update. The kernels run on the
//! [`Kernel`] level chosen at build time ([`crate::simd`]: the widest the CPU runs, or
//! `RESBENCH_SIMD`); every level gives the same bits.

mod kernels;
pub mod matrix;
pub mod params;
pub mod search;
pub mod tanh;
pub mod weights;

use ndarray::{Array2, ArrayView1, ArrayView2};

pub use matrix::{Kernel, Matrix};
pub use params::{EsnParams, Storage};

use super::stream::{check_finite, check_step, Stepper};
use super::{check_inputs, params as pmap, ModelSpec, Ops, ParamMap, Reservoir, Run};
use crate::data::encoding::Encoding;
use crate::error::{Error, Result};

/// A built ESN: immutable weights; the dynamic state lives inside `run`.
#[derive(Debug, Clone)]
pub struct Esn {
    units: usize,
    inputs: usize,
    lr: f64,
    washout: usize,
    include_input: bool,
    /// W (units × units).
    w: Matrix,
    /// [bias | W_in] (units × (1 + inputs)).
    w_in: Matrix,
    kernel: Kernel,
}

impl Esn {
    /// Draw the weights for `inputs` channels from `seed`'s weight stream (validates `p`).
    pub fn new(p: &EsnParams, inputs: usize, seed: u64) -> Result<Esn> {
        p.validate()?;
        let w = weights::recurrent(p, seed)?;
        let w_in = weights::input(p, inputs, seed);
        Esn::from_matrices(w.view(), w_in.view(), p.lr, p.washout, p.include_input, p.storage)
    }

    /// From given matrices: `w` (units × units) and `w_in` = [bias | inputs]
    /// (units × (1 + inputs)), used as they are (no rescaling).
    pub fn from_matrices(
        w: ArrayView2<f64>,
        w_in: ArrayView2<f64>,
        lr: f64,
        washout: usize,
        include_input: bool,
        storage: Storage,
    ) -> Result<Esn> {
        let units = w.nrows();
        if units == 0 || w.ncols() != units {
            return Err(Error::param("W", format!("{:?}", w.dim()), "a non-empty square matrix"));
        }
        if w_in.nrows() != units || w_in.ncols() == 0 {
            return Err(Error::param(
                "W_in",
                format!("{:?}", w_in.dim()),
                &format!("{units} rows (one per unit) and 1 + inputs columns"),
            ));
        }
        if !(lr > 0.0 && lr <= 1.0) {
            return Err(Error::param("lr", lr, "a number in (0, 1]"));
        }
        if w.iter().chain(w_in.iter()).any(|v| !v.is_finite()) {
            return Err(Error::param("W, W_in", "a non-finite entry", "finite weights"));
        }
        Ok(Esn {
            units,
            inputs: w_in.ncols() - 1,
            lr,
            washout,
            include_input,
            w: Matrix::from_dense(w, storage),
            w_in: Matrix::from_dense(w_in, storage),
            kernel: Kernel::chosen()?,
        })
    }

    /// The recurrent matrix as stored.
    pub fn recurrent(&self) -> &Matrix {
        &self.w
    }

    /// The input matrix [bias | W_in] as stored.
    pub fn input_matrix(&self) -> &Matrix {
        &self.w_in
    }

    /// Run from a given initial state x(−1) = `state0` (length `units`) instead of 0: for the
    /// echo-state-property test and for warm starts.
    pub fn run_from(&self, inputs: ArrayView2<f64>, state0: ArrayView1<f64>) -> Result<Run> {
        check_inputs(self, inputs)?;
        if state0.len() != self.units {
            return Err(Error::param("state0", format!("length {}", state0.len()), &format!("length {} (units)", self.units)));
        }
        if let Some(((r, c), v)) = inputs.indexed_iter().find(|(_, v)| !v.is_finite()) {
            return Err(Error::param(
                "inputs",
                format!("{v} at sample {r}, channel {c}"),
                "finite encoded inputs",
            ));
        }
        let n = inputs.nrows();
        let (units, d) = (self.units, self.state_dim());
        let mut states = Array2::<f64>::zeros((n, d));
        let x0: Vec<f64> = state0.iter().copied().collect();
        let mut aug = vec![0.0; 1 + self.inputs];
        aug[0] = 1.0;
        let mut pre = vec![0.0; units];
        let buf = states.as_slice_mut().expect("fresh array is in standard layout");
        for (t, u) in inputs.rows().into_iter().enumerate() {
            for (a, &v) in aug[1..].iter_mut().zip(u.iter()) {
                *a = v;
            }
            let (done, rest) = buf.split_at_mut(t * d);
            let prev: &[f64] = if t == 0 { &x0 } else { &done[(t - 1) * d..(t - 1) * d + units] };
            self.update(&aug, &mut pre, prev, &mut rest[..d]);
        }
        Ok(Run { states, ops: Ops { multiply_adds: self.work_per_step() * n as u64, ..Ops::default() } })
    }

    /// Use the given kernel instead of the one chosen at build time (every kernel gives the
    /// same bits; for tests and benchmarks of each compiled path).
    pub fn with_kernel(mut self, kernel: Kernel) -> Esn {
        self.kernel = kernel;
        self
    }

    /// The kernel the step runs on.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Multiply-adds per step (see the module).
    fn work_per_step(&self) -> u64 {
        (self.w.work() + self.w_in.work() + self.units) as u64
    }

    /// One step: `row` (state_dim) = the state after x(t−1) = `prev` (units) with input
    /// `aug` = [1; u(t)]; `pre` is scratch (units). The one update `run` and the stepper share.
    #[inline]
    fn update(&self, aug: &[f64], pre: &mut [f64], prev: &[f64], row: &mut [f64]) {
        let units = self.units;
        pre.fill(0.0);
        self.w_in.mul_add_to(aug, pre, self.kernel);
        self.w.mul_add_to(prev, pre, self.kernel);
        tanh::leak(self.kernel, pre, prev, &mut row[..units], 1.0 - self.lr, self.lr);
        if self.include_input {
            row[units..].copy_from_slice(&aug[1..]);
        }
    }
}

/// The ESN's stepper: x(t−1), the augmented input [1; u(t)] and the scratch of [`Esn::update`].
struct EsnStepper<'a> {
    esn: &'a Esn,
    x: Vec<f64>,
    aug: Vec<f64>,
    pre: Vec<f64>,
    samples: u64,
}

impl Stepper for EsnStepper<'_> {
    fn input_dim(&self) -> usize {
        self.esn.inputs
    }
    fn state_dim(&self) -> usize {
        self.esn.state_dim()
    }
    fn samples(&self) -> u64 {
        self.samples
    }
    fn ops(&self) -> Ops {
        Ops { multiply_adds: self.esn.work_per_step() * self.samples, ..Ops::default() }
    }
    fn step(&mut self, input: &[f64], state: &mut [f64]) -> Result<()> {
        let e = self.esn;
        check_step("esn", self.samples, input, e.inputs, state, e.state_dim())?;
        check_finite("esn", self.samples, input)?;
        self.aug[1..].copy_from_slice(input);
        e.update(&self.aug, &mut self.pre, &self.x, state);
        self.x.copy_from_slice(&state[..e.units]);
        self.samples += 1;
        Ok(())
    }
}

fn build(p: &ParamMap, input_dim: usize, seed: u64) -> Result<Box<dyn Reservoir>> {
    let p: EsnParams = pmap::from_map("esn", p)?;
    Ok(Box::new(Esn::new(&p, input_dim, seed)?))
}

/// Registry entry.
pub const SPEC: ModelSpec = ModelSpec {
    name: "esn",
    about: "leaky tanh Echo State Network (ReservoirPy names; 100 units, sr 0.9 by default)",
    build,
    search: Some(search::SPACE),
};

impl Reservoir for Esn {
    fn name(&self) -> &str {
        "esn"
    }
    fn input_dim(&self) -> usize {
        self.inputs
    }
    fn state_dim(&self) -> usize {
        self.units + if self.include_input { self.inputs } else { 0 }
    }
    fn neurons(&self) -> usize {
        self.units
    }
    /// Non-zero recurrent, input and bias weights.
    fn fixed_params(&self) -> usize {
        self.w.nnz() + self.w_in.nnz()
    }
    fn encoding(&self) -> Encoding {
        Encoding::UNIT
    }
    fn washout(&self) -> usize {
        self.washout
    }
    fn run(&self, inputs: ArrayView2<f64>) -> Result<Run> {
        self.run_from(inputs, ndarray::Array1::zeros(self.units).view())
    }
    /// The first input run in full; each other one from the state before its first row that
    /// differs (the same update on the same state: the same bits).
    fn run_forked(&self, inputs: &[ArrayView2<f64>]) -> Option<Result<Vec<Run>>> {
        if !super::one_shape(inputs) {
            return None;
        }
        let (first, n) = (inputs[0], inputs[0].nrows());
        let base = match self.run(first) {
            Ok(r) => r,
            Err(e) => return Some(Err(e)),
        };
        let mut runs = vec![base.clone()];
        for x in &inputs[1..] {
            let r = (0..n).find(|&t| x.row(t).iter().zip(first.row(t).iter()).any(|(a, b)| a.to_bits() != b.to_bits())).unwrap_or(n);
            if r == n {
                runs.push(base.clone());
                continue;
            }
            let x0 = if r == 0 { ndarray::Array1::zeros(self.units) } else { base.states.slice(ndarray::s![r - 1, ..self.units]).to_owned() };
            let tail = match self.run_from(x.slice(ndarray::s![r.., ..]), x0.view()) {
                Ok(t) => t,
                Err(e) => return Some(Err(e)),
            };
            let mut states = base.states.clone();
            states.slice_mut(ndarray::s![r.., ..]).assign(&tail.states);
            runs.push(Run { states, ops: base.ops });
        }
        Some(Ok(runs))
    }
    fn start(&self) -> Result<Box<dyn Stepper + '_>> {
        let mut aug = vec![0.0; 1 + self.inputs];
        aug[0] = 1.0;
        Ok(Box::new(EsnStepper { esn: self, x: vec![0.0; self.units], aug, pre: vec![0.0; self.units], samples: 0 }))
    }
}

#[cfg(test)]
mod tests;
