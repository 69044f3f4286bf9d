//! `gru`: a small gated recurrent network trained end to end, the model a robotics reader would
//! pick instead of a random reservoir (GRF and contact estimators from proprioception are
//! usually small GRUs or LSTMs). A GRU rather than an LSTM: for the same hidden size it has
//! three quarters of the weights and work per step (three gates against four) and no cell state,
//! so "hidden size = neuron budget" compares like with like, and it trains as well as an LSTM on
//! short-memory regression of this kind.
//!
//! ```text
//! r(t) = σ(W_ir u(t) + b_ir + W_hr h(t−1) + b_hr)
//! z(t) = σ(W_iz u(t) + b_iz + W_hz h(t−1) + b_hz)
//! n(t) = tanh(W_in u(t) + b_in + r(t) ⊙ (W_hn h(t−1) + b_hn))
//! h(t) = (1 − z(t)) ⊙ n(t) + z(t) ⊙ h(t−1),        h(−1) = 0
//! training head: ŷ(t) = W_out h(t) + b_out          (Q = 4 scaled GRFs)
//! ```
//!
//! (PyTorch's and candle's convention), u(t) the torques encoded to [−1, 1] (`UNIT`).
//!
//! **Where it fits the protocol** (`docs/models.md` §8, [`crate::reservoir::trained`]): the
//! model [`trains`](Reservoir::trains); in each trial it is trained on the trial's training rows
//! only (inputs and min–max scaled targets; it holds out their last `val_frac` for early
//! stopping and the learning rate), by truncated backpropagation through time in candle
//! (`train.rs`). The trained network then runs over every sample and its hidden states h(t)
//! are the states: the benchmark's ridge readout is fitted on them as on every reservoir's, so
//! the GRU is scored exactly as the others (the ridge on h(t) can only match or beat the trained
//! head on the training rows). Before training (`resbench diagnose`, `Reservoir::run` on a
//! freshly built model) it is the GRU at its seeded initial weights.
//!
//! **Counts**: `neurons()` = H; `fixed_params()` = 0 (nothing is random and fixed);
//! `trained_params()` = 3H(D + H) + 6H (recurrent weights and both bias vectors) + (H + 1)·Q
//! (the head, trained too though the ridge readout replaces it), and the trial adds the
//! readout's. `Run::ops.multiply_adds` = 3H(D + H) + 3H per sample (inference; training cost is
//! measured as time, in the trial's fit time).
//!
//! **Numerics**: inference is order-fixed f64 (`cell.rs`), the same bits on every CPU for given
//! weights; `run` and the stepper share the one step function. Training (f32) is
//! bit-reproducible on one machine and thread count, not across CPUs (`train.rs`).

pub mod cell;
pub mod memo;
pub mod params;
pub mod search;
pub mod train;

use ndarray::{Array2, ArrayView2};

use super::stream::{check_finite, check_step, Stepper};
use super::{check_inputs, params as model_params, ModelSpec, Ops, ParamMap, Reservoir, Run, Supervision, Trained};
use super::esn::Kernel;
use crate::data::encoding::Encoding;
use crate::error::{Error, Result};

pub use cell::{Cell, Weights};
pub use params::GruParams;

/// The GRU: its parameters, seed and weights (initial, or trained).
#[derive(Debug, Clone)]
pub struct Gru {
    p: GruParams,
    seed: u64,
    cell: Cell,
    trained: bool,
}

impl Gru {
    /// At its seeded initial weights, for `input_dim` channels (validates `p`).
    pub fn new(p: &GruParams, input_dim: usize, seed: u64) -> Result<Gru> {
        p.validate()?;
        if input_dim == 0 {
            return Err(Error::param("gru inputs", 0, "at least one input channel"));
        }
        Ok(Gru { p: p.clone(), seed, cell: Cell::new(Weights::init(input_dim, p.hidden, seed), Kernel::chosen()?), trained: false })
    }

    /// The weights (initial, or trained).
    pub fn weights(&self) -> &Weights {
        self.cell.weights()
    }

    /// Whether these are trained weights.
    pub fn is_trained(&self) -> bool {
        self.trained
    }

    /// Train on `sup` (see `train.rs`); the trained model and its curve. A training is a
    /// function of the parameters, the seed and the rows, so it is remembered ([`memo`]): the
    /// trials that train on the same rows (Table I's clean run, its fault scenarios, Table III's
    /// transfers from the same training set) share one training.
    pub fn fit(&self, sup: &Supervision) -> Result<(Gru, train::Fit)> {
        let key = memo::Key::new(&self.p, self.seed, self.weights().d, sup);
        if let Some(f) = memo::get(&key) {
            return Ok((self.with_trained(&f)?, f));
        }
        let init = self.weights().clone().with_head(sup.targets.ncols(), self.seed);
        let f = train::fit(init, &self.p, sup, Kernel::chosen()?)?;
        memo::put(key, &f);
        Ok((self.with_trained(&f)?, f))
    }

    fn with_trained(&self, f: &train::Fit) -> Result<Gru> {
        Ok(Gru { p: self.p.clone(), seed: self.seed, cell: Cell::new(f.weights.clone(), Kernel::chosen()?), trained: true })
    }
}

fn build(p: &ParamMap, input_dim: usize, seed: u64) -> Result<Box<dyn Reservoir>> {
    let p: GruParams = model_params::from_map("gru", p)?;
    Ok(Box::new(Gru::new(&p, input_dim, seed)?))
}

/// Registry entry.
pub const SPEC: ModelSpec = ModelSpec {
    name: "gru",
    about: "trained baseline: a GRU of `hidden` (50) units trained by truncated BPTT on each trial's training rows; ridge on its hidden states",
    build,
    search: Some(search::SPACE),
};

impl Reservoir for Gru {
    fn name(&self) -> &str {
        "gru"
    }
    fn input_dim(&self) -> usize {
        self.weights().d
    }
    fn state_dim(&self) -> usize {
        self.weights().h
    }
    fn neurons(&self) -> usize {
        self.weights().h
    }
    fn fixed_params(&self) -> usize {
        0
    }
    fn trained_params(&self) -> usize {
        self.weights().count()
    }
    fn encoding(&self) -> Encoding {
        Encoding::UNIT
    }
    fn washout(&self) -> usize {
        self.p.washout
    }
    fn trains(&self) -> bool {
        !self.trained
    }
    fn train(&self, sup: &Supervision) -> Result<Trained> {
        let (g, f) = self.fit(sup)?;
        Ok(Trained { model: Box::new(g), curve: f.curve, best_epoch: f.best_epoch })
    }
    fn run(&self, inputs: ArrayView2<f64>) -> Result<Run> {
        check_inputs(self, inputs)?;
        let mut stepper = GruStepper::new(self);
        let mut states = Array2::<f64>::zeros((inputs.nrows(), self.weights().h));
        let mut row = vec![0.0; self.weights().d];
        for (u, mut x) in inputs.rows().into_iter().zip(states.rows_mut()) {
            row.iter_mut().zip(u.iter()).for_each(|(a, b)| *a = *b);
            stepper.step(&row, x.as_slice_mut().expect("rows of a fresh array are contiguous"))?;
        }
        Ok(Run { states, ops: stepper.ops() })
    }
    fn start(&self) -> Result<Box<dyn Stepper + '_>> {
        Ok(Box::new(GruStepper::new(self)))
    }
}

/// The GRU's stepper: h(t−1) and the step's buffers.
struct GruStepper<'a> {
    m: &'a Gru,
    h: Vec<f64>,
    next: Vec<f64>,
    s: cell::Scratch,
    samples: u64,
}

impl<'a> GruStepper<'a> {
    fn new(m: &'a Gru) -> GruStepper<'a> {
        let u = m.weights().h;
        GruStepper { m, h: vec![0.0; u], next: vec![0.0; u], s: m.cell.scratch(), samples: 0 }
    }
}

impl Stepper for GruStepper<'_> {
    fn input_dim(&self) -> usize {
        self.m.weights().d
    }
    fn state_dim(&self) -> usize {
        self.m.weights().h
    }
    fn samples(&self) -> u64 {
        self.samples
    }
    fn ops(&self) -> Ops {
        Ops { multiply_adds: self.m.weights().ops_per_step() * self.samples, ..Ops::default() }
    }
    fn step(&mut self, input: &[f64], state: &mut [f64]) -> Result<()> {
        check_step("gru", self.samples, input, self.m.weights().d, state, self.m.weights().h)?;
        check_finite("gru", self.samples, input)?;
        self.m.cell.step(input, &self.h, &mut self.next, &mut self.s);
        std::mem::swap(&mut self.h, &mut self.next);
        state.copy_from_slice(&self.h);
        self.samples += 1;
        Ok(())
    }
}
