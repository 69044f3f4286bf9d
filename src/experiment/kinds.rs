//! Model kinds the harness can build: every registered reservoir (`reservoir::REGISTRY`) plus
//! kinds added through the API by code outside the crate (`examples/custom_reservoir.rs`), so a
//! custom `Reservoir` runs through the same planner, runner and report as the built-in ones.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::error::{Error, Result};
use crate::reservoir::{self, ParamMap, Reservoir};

/// A builder: validated parameters and a seed → a model.
pub type Builder = Arc<dyn Fn(&ParamMap, u64) -> Result<Box<dyn Reservoir>> + Send + Sync>;

/// The registry plus user-added kinds.
#[derive(Clone, Default)]
pub struct Kinds {
    extra: BTreeMap<String, Builder>,
}

impl Kinds {
    /// Only the registered kinds.
    pub fn registry() -> Kinds {
        Kinds::default()
    }

    /// Add a kind built outside the registry. Its name must not shadow a registered kind.
    pub fn add<F>(&mut self, name: &str, build: F) -> Result<&mut Self>
    where
        F: Fn(&ParamMap, u64) -> Result<Box<dyn Reservoir>> + Send + Sync + 'static,
    {
        if reservoir::find(name).is_ok() || self.extra.contains_key(name) {
            return Err(Error::param("kind", name, "a name not already registered (see `resbench list`)"));
        }
        self.extra.insert(name.to_string(), Arc::new(build));
        Ok(self)
    }

    /// True if `name` can be built.
    pub fn knows(&self, name: &str) -> bool {
        self.extra.contains_key(name) || reservoir::find(name).is_ok()
    }

    /// Build a model of kind `name`.
    pub fn build(&self, name: &str, params: &ParamMap, seed: u64) -> Result<Box<dyn Reservoir>> {
        match self.extra.get(name) {
            Some(b) => b(params, seed),
            None => reservoir::find(name).map_err(|_| self.unknown(name)).and_then(|s| (s.build)(params, seed)),
        }
    }

    fn unknown(&self, name: &str) -> Error {
        let mut known: Vec<&str> = reservoir::REGISTRY.iter().map(|s| s.name).collect();
        known.extend(self.extra.keys().map(String::as_str));
        Error::UnknownModel { name: name.to_string(), known: known.join(", ") }
    }
}
