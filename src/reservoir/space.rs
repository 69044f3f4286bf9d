//! Search spaces: how a model kind draws a candidate configuration under a neuron budget N, for
//! the accuracy–efficiency frontier. Each searchable kind provides a [`SearchSpace`] in its
//! [`super::ModelSpec`] (the LSM's in `lsm/search.rs`, the ESN's in `esn/search.rs`); a kind
//! added outside the crate gives its own to `Kinds::add_spec`.
//!
//! The draws are the crate's one implementation of each distribution (the structural search of
//! `crate::selection` uses the same [`draw`]):
//!
//! ```text
//! uniform U[lo, hi]:      lo + u·(hi − lo)
//! log-uniform logU[lo, hi]: exp(ln lo + u·(ln hi − ln lo)), clamped to [lo, hi]
//! log-uniform integer:    ⌊logU[lo, hi + 1]⌋ clamped to [lo, hi]
//! ```
//!
//! with u ~ U[0, 1) from the caller's seeded ChaCha8 stream. Real values are rounded to three
//! significant digits ([`sig3`]) so that the canonical params, and so the trial keys, stay short
//! and stable; integers are exact.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use toml::Value;

use super::ParamMap;

/// Round to three significant digits (the shortest decimal of `{:.2e}`).
pub fn sig3(v: f64) -> f64 {
    format!("{v:.2e}").parse().unwrap_or(v)
}

/// One draw from U[lo, hi] or, with `log`, from logU[lo, hi] (see the module doc).
pub fn draw(r: &mut ChaCha8Rng, lo: f64, hi: f64, log: bool) -> f64 {
    let u = r.random::<f64>();
    if log {
        (lo.ln() + u * (hi.ln() - lo.ln())).exp().clamp(lo, hi)
    } else {
        lo + u * (hi - lo)
    }
}

/// A model kind's search space.
#[derive(Debug, Clone, Copy)]
pub struct SearchSpace {
    /// How the budget N maps to the model's size, for the report (`LSM: n_exc + n_inh = budget`).
    pub budget: &'static str,
    /// The one integer parameter that equals the budget, if there is one (`units`, `hidden`):
    /// a model of such a kind can run at every budget unsearched (`[frontier] sized`).
    pub size: Option<&'static str>,
    /// Draw one candidate under budget N into the sampler's params. It must draw a fixed number
    /// of values in a fixed order, so that trajectories are reproducible.
    pub sample: fn(usize, &mut Sampler),
}

/// Draws values into a parameter table, over a base table.
pub struct Sampler<'a> {
    r: &'a mut ChaCha8Rng,
    p: ParamMap,
}

impl<'a> Sampler<'a> {
    /// Over `base` (its keys are kept unless a draw overrides them).
    pub fn new(r: &'a mut ChaCha8Rng, base: &ParamMap) -> Sampler<'a> {
        Sampler { r, p: base.clone() }
    }
    /// U[lo, hi].
    pub fn u(&mut self, lo: f64, hi: f64) -> f64 {
        draw(self.r, lo, hi, false)
    }
    /// logU[lo, hi].
    pub fn log_u(&mut self, lo: f64, hi: f64) -> f64 {
        draw(self.r, lo, hi, true)
    }
    /// A log-uniform integer in [lo, max(lo, hi)].
    pub fn log_int(&mut self, lo: usize, hi: usize) -> usize {
        let hi = hi.max(lo);
        (self.log_u(lo as f64, hi as f64 + 1.0).floor() as usize).clamp(lo, hi)
    }
    /// True with probability ½.
    pub fn coin(&mut self) -> bool {
        self.r.random::<f64>() < 0.5
    }
    /// Set a real parameter (rounded to three significant digits).
    pub fn float(&mut self, k: &str, v: f64) {
        self.p.insert(k.into(), Value::Float(sig3(v)));
    }
    /// Set an integer parameter.
    pub fn int(&mut self, k: &str, v: usize) {
        self.p.insert(k.into(), Value::Integer(v as i64));
    }
    /// Set a text parameter.
    pub fn text(&mut self, k: &str, v: &str) {
        self.p.insert(k.into(), Value::String(v.into()));
    }
    /// Set a boolean parameter.
    pub fn flag(&mut self, k: &str, v: bool) {
        self.p.insert(k.into(), Value::Boolean(v));
    }
    /// The parameters drawn so far.
    pub fn into_params(self) -> ParamMap {
        self.p
    }
}

impl SearchSpace {
    /// One candidate under `budget` over `base`: its params, then a readout ridge ~ logU[1e-7, 1e-1]
    /// (drawn after the params, the same for every kind).
    pub fn sample_with_ridge(&self, budget: usize, base: &ParamMap, r: &mut ChaCha8Rng) -> (ParamMap, f64) {
        let mut s = Sampler::new(r, base);
        (self.sample)(budget, &mut s);
        let ridge = sig3(s.log_u(1e-7, 1e-1));
        (s.into_params(), ridge)
    }
}
