//! Config entries shared by the sections: datasets, models, and a model configuration to run
//! (a model with a readout ridge), plus the error helpers every section uses.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::Error;
use crate::readout::Rls;
use crate::reservoir::ParamMap;

/// One terrain's dataset.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetConfig {
    /// Terrain name used in tables (`flat`, `downhill`, `uphill`).
    pub name: String,
    /// CSV in the dataset schema.
    pub path: PathBuf,
    /// Heading the report's rankings put the dataset under (`"the paper's conditions"`);
    /// default: the dataset's own name.
    #[serde(default)]
    pub group: Option<String>,
}

/// One model: `{ name = "lsm_paper", kind = "lsm", params = { … } }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelConfig {
    /// Name in tables and figures (unique).
    pub name: String,
    /// Registry name (`resbench list`) or a kind added through the harness API.
    pub kind: String,
    /// Hyperparameters handed to the builder (validated by the model itself).
    #[serde(default)]
    pub params: ParamMap,
    /// The GRF readout: `"ridge"` (default, the paper's) or `"rls"` (recursive least squares run
    /// once over the training rows, `readout::rls`).
    #[serde(default)]
    pub readout: ReadoutKind,
    /// RLS hyperparameters `{ lambda, delta }` (defaults 1.0 and 1000); only with `readout = "rls"`.
    #[serde(default)]
    pub rls: Option<Rls>,
}

/// Which GRF readout a model entry trains.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ReadoutKind {
    /// Ridge regression (closed form).
    #[default]
    Ridge,
    /// Recursive least squares.
    Rls,
}

impl ModelConfig {
    /// This model at a readout ridge.
    pub fn at_ridge(&self, ridge: f64) -> ModelRun {
        let rls = (self.readout == ReadoutKind::Rls).then(|| self.rls.unwrap_or_default());
        ModelRun { name: self.name.clone(), kind: self.kind.clone(), params: self.params.clone(), ridge, rls }
    }
}

/// A model configuration to run: name, kind, params and readout ridge.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelRun {
    pub name: String,
    pub kind: String,
    pub params: ParamMap,
    pub ridge: f64,
    /// `Some`: the readout is RLS with these hyperparameters (the ridge is then unused).
    pub rls: Option<Rls>,
}

/// A config error naming the file, the key, the value and what was expected.
pub fn bad(file: &Path, key: &str, value: impl std::fmt::Display, expected: &str) -> Error {
    Error::Config { file: file.to_path_buf(), msg: format!("key `{key}` = {value}: expected {expected}") }
}

/// Letters, digits, `_` or `-` only.
pub fn is_word(s: &str) -> bool {
    s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}
