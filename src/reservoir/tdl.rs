//! `tdl`: the tapped-delay-line baseline, linear memory without a reservoir. The state is the
//! current encoded input and its L previous samples,
//!
//! ```text
//! s(t) = [u(t); u(t−1); …; u(t−L)]        (state_dim = input_dim · (L + 1))
//! ```
//!
//! so the ridge readout on it is a linear FIR filter of length L + 1 per channel. Samples before
//! the start are taken as u(0) (the sequence is extended by repeating its first sample: the robot
//! held still in its first pose, rather than an invented jump from 0 N·m), and `washout()` = L,
//! so the harness never trains on a padded row anyway. Encoding `UNIT` (as the ESN). L = 0 is
//! the `identity` baseline.

use ndarray::{s, Array2, ArrayView2};

use super::stream::{check_step, Stepper};
use super::{check_inputs, params, ModelSpec, Ops, ParamMap, Reservoir, Run};
use crate::data::encoding::Encoding;
use crate::error::Result;

/// Largest accepted number of lags.
pub const MAX_LAGS: usize = 10_000;

/// `tdl` hyperparameters.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct TdlParams {
    /// L, the number of previous samples (50 ms each in the GRF data) appended to the current
    /// one. Default 5; 0 ..= 10 000.
    pub lags: usize,
}

impl Default for TdlParams {
    fn default() -> Self {
        TdlParams { lags: 5 }
    }
}

impl TdlParams {
    /// Range check; the error names `lags`.
    pub fn validate(&self) -> Result<()> {
        crate::validate::count("lags", self.lags, 0, MAX_LAGS)
    }
}

/// The tapped delay line.
#[derive(Debug, Clone)]
pub struct Tdl {
    input_dim: usize,
    lags: usize,
}

impl Tdl {
    /// For `input_dim` channels (validates `p`).
    pub fn new(p: &TdlParams, input_dim: usize) -> Result<Tdl> {
        p.validate()?;
        Ok(Tdl { input_dim, lags: p.lags })
    }
}

fn build(p: &ParamMap, input_dim: usize, _seed: u64) -> Result<Box<dyn Reservoir>> {
    let p: TdlParams = params::from_map("tdl", p)?;
    Ok(Box::new(Tdl::new(&p, input_dim)?))
}

/// Registry entry.
pub const SPEC: ModelSpec = ModelSpec {
    name: "tdl",
    about: "linear-memory baseline: ridge on the current and `lags` (5) previous torques",
    build,
    search: None,
};

impl Reservoir for Tdl {
    fn name(&self) -> &str {
        "tdl"
    }
    fn input_dim(&self) -> usize {
        self.input_dim
    }
    fn state_dim(&self) -> usize {
        self.input_dim * (self.lags + 1)
    }
    fn neurons(&self) -> usize {
        0
    }
    fn fixed_params(&self) -> usize {
        0
    }
    fn encoding(&self) -> Encoding {
        Encoding::UNIT
    }
    fn washout(&self) -> usize {
        self.lags
    }
    fn is_baseline(&self) -> bool {
        true
    }
    fn run(&self, inputs: ArrayView2<f64>) -> Result<Run> {
        check_inputs(self, inputs)?;
        let (n, d) = (inputs.nrows(), self.input_dim);
        let mut states = Array2::<f64>::zeros((n, self.state_dim()));
        for k in 0..=self.lags {
            // Block k holds u(t − k); rows t < k repeat u(0).
            let mut block = states.slice_mut(s![.., k * d..(k + 1) * d]);
            let shift = k.min(n);
            block.slice_mut(s![shift.., ..]).assign(&inputs.slice(s![..n - shift, ..]));
            for t in 0..shift {
                block.row_mut(t).assign(&inputs.row(0));
            }
        }
        Ok(Run { states, ops: Ops::default() })
    }
    fn start(&self) -> Result<Box<dyn Stepper + '_>> {
        let d = self.input_dim;
        Ok(Box::new(TdlStepper { d, lags: self.lags, ring: vec![0.0; d * (self.lags + 1)], samples: 0 }))
    }
}

/// The delay line's stepper: the last L + 1 rows in a ring, row t in slot t mod (L + 1); the
/// first row fills every slot (the padding with u(0) of the batch form).
struct TdlStepper {
    d: usize,
    lags: usize,
    ring: Vec<f64>,
    samples: u64,
}

impl Stepper for TdlStepper {
    fn input_dim(&self) -> usize {
        self.d
    }
    fn state_dim(&self) -> usize {
        self.d * (self.lags + 1)
    }
    fn samples(&self) -> u64 {
        self.samples
    }
    fn ops(&self) -> Ops {
        Ops::default()
    }
    fn step(&mut self, input: &[f64], state: &mut [f64]) -> Result<()> {
        let (d, slots) = (self.d, self.lags + 1);
        check_step("tdl", self.samples, input, d, state, d * slots)?;
        let t = (self.samples % slots as u64) as usize;
        if self.samples == 0 {
            self.ring.chunks_exact_mut(d).for_each(|slot| slot.copy_from_slice(input));
        } else {
            self.ring[t * d..(t + 1) * d].copy_from_slice(input);
        }
        // Block k holds u(t − k), in slot (t − k) mod (L + 1).
        for (k, block) in state.chunks_exact_mut(d).enumerate() {
            let slot = (t + slots - k % slots) % slots;
            block.copy_from_slice(&self.ring[slot * d..(slot + 1) * d]);
        }
        self.samples += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::array;

    #[test]
    fn state_is_current_and_lagged_inputs_with_first_sample_padding() {
        let tdl = Tdl::new(&TdlParams { lags: 2 }, 2).unwrap();
        let u = array![[1.0, 10.0], [2.0, 20.0], [3.0, 30.0], [4.0, 40.0]];
        let s = tdl.run(u.view()).unwrap().states;
        let want = array![
            [1.0, 10.0, 1.0, 10.0, 1.0, 10.0],
            [2.0, 20.0, 1.0, 10.0, 1.0, 10.0],
            [3.0, 30.0, 2.0, 20.0, 1.0, 10.0],
            [4.0, 40.0, 3.0, 30.0, 2.0, 20.0],
        ];
        assert_eq!(s, want);
        assert_eq!((tdl.state_dim(), tdl.washout()), (6, 2));
        // Fewer samples than lags, and no samples.
        let s = tdl.run(array![[5.0, 6.0]].view()).unwrap().states;
        assert_eq!(s, array![[5.0, 6.0, 5.0, 6.0, 5.0, 6.0]]);
        assert_eq!(tdl.run(Array2::zeros((0, 2)).view()).unwrap().states.dim(), (0, 6));
    }

    #[test]
    fn zero_lags_is_identity_and_bad_lags_are_named() {
        let tdl = Tdl::new(&TdlParams { lags: 0 }, 3).unwrap();
        let u = array![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]];
        assert_eq!(tdl.run(u.view()).unwrap().states, u);
        let e = crate::reservoir::build("tdl", &params::parse_sets(&["lags=-1"]).unwrap(), 0).err().unwrap();
        assert!(e.to_string().contains("lags"), "{e}");
        let e = Tdl::new(&TdlParams { lags: MAX_LAGS + 1 }, 3).err().unwrap();
        assert!(e.to_string().contains("lags"), "{e}");
    }
}
