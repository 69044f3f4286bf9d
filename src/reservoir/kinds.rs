//! Model kinds the harness and the report can build: every registered reservoir
//! ([`super::REGISTRY`]) plus kinds added through the API by code outside the crate
//! (`examples/custom_reservoir.rs`), so a custom `Reservoir` runs through the same planner,
//! runner, search and report as the built-in ones. What the report needs to know about a model
//! (spiking, baseline, liquid neurons) the built model says itself ([`Reservoir`]); what is
//! needed before building (the frontier search space) the kind carries.

use std::sync::Arc;

use super::registry::{self, ModelSpec};
use super::space::SearchSpace;
use super::{ParamMap, Reservoir};
use crate::error::{Error, Result};

/// A builder: parameters, input channels and a seed → a validated model.
pub type Builder = Arc<dyn Fn(&ParamMap, usize, u64) -> Result<Box<dyn Reservoir>> + Send + Sync>;

#[derive(Clone)]
struct Extra {
    name: String,
    build: Builder,
    search: Option<SearchSpace>,
}

/// The registry plus user-added kinds, in that order.
#[derive(Clone, Default)]
pub struct Kinds {
    extra: Vec<Extra>,
}

impl Kinds {
    /// Only the registered kinds.
    pub fn registry() -> Kinds {
        Kinds::default()
    }

    fn insert(&mut self, name: &str, build: Builder, search: Option<SearchSpace>) -> Result<&mut Self> {
        if self.knows(name) {
            return Err(Error::param("kind", name, "a name not already registered (see `resbench list`)"));
        }
        self.extra.push(Extra { name: name.to_string(), build, search });
        Ok(self)
    }

    /// Add a kind built outside the registry (no search space). Its name must not shadow a known kind.
    pub fn add<F>(&mut self, name: &str, build: F) -> Result<&mut Self>
    where
        F: Fn(&ParamMap, usize, u64) -> Result<Box<dyn Reservoir>> + Send + Sync + 'static,
    {
        self.insert(name, Arc::new(build), None)
    }

    /// Add a kind described by a full spec (builder and frontier search space).
    pub fn add_spec(&mut self, spec: ModelSpec) -> Result<&mut Self> {
        self.insert(spec.name, Arc::new(spec.build), spec.search)
    }

    /// True if `name` can be built.
    pub fn knows(&self, name: &str) -> bool {
        self.extra.iter().any(|e| e.name == name) || registry::find(name).is_ok()
    }

    /// Every kind name: registered ones first (registry order), then added ones (in order added).
    pub fn names(&self) -> Vec<&str> {
        registry::REGISTRY.iter().map(|s| s.name).chain(self.extra.iter().map(|e| e.name.as_str())).collect()
    }

    /// Build a model of kind `name` for `input_dim` channels.
    pub fn build(&self, name: &str, params: &ParamMap, input_dim: usize, seed: u64) -> Result<Box<dyn Reservoir>> {
        match self.extra.iter().find(|e| e.name == name) {
            Some(e) => (e.build)(params, input_dim, seed),
            None => registry::find(name).map_err(|_| self.unknown(name)).and_then(|s| (s.build)(params, input_dim, seed)),
        }
    }

    /// The frontier search space of a kind, if it has one.
    pub fn search_space(&self, name: &str) -> Option<SearchSpace> {
        match self.extra.iter().find(|e| e.name == name) {
            Some(e) => e.search,
            None => registry::find(name).ok().and_then(|s| s.search),
        }
    }

    /// The names of the kinds that have a search space.
    pub fn searchable(&self) -> Vec<&str> {
        self.names().into_iter().filter(|n| self.search_space(n).is_some()).collect()
    }

    fn unknown(&self, name: &str) -> Error {
        Error::UnknownModel { name: name.to_string(), known: self.names().join(", ") }
    }
}
