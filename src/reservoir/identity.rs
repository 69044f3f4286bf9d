//! `identity`: the memory-less baseline. The state is the encoded current torques, so the ridge
//! readout on it is a linear map from the 12 current torques to the 4 GRFs.

use ndarray::ArrayView2;

use super::stream::{check_step, Stepper};
use super::{check_inputs, params, ModelSpec, Ops, ParamMap, Reservoir, Run};
use crate::data::encoding::Encoding;
use crate::error::Result;

/// `identity` has no hyperparameters; any key is an error.
#[derive(Debug, Clone, Default, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct IdentityParams {}

/// The identity "reservoir".
#[derive(Debug, Clone)]
pub struct Identity {
    input_dim: usize,
}

impl Identity {
    /// For `input_dim` channels.
    pub fn new(input_dim: usize) -> Self {
        Identity { input_dim }
    }
}

fn build(p: &ParamMap, input_dim: usize, _seed: u64) -> Result<Box<dyn Reservoir>> {
    let _: IdentityParams = params::from_map("identity", p)?;
    Ok(Box::new(Identity::new(input_dim)))
}

/// Registry entry.
pub const SPEC: ModelSpec = ModelSpec {
    name: "identity",
    about: "memory-less baseline: ridge on the current 12 torques (scaled to [-1, 1])",
    build,
    search: None,
};

impl Reservoir for Identity {
    fn name(&self) -> &str {
        "identity"
    }
    fn input_dim(&self) -> usize {
        self.input_dim
    }
    fn state_dim(&self) -> usize {
        self.input_dim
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
    fn is_baseline(&self) -> bool {
        true
    }
    fn run(&self, inputs: ArrayView2<f64>) -> Result<Run> {
        check_inputs(self, inputs)?;
        Ok(Run { states: inputs.to_owned(), ops: Ops::default() })
    }
    fn start(&self) -> Result<Box<dyn Stepper + '_>> {
        Ok(Box::new(IdentityStepper { dim: self.input_dim, samples: 0 }))
    }
}

/// The identity's stepper: the state is the input row.
struct IdentityStepper {
    dim: usize,
    samples: u64,
}

impl Stepper for IdentityStepper {
    fn input_dim(&self) -> usize {
        self.dim
    }
    fn state_dim(&self) -> usize {
        self.dim
    }
    fn samples(&self) -> u64 {
        self.samples
    }
    fn ops(&self) -> Ops {
        Ops::default()
    }
    fn step(&mut self, input: &[f64], state: &mut [f64]) -> Result<()> {
        check_step("identity", self.samples, input, self.dim, state, self.dim)?;
        state.copy_from_slice(input);
        self.samples += 1;
        Ok(())
    }
}
