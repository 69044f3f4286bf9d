//! Connection rules (docs/nest-semantics.md §1.8) as small named objects. NEST's defaults hold: sources
//! and targets are drawn **with replacement**, autapses and multapses are allowed. Each rule
//! returns (source, target) pairs as indices into the source and target populations, in NEST's
//! iteration order (per target for in-degree, per source for out-degree).

use rand::{Rng, RngExt};

use crate::error::{Error, Result};

/// A connection rule between a source population of `n_src` and a target population of `n_tgt`.
pub trait Rule {
    /// The rule's name, for errors.
    fn name(&self) -> &'static str;
    /// The (source, target) pairs.
    fn connect<R: Rng + ?Sized>(&self, n_src: usize, n_tgt: usize, rng: &mut R) -> Result<Vec<(u32, u32)>>;
}

fn nonempty(rule: &str, n_src: usize, n_tgt: usize, k: usize) -> Result<()> {
    if k > 0 && (n_src == 0 || n_tgt == 0) {
        return Err(Error::param(rule, k, "non-empty source and target populations"));
    }
    Ok(())
}

/// `fixed_indegree`: for every target, K sources drawn uniformly with replacement.
#[derive(Debug, Clone, Copy)]
pub struct FixedIndegree {
    /// K.
    pub k: usize,
}

impl Rule for FixedIndegree {
    fn name(&self) -> &'static str {
        "fixed_indegree"
    }
    fn connect<R: Rng + ?Sized>(&self, n_src: usize, n_tgt: usize, rng: &mut R) -> Result<Vec<(u32, u32)>> {
        nonempty(self.name(), n_src, n_tgt, self.k)?;
        let mut out = Vec::with_capacity(self.k * n_tgt);
        for t in 0..n_tgt {
            for _ in 0..self.k {
                out.push((rng.random_range(0..n_src) as u32, t as u32));
            }
        }
        Ok(out)
    }
}

/// `fixed_outdegree`: for every source, K targets drawn uniformly with replacement.
#[derive(Debug, Clone, Copy)]
pub struct FixedOutdegree {
    /// K.
    pub k: usize,
}

impl Rule for FixedOutdegree {
    fn name(&self) -> &'static str {
        "fixed_outdegree"
    }
    fn connect<R: Rng + ?Sized>(&self, n_src: usize, n_tgt: usize, rng: &mut R) -> Result<Vec<(u32, u32)>> {
        nonempty(self.name(), n_src, n_tgt, self.k)?;
        let mut out = Vec::with_capacity(self.k * n_src);
        for s in 0..n_src {
            for _ in 0..self.k {
                out.push((s as u32, rng.random_range(0..n_tgt) as u32));
            }
        }
        Ok(out)
    }
}

/// `one_to_one`: source i → target i (equal sizes).
#[derive(Debug, Clone, Copy)]
pub struct OneToOne;

impl Rule for OneToOne {
    fn name(&self) -> &'static str {
        "one_to_one"
    }
    fn connect<R: Rng + ?Sized>(&self, n_src: usize, n_tgt: usize, _rng: &mut R) -> Result<Vec<(u32, u32)>> {
        if n_src != n_tgt {
            return Err(Error::param("one_to_one", format!("{n_src} → {n_tgt}"), "equal population sizes"));
        }
        Ok((0..n_src as u32).map(|i| (i, i)).collect())
    }
}

/// `all_to_all`: every source → every target (autapses included).
#[derive(Debug, Clone, Copy)]
pub struct AllToAll;

impl Rule for AllToAll {
    fn name(&self) -> &'static str {
        "all_to_all"
    }
    fn connect<R: Rng + ?Sized>(&self, n_src: usize, n_tgt: usize, _rng: &mut R) -> Result<Vec<(u32, u32)>> {
        let mut out = Vec::with_capacity(n_src * n_tgt);
        for t in 0..n_tgt as u32 {
            for s in 0..n_src as u32 {
                out.push((s, t));
            }
        }
        Ok(out)
    }
}
