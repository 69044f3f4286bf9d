//! The registry: every reservoir variant by name. Adding a variant is one line here.

use super::{ParamMap, Reservoir};
use crate::error::{Error, Result};

/// How to build one registered variant.
pub struct ModelSpec {
    /// The name used on the command line and in configs (`kind = "esn"`).
    pub name: &'static str,
    /// One line for `resbench list`.
    pub about: &'static str,
    /// Build from user parameters and a master seed (validates the parameters first).
    pub build: fn(&ParamMap, u64) -> Result<Box<dyn Reservoir>>,
}

/// Every registered variant.
pub static REGISTRY: &[ModelSpec] = &[
    super::identity::SPEC,
    super::lsm::SPEC,
    super::esn::SPEC,
    super::tdl::SPEC,
];

/// The spec of a registered model.
pub fn find(name: &str) -> Result<&'static ModelSpec> {
    REGISTRY.iter().find(|s| s.name == name).ok_or_else(|| Error::UnknownModel {
        name: name.to_string(),
        known: REGISTRY.iter().map(|s| s.name).collect::<Vec<_>>().join(", "),
    })
}

/// Build a registered model by name.
pub fn build(name: &str, params: &ParamMap, seed: u64) -> Result<Box<dyn Reservoir>> {
    (find(name)?.build)(params, seed)
}
