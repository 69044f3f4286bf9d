//! The column (docs/models.md §6.1): N = grid_x·grid_y·grid_z neurons on the integer grid
//! (neuron i at x = i mod X, y = (i / X) mod Y, z = i / (X·Y)), round(frac_inh·N) of them
//! inhibitory (a uniformly random subset), and for every ordered pair a ≠ b a synapse with
//! probability
//!
//! ```text
//! P(a → b) = C(class) · exp(−(D(a, b)/λ)²),   D the Euclidean grid distance
//! ```
//!
//! Each synapse draws its amplitude A ~ Gamma(mean A_class, CV a_cv) (sign of the class) and
//! U, D, F ~ N(mean, stp_sd·mean) (a draw ≤ 0, or U > 1, replaced by U(0, 2·mean], U capped at
//! 1); it is NEST's `tsodyks_synapse` with w = A (pA), τ_psc = the presynaptic class's PSC decay,
//! τ_rec = 1000·D, τ_fac = 1000·F (ms), u0 = 0, x0 = 1 (the first spike releases U).
//! Analog input: channel c reaches each neuron with probability `input_prob`, as a current of
//! w × amplitude (w = input_w_exc or input_w_inh) after `input_delay_ms`. Poisson input
//! (`input = "poisson"`): the same subsets, drawn the same way, carry static synapses from the
//! channel's spike generator of w = 1000·`poisson_a_exc` or 1000·`poisson_a_inh` pA.
//!
//! Draw order from `seed::rng(seed, Weights)`: the inhibitory subset (partial Fisher–Yates), the
//! initial V_m of every neuron, then pairs (a, b) in row-major order (one uniform for the
//! connection test, then A, U, D, F of a made synapse), then channels × neurons (one uniform each).

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Gamma, StandardNormal};

use crate::snn::iaf_psc_alpha::{AlphaArrays, IafPscAlpha};
use crate::snn::iaf_psc_exp::{Consts, IafArrays, IafPscExp};
use crate::snn::model::Model;
use super::params::{LifInput, LifNeuron, LifParams};
use crate::error::{Error, Result};
use crate::seed::{self, Purpose};
use crate::snn::network::{CurrentConn, ExtConn, Network, NetworkBuilder};
use crate::snn::time::{delay_steps, ms_to_steps, H};
use crate::snn::tsodyks::{Tsodyks, TsodyksParams};

/// The liquid's network on the engine, for the column's neuron model.
#[derive(Debug, Clone)]
pub enum LifNetwork {
    /// `iaf_psc_exp` neurons.
    Exp(Network<IafPscExp>),
    /// `iaf_psc_alpha` neurons.
    Alpha(Network<IafPscAlpha>),
}

/// `on_network!(net, n => body)`: `body` with `n` bound to the network of either model (the one
/// place the liquid dispatches on its neuron model; `body` is generic code over
/// [`crate::snn::model::Model`]).
#[macro_export]
#[doc(hidden)]
macro_rules! on_lif_network {
    ($net:expr, $n:ident => $body:expr) => {
        match $net {
            $crate::reservoir::lif::build::LifNetwork::Exp($n) => $body,
            $crate::reservoir::lif::build::LifNetwork::Alpha($n) => $body,
        }
    };
}
pub use on_lif_network as on_network;

/// The membrane and synapse constants of the column's neurons.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Membrane {
    /// The neuron model.
    pub neuron: LifNeuron,
    /// τ_m (ms).
    pub tau_m: f64,
    /// C_m (pF).
    pub c_m: f64,
    /// τ_syn of excitatory synapses (ms).
    pub tau_ex: f64,
    /// τ_syn of inhibitory synapses (ms).
    pub tau_in: f64,
}

/// The built liquid (immutable): the column as drawn and its network on the engine.
#[derive(Debug, Clone)]
pub struct LifNet {
    /// Number of neurons.
    pub n: usize,
    /// Whether neuron i is inhibitory.
    pub inh: Vec<bool>,
    /// Grid position of neuron i.
    pub pos: Vec<[usize; 3]>,
    /// The neuron model and its constants (shared by all neurons).
    pub membrane: Membrane,
    /// Per-neuron threshold, reset, refractory steps, I_e.
    pub consts: Vec<Consts>,
    /// Initial V_m − E_L per neuron.
    pub v_init: Vec<f64>,
    /// Input connections (generator = channel): current connections (w × amplitude, pA), or
    /// with `spike_input` the static synapses of the spike generators (w pA per spike).
    pub currents: Vec<CurrentConn>,
    /// The input is Poisson spike trains (`input = "poisson"`), not currents.
    pub spike_input: bool,
    /// Input channels.
    pub n_in: usize,
    /// The network on the engine: the neurons, the tsodyks synapses (by presynaptic neuron, in
    /// the order given), and the input as step current generators or, with `spike_input`, one
    /// spike train per channel into its connections.
    pub net: LifNetwork,
}

/// The parts of a column ([`LifNet::assemble`]).
#[derive(Debug, Clone)]
pub struct Column {
    /// Whether neuron i is inhibitory.
    pub inh: Vec<bool>,
    /// Grid position of neuron i.
    pub pos: Vec<[usize; 3]>,
    /// The neuron model and its constants.
    pub membrane: Membrane,
    /// Per-neuron constants.
    pub consts: Vec<Consts>,
    /// Initial V_m − E_L per neuron.
    pub v_init: Vec<f64>,
    /// Synapses by presynaptic neuron: (pre, synapse in its initial state).
    pub syn: Vec<(u32, Tsodyks)>,
    /// Input connections.
    pub currents: Vec<CurrentConn>,
    /// Spike input.
    pub spike_input: bool,
    /// Input channels.
    pub n_in: usize,
}

impl LifNet {
    /// The liquid of `c` with its network (synapses and connections checked: indices inside the
    /// column and the channels, delays ≥ 1 step, synapse states valid).
    pub fn assemble(c: Column) -> Result<LifNet> {
        let m = c.membrane;
        let net = match m.neuron {
            LifNeuron::IafPscExp => {
                let model = IafPscExp::new(m.tau_m, m.c_m, m.tau_ex, m.tau_in, H)?;
                LifNetwork::Exp(wire(NetworkBuilder::of(model, IafArrays::new(&c.consts, &c.v_init)), &c)?)
            }
            LifNeuron::IafPscAlpha => {
                let model = IafPscAlpha::new(m.tau_m, m.c_m, m.tau_ex, m.tau_in, f64::NEG_INFINITY, H)?;
                LifNetwork::Alpha(wire(NetworkBuilder::of(model, AlphaArrays::new(&c.consts, &c.v_init)), &c)?)
            }
        };
        let n = c.inh.len();
        Ok(LifNet { n, inh: c.inh, pos: c.pos, membrane: m, consts: c.consts, v_init: c.v_init, currents: c.currents, spike_input: c.spike_input, n_in: c.n_in, net })
    }

    /// Outgoing synapse range of neuron j (CSR order of [`LifNet::synapses`]).
    #[inline(always)]
    pub fn out(&self, j: usize) -> std::ops::Range<usize> {
        on_network!(&self.net, n => n.tsodyks_range(j))
    }

    /// The synapses in their initial state, by presynaptic neuron.
    pub fn synapses(&self) -> &[Tsodyks] {
        on_network!(&self.net, n => n.tsodyks())
    }

    /// Smallest delay (steps): the slice length.
    pub fn min_delay(&self) -> u64 {
        on_network!(&self.net, n => n.min_delay())
    }

    /// The connections of input channel g's spike train (`spike_input`).
    pub fn train_conns(&self, g: usize) -> &[ExtConn] {
        on_network!(&self.net, n => n.train_conns(g))
    }
}

/// The synapses and input connections of `c` into the builder `b`.
fn wire<M: Model>(mut b: NetworkBuilder<M>, c: &Column) -> Result<Network<M>> {
    for &(pre, s) in &c.syn {
        b.add_tsodyks(pre, s)?;
    }
    if let Some(x) = c.currents.iter().find(|x| x.gen as usize >= c.n_in) {
        return Err(Error::param("lif input connection", format!("channel {} → neuron {}", x.gen, x.target), &format!("an input channel < {}", c.n_in)));
    }
    if c.spike_input {
        for g in 0..c.n_in as u32 {
            let conns: Vec<ExtConn> = c.currents.iter().filter(|x| x.gen == g).map(|x| ExtConn { target: x.target, delay: x.delay, w: x.w }).collect();
            b.add_train(&conns)?;
        }
    } else {
        for _ in 0..c.n_in {
            b.add_generator();
        }
        for &x in &c.currents {
            b.add_current(x)?;
        }
    }
    Ok(b.build())
}

/// The grid position of neuron i.
pub fn position(p: &LifParams, i: usize) -> [usize; 3] {
    [i % p.grid_x, (i / p.grid_x) % p.grid_y, i / (p.grid_x * p.grid_y)]
}

/// Squared Euclidean distance of two grid positions.
pub fn dist2(a: [usize; 3], b: [usize; 3]) -> f64 {
    a.iter().zip(&b).map(|(x, y)| (*x as f64 - *y as f64).powi(2)).sum()
}

/// P(a → b) for squared distance `d2`.
pub fn probability(c: f64, lambda: f64, d2: f64) -> f64 {
    c * (-(d2 / (lambda * lambda))).exp()
}

fn positive_normal(r: &mut ChaCha8Rng, mean: f64, sd_frac: f64, cap: f64) -> f64 {
    let z: f64 = StandardNormal.sample(r);
    let v = mean + sd_frac * mean * z;
    if v > 0.0 && v <= cap {
        v
    } else {
        let u: f64 = r.random();
        (2.0 * mean * (1.0 - u)).min(cap)
    }
}

fn amplitude(r: &mut ChaCha8Rng, mean: f64, cv: f64) -> Result<f64> {
    if cv == 0.0 || mean == 0.0 {
        return Ok(mean);
    }
    let shape = 1.0 / (cv * cv);
    let g = Gamma::new(shape, mean.abs() / shape).map_err(|e| Error::param("lif.a_cv", cv, &format!("a valid gamma shape ({e})")))?;
    Ok(mean.signum() * g.sample(r))
}

/// Build the liquid for `n_in` input channels with master `seed` (params already validated).
pub fn build(p: &LifParams, n_in: usize, seed: u64) -> Result<LifNet> {
    let n = p.neurons();
    let mut r = seed::rng(seed, Purpose::Weights);
    // inhibitory subset
    let mut idx: Vec<usize> = (0..n).collect();
    let n_inh = p.n_inh();
    for k in 0..n_inh {
        let j = r.random_range(k..n);
        idx.swap(k, j);
    }
    let mut inh = vec![false; n];
    for &i in &idx[..n_inh] {
        inh[i] = true;
    }
    let v_init: Vec<f64> = (0..n).map(|_| p.v_init_low + (p.v_init_high - p.v_init_low) * r.random::<f64>()).collect();
    let membrane = Membrane { neuron: p.neuron, tau_m: p.tau_m_ms, c_m: p.c_m_pf(), tau_ex: p.tau_syn_exc_ms, tau_in: p.tau_syn_inh_ms };
    let consts = inh
        .iter()
        .map(|&i| Consts {
            theta: p.theta_mv,
            reset: p.v_reset_mv,
            ref_steps: ms_to_steps(if i { p.t_ref_inh_ms } else { p.t_ref_exc_ms }) as u32,
            i_e: 1000.0 * p.i_b_na,
        })
        .collect();
    let pos: Vec<[usize; 3]> = (0..n).map(|i| position(p, i)).collect();
    let mut syn = Vec::new();
    for a in 0..n {
        for b in 0..n {
            if a == b {
                continue;
            }
            let (pi, qi) = (inh[a], inh[b]);
            let pr = probability(p.c(pi, qi), p.lambda, dist2(pos[a], pos[b]));
            if r.random::<f64>() >= pr {
                continue;
            }
            let w = amplitude(&mut r, p.a_pa(pi, qi), p.a_cv)?;
            let m = p.stp(pi, qi);
            let u = positive_normal(&mut r, m.u, p.stp_sd, 1.0);
            let d = positive_normal(&mut r, m.d, p.stp_sd, f64::INFINITY);
            let f = positive_normal(&mut r, m.f, p.stp_sd, f64::INFINITY);
            let tau_psc = if pi { p.tau_syn_inh_ms } else { p.tau_syn_exc_ms };
            let mut tau_rec = 1000.0 * d;
            if tau_rec == tau_psc {
                tau_rec = f64::from_bits(tau_rec.to_bits() + 1); // NEST requires τ_rec ≠ τ_psc
            }
            let tp = TsodyksParams { big_u: u, tau_psc, tau_fac: 1000.0 * f, tau_rec, u0: 0.0, x0: 1.0 };
            let delay = delay_steps(p.delay_ms(pi, qi)).max(1) as u32;
            syn.push((a as u32, tp.synapse(b as u32, delay, w)));
        }
    }
    let in_delay = delay_steps(p.input_delay_ms).max(1) as u32;
    let spike_input = p.input == LifInput::Poisson;
    let mut currents = Vec::new();
    for c in 0..n_in {
        for (i, &is_inh) in inh.iter().enumerate() {
            if r.random::<f64>() < p.input_prob {
                let w = match (spike_input, is_inh) {
                    (false, false) => p.input_w_exc,
                    (false, true) => p.input_w_inh,
                    (true, false) => 1000.0 * p.poisson_a_exc,
                    (true, true) => 1000.0 * p.poisson_a_inh,
                };
                currents.push(CurrentConn { gen: c as u32, target: i as u32, delay: in_delay, w });
            }
        }
    }
    LifNet::assemble(Column { inh, pos, membrane, consts, v_init, syn, currents, spike_input, n_in })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Connection frequency per class and distance against C·exp(−(D/λ)²): a χ² test over the
    /// (class, squared distance) cells of a large column (pooled over seeds).
    #[test]
    fn connection_statistics_follow_the_distance_law() {
        let p = LifParams { grid_x: 10, grid_y: 10, grid_z: 3, ..LifParams::default() };
        let mut cells: std::collections::BTreeMap<(bool, bool, u64), (f64, f64)> = Default::default();
        for seed in 0..3 {
            let net = build(&p, 0, seed).unwrap();
            let mut made = std::collections::HashSet::new();
            for a in 0..net.n {
                for s in &net.synapses()[net.out(a)] {
                    made.insert((a, s.target as usize));
                }
            }
            for a in 0..net.n {
                for b in 0..net.n {
                    if a == b {
                        continue;
                    }
                    let d2 = dist2(net.pos[a], net.pos[b]);
                    let e = cells.entry((net.inh[a], net.inh[b], d2 as u64)).or_default();
                    e.0 += probability(p.c(net.inh[a], net.inh[b]), p.lambda, d2);
                    e.1 += made.contains(&(a, b)) as u64 as f64;
                }
            }
        }
        // pool cells with < 5 expected connections into one per class (and their complement)
        let (mut chi2, mut dof) = (0.0, 0usize);
        let mut rest: std::collections::BTreeMap<(bool, bool), (f64, f64)> = Default::default();
        for (&(pi, qi, _), &(e, o)) in &cells {
            if e >= 5.0 {
                chi2 += (o - e).powi(2) / e;
                dof += 1;
            } else {
                let r = rest.entry((pi, qi)).or_default();
                r.0 += e;
                r.1 += o;
            }
        }
        for (e, o) in rest.values() {
            if *e >= 5.0 {
                chi2 += (o - e).powi(2) / e;
                dof += 1;
            }
        }
        // Wilson–Hilferty 99.9 % quantile of χ²(dof)
        let k = dof as f64;
        let q = k * (1.0 - 2.0 / (9.0 * k) + 3.09 * (2.0 / (9.0 * k)).sqrt()).powi(3);
        assert!(dof > 20, "{dof} cells");
        assert!(chi2 < q, "χ² = {chi2:.1} over {dof} cells (99.9 % quantile {q:.1})");
        // and a column with C = 0 everywhere has no synapse
        let none = LifParams { c_ee: 0.0, c_ei: 0.0, c_ie: 0.0, c_ii: 0.0, ..p };
        assert!(build(&none, 0, 1).unwrap().synapses().is_empty());
    }

    #[test]
    fn column_has_the_papers_composition_and_parameters() {
        let p = LifParams::default();
        let net = build(&p, 12, 5).unwrap();
        assert_eq!(net.n, 135);
        assert_eq!(net.inh.iter().filter(|&&i| i).count(), 27);
        assert!(net.v_init.iter().all(|v| (13.5..15.0).contains(v)));
        for a in 0..net.n {
            for s in &net.synapses()[net.out(a)] {
                let b = s.target as usize;
                assert_ne!(a, b);
                assert_eq!(s.w > 0.0, !net.inh[a], "sign follows the presynaptic class");
                assert!(s.big_u > 0.0 && s.big_u <= 1.0 && s.tau_rec > 0.0 && s.tau_fac > 0.0);
                let want = if !net.inh[a] && !net.inh[b] { 15 } else { 8 };
                assert_eq!(s.delay, want);
                assert_eq!(s.tau_psc, if net.inh[a] { 6.0 } else { 3.0 });
            }
        }
        // mean U of E → E synapses near 0.5 (Gaussian SD 0.25, mean shifted a little by the
        // replacement of non-positive draws)
        let ee: Vec<f64> = (0..net.n).filter(|&a| !net.inh[a]).flat_map(|a| net.synapses()[net.out(a)].iter().filter(|s| !net.inh[s.target as usize]).map(|s| s.big_u).collect::<Vec<_>>()).collect();
        let mean = ee.iter().sum::<f64>() / ee.len() as f64;
        assert!(ee.len() > 100 && (mean - 0.5).abs() < 0.05, "{} synapses, mean U {mean}", ee.len());
        assert_eq!(net.consts.iter().filter(|c| c.ref_steps == 20).count(), 27);
        assert!(net.currents.iter().all(|c| c.delay == 10 && (c.gen as usize) < 12));
    }
}
