//! The built network (immutable, `Send + Sync`): a population of one neuron model (its shared
//! constants and initial per-neuron arrays, [`super::model`]), flat CSR lists of outgoing static
//! and tsodyks synapses per presynaptic neuron, current connections from step current
//! generators, and external spike sources (Poisson trains, spike generators, replayed trains),
//! each with its list of connections. Dynamic state lives in [`super::engine`].
//!
//! Delays are integer steps ≥ 1 (rounded with [`super::time::delay_steps`]); `min_delay` is the
//! smallest delay of any connection, as NEST's kernel computes it, and sets the slice length.

use super::izhikevich::{IzhParams, Izhikevich, UInit};
use super::model::{Arrays, Model};
use super::static_synapse::Static;
use super::tsodyks::Tsodyks;
use crate::error::{Error, Result};

/// A current connection from a step current generator to a neuron.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurrentConn {
    /// Generator index.
    pub gen: u32,
    /// Target neuron.
    pub target: u32,
    /// Delay in steps.
    pub delay: u32,
    /// Weight (current = w × amplitude).
    pub w: f64,
}

/// An external spike connection: from a train of a [`super::poisson::Trains`] source to a neuron.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtConn {
    /// Target neuron.
    pub target: u32,
    /// Delay in steps.
    pub delay: u32,
    /// Weight (mV jump × multiplicity).
    pub w: f64,
}

/// The built network of neuron model `M`.
#[derive(Debug, Clone)]
pub struct Network<M: Model = Izhikevich> {
    pub(crate) n: usize,
    pub(crate) model: M,
    /// The initial per-neuron arrays (n neurons, no padding).
    pub(crate) init: M::Arrays,
    pub(crate) static_off: Vec<u32>,
    pub(crate) statics: Vec<Static>,
    pub(crate) tso_off: Vec<u32>,
    pub(crate) tsodyks: Vec<Tsodyks>,
    /// For each CSR tsodyks entry, its insertion index.
    pub(crate) tso_order: Vec<u32>,
    pub(crate) n_gens: usize,
    pub(crate) currents: Vec<CurrentConn>,
    /// CSR offsets of each external train's connections (trains + 1).
    pub(crate) ext_off: Vec<u32>,
    pub(crate) ext: Vec<ExtConn>,
    pub(crate) min_delay: u64,
    pub(crate) max_delay: u64,
}

impl Network<Izhikevich> {
    /// Neuron parameters.
    pub fn izh(&self) -> &IzhParams {
        &self.model.p
    }
}

impl<M: Model> Network<M> {
    /// Number of neurons.
    pub fn neurons(&self) -> usize {
        self.n
    }
    /// The neuron model (shared constants).
    pub fn model(&self) -> &M {
        &self.model
    }
    /// The initial per-neuron arrays.
    pub fn initial(&self) -> &M::Arrays {
        &self.init
    }
    /// Neurons padded to the model's lanes.
    pub fn padded_len(&self) -> usize {
        self.n.next_multiple_of(M::LANES.max(1))
    }
    /// Static synapses (all).
    pub fn statics(&self) -> &[Static] {
        &self.statics
    }
    /// Tsodyks synapses in their initial state (CSR order).
    pub fn tsodyks(&self) -> &[Tsodyks] {
        &self.tsodyks
    }
    /// Current connections.
    pub fn currents(&self) -> &[CurrentConn] {
        &self.currents
    }
    /// External spike connections (all trains', train after train).
    pub fn external(&self) -> &[ExtConn] {
        &self.ext
    }
    /// Number of external trains.
    pub fn trains(&self) -> usize {
        self.ext_off.len() - 1
    }
    /// The connections of external train k.
    #[inline(always)]
    pub fn train_conns(&self, k: usize) -> &[ExtConn] {
        &self.ext[self.ext_off[k] as usize..self.ext_off[k + 1] as usize]
    }
    /// Number of step current generators.
    pub fn generators(&self) -> usize {
        self.n_gens
    }
    /// Smallest delay (steps): the slice length.
    pub fn min_delay(&self) -> u64 {
        self.min_delay
    }
    /// Largest delay (steps).
    pub fn max_delay(&self) -> u64 {
        self.max_delay
    }
    /// Outgoing static synapses of neuron j.
    #[inline(always)]
    pub fn static_out(&self, j: usize) -> &[Static] {
        &self.statics[self.static_off[j] as usize..self.static_off[j + 1] as usize]
    }
    /// Range of neuron j's outgoing tsodyks synapses in CSR order.
    #[inline(always)]
    pub fn tsodyks_range(&self, j: usize) -> std::ops::Range<usize> {
        self.tso_off[j] as usize..self.tso_off[j + 1] as usize
    }
    /// Reorder tsodyks states given in CSR order (e.g. a run's final states) back into the order
    /// in which the synapses were added to the builder.
    pub fn tsodyks_in_insertion_order(&self, csr: &[Tsodyks]) -> Vec<Tsodyks> {
        let mut out = csr.to_vec();
        for (c, &ins) in self.tso_order.iter().enumerate() {
            out[ins as usize] = csr[c];
        }
        out
    }
    /// Fixed parameters: 2 per static / current / external connection (weight, delay), 8 per
    /// tsodyks synapse (weight, delay, U, τ_psc, τ_fac, τ_rec, u0, x0).
    pub fn fixed_params(&self) -> usize {
        2 * (self.statics.len() + self.currents.len() + self.ext.len()) + 8 * self.tsodyks.len()
    }
}

/// Collects neurons and connections, then builds the CSR [`Network`].
#[derive(Debug, Clone)]
pub struct NetworkBuilder<M: Model = Izhikevich> {
    n: usize,
    model: M,
    init: M::Arrays,
    statics: Vec<(u32, Static)>,
    tso: Vec<(u32, Tsodyks)>,
    n_gens: usize,
    currents: Vec<CurrentConn>,
    ext_off: Vec<u32>,
    ext: Vec<ExtConn>,
}

impl NetworkBuilder<Izhikevich> {
    /// `n` izhikevich neurons with parameters `izh` and initial-U convention `u_init`.
    pub fn new(n: usize, izh: IzhParams, u_init: UInit) -> Self {
        let model = Izhikevich { p: izh, u_init };
        NetworkBuilder::of(model, model.arrays(n))
    }
}

impl<M: Model> NetworkBuilder<M> {
    /// The neurons of `init` (their number, initial state and per-neuron parameters) of `model`.
    pub fn of(model: M, init: M::Arrays) -> Self {
        NetworkBuilder { n: init.len(), model, init, statics: vec![], tso: vec![], n_gens: 0, currents: vec![], ext_off: vec![0], ext: vec![] }
    }

    fn check(&self, what: &str, pre: Option<u32>, post: u32, delay: u32) -> Result<()> {
        if post as usize >= self.n || pre.is_some_and(|p| p as usize >= self.n) {
            return Err(Error::param(what, format!("{pre:?} → {post}"), &format!("neuron indices < {}", self.n)));
        }
        if delay == 0 {
            return Err(Error::param(&format!("{what} delay"), delay, "at least 1 step (0.1 ms)"));
        }
        Ok(())
    }

    /// A static synapse pre → s.target.
    pub fn add_static(&mut self, pre: u32, s: Static) -> Result<()> {
        self.check("static synapse", Some(pre), s.target, s.delay)?;
        self.statics.push((pre, s));
        Ok(())
    }

    /// A tsodyks synapse pre → s.target.
    pub fn add_tsodyks(&mut self, pre: u32, s: Tsodyks) -> Result<()> {
        self.check("tsodyks synapse", Some(pre), s.target, s.delay)?;
        if s.x + s.y > 1.0 || s.x < 0.0 || s.y < 0.0 || !(0.0..=1.0).contains(&s.u) {
            return Err(Error::param("tsodyks state", format!("u {} x {} y {}", s.u, s.x, s.y), "0 ≤ u ≤ 1, x, y ≥ 0, x + y ≤ 1"));
        }
        self.tso.push((pre, s));
        Ok(())
    }

    /// Add a step current generator; returns its index.
    pub fn add_generator(&mut self) -> u32 {
        self.n_gens += 1;
        self.n_gens as u32 - 1
    }

    /// A current connection from generator `c.gen`.
    pub fn add_current(&mut self, c: CurrentConn) -> Result<()> {
        self.check("current connection", None, c.target, c.delay)?;
        if c.gen as usize >= self.n_gens {
            return Err(Error::param("current connection generator", c.gen, "an added generator"));
        }
        self.currents.push(c);
        Ok(())
    }

    /// An external train with one connection (a `poisson_generator`'s independent train per
    /// target); returns its train index k.
    pub fn add_external(&mut self, e: ExtConn) -> Result<usize> {
        self.add_train(&[e])
    }

    /// An external train into the connections `conns` (a `spike_generator` and its synapses, in
    /// their order); returns its train index k.
    pub fn add_train(&mut self, conns: &[ExtConn]) -> Result<usize> {
        for e in conns {
            self.check("external connection", None, e.target, e.delay)?;
        }
        self.ext.extend_from_slice(conns);
        self.ext_off.push(self.ext.len() as u32);
        Ok(self.ext_off.len() - 2)
    }

    /// Build the CSR network. Within one presynaptic neuron, synapses keep their insertion order.
    pub fn build(self) -> Network<M> {
        let n = self.n;
        let delays = self
            .statics
            .iter()
            .map(|s| s.1.delay)
            .chain(self.tso.iter().map(|s| s.1.delay))
            .chain(self.currents.iter().map(|c| c.delay))
            .chain(self.ext.iter().map(|e| e.delay));
        let (mut min_delay, mut max_delay) = (u64::MAX, 1u64);
        for d in delays {
            min_delay = min_delay.min(d as u64);
            max_delay = max_delay.max(d as u64);
        }
        if min_delay == u64::MAX {
            min_delay = 1;
        }
        let (static_off, statics, _) = csr(n, self.statics);
        let (tso_off, tsodyks, tso_order) = csr(n, self.tso);
        Network {
            n,
            model: self.model,
            init: self.init,
            static_off,
            statics,
            tso_off,
            tsodyks,
            tso_order,
            n_gens: self.n_gens,
            currents: self.currents,
            ext_off: self.ext_off,
            ext: self.ext,
            min_delay,
            max_delay,
        }
    }
}

/// Stable counting sort by presynaptic neuron: offsets, entries, insertion index per entry.
fn csr<T: Copy>(n: usize, items: Vec<(u32, T)>) -> (Vec<u32>, Vec<T>, Vec<u32>) {
    let mut off = vec![0u32; n + 1];
    for (p, _) in &items {
        off[*p as usize + 1] += 1;
    }
    for j in 0..n {
        off[j + 1] += off[j];
    }
    let mut fill = off.clone();
    let mut order = vec![0u32; items.len()];
    let mut slots: Vec<Option<T>> = vec![None; items.len()];
    for (ins, (p, t)) in items.into_iter().enumerate() {
        let at = fill[p as usize] as usize;
        fill[p as usize] += 1;
        slots[at] = Some(t);
        order[at] = ins as u32;
    }
    (off, slots.into_iter().map(|t| t.expect("every CSR slot filled")).collect(), order)
}
