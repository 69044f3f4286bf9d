//! Arguments shared by the commands that build one registered model (`run`, `train`, `time`,
//! `diagnose`) and by those that fit one on a dataset (`run`, `train`).

use std::path::PathBuf;

use resbench::readout::Ridge;
use resbench::reservoir::{self, params, ParamMap, Reservoir};

/// `--model KIND --set KEY=VALUE … --seed S`.
#[derive(clap::Args, Debug, Clone)]
pub struct ModelArgs {
    /// Registered model name (see `resbench list`).
    #[arg(long)]
    pub model: String,
    /// Model hyperparameter, repeatable: --set sr=0.9 --set units=200.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Master seed of the model (and of any probe inputs).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl ModelArgs {
    /// The `--set` values as a parameter map (an error names the malformed one).
    pub fn params(&self) -> resbench::Result<ParamMap> {
        params::parse_sets(&self.sets)
    }

    /// The model, built and validated by its kind.
    pub fn build(&self) -> resbench::Result<Box<dyn Reservoir>> {
        reservoir::build(&self.model, &self.params()?, self.seed)
    }
}

/// `--dataset FILE --train-frac F --ridge K`.
#[derive(clap::Args, Debug, Clone)]
pub struct FitArgs {
    /// Dataset CSV (schema: t_s, tau_<leg>_<joint> ×12, grf_<leg> ×4).
    #[arg(long)]
    pub dataset: PathBuf,
    /// Fraction of samples (from the start) used for training; the rest is the test split.
    #[arg(long, default_value_t = 0.8, allow_negative_numbers = true)]
    pub train_frac: f64,
    /// Readout ridge k (≥ 0; 0 = least squares).
    #[arg(long, default_value_t = Ridge::default().ridge, allow_negative_numbers = true)]
    pub ridge: f64,
}

/// What `export-lsm` and `export-lif` share: the network of a seed and the first N samples of a
/// dataset, written as a NEST network directory.
#[derive(clap::Args, Debug, Clone)]
pub struct ExportArgs {
    /// Dataset CSV; its first N torque samples are the inputs (patterns).
    #[arg(long)]
    pub dataset: PathBuf,
    /// Number of samples (patterns) N.
    #[arg(long, default_value_t = 5000)]
    pub patterns: usize,
    /// Master seed (network, noise and input draws; as `resbench run --seed S`).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Model hyperparameter, repeatable: --set n_exc=14 (lsm), --set lambda=4 (maass).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Output directory (fixture format, for scripts/peers/nest_lsm.py or nest_lif.py and
    /// `resbench replay`).
    #[arg(long)]
    pub out: PathBuf,
}

impl ExportArgs {
    /// The model's parameters (validated by `kind`) and the encoded first N samples.
    pub fn load<P: serde::de::DeserializeOwned>(&self, kind: &str) -> resbench::Result<(P, ndarray::Array2<f64>)> {
        let ds = resbench::data::csv::read_dataset(&self.dataset, 2)?;
        let inputs = resbench::nest::export::encode_head(&ds, self.patterns)?;
        Ok((params::from_map(kind, &params::parse_sets(&self.sets)?)?, inputs))
    }
}
