//! Building the paper's LSM network (docs/models.md §2.1).
//!
//! Neuron order (the reference's): encoders 0…11, then E 0…n_exc−1, then I 0…n_inh−1; generator
//! c drives encoder c; external train k is the noise of liquid neuron k.
//!
//! | connection | rule | synapse | weight | delay |
//! |---|---|---|---|---|
//! | gen_c → enc_c | one-to-one | static (current) | 1 | gen_delay (1 ms) |
//! | enc → E (or E+I) | fixed out-degree N | static | U[w_low, w_high) | redraw N(5, 10) in [3, 200] |
//! | E→E, E→I, I→E, I→I | fixed in-degree 2, 2, 1, 1 | tsodyks (class table) | sign-preserving redraw N(J, 0.7·\|J\|) | redraw N(10, 20) in [3, 200] |
//! | noise → each liquid neuron | one-to-one | static | N(1, 0.7), unclipped | redraw N(10, 20) in [3, 200] |
//!
//! Draw order from the `Weights` stream: per projection in the order of this table, the
//! connectivity first, then for each connection its weight and its delay.

use rand_chacha::ChaCha8Rng;

use super::params::{LiquidWeights, LsmParams, StpInit};
use crate::error::Result;
use crate::seed::{self, Purpose};
use crate::snn::connect::{FixedIndegree, FixedOutdegree, Rule};
use crate::snn::draw::Dist;
use crate::snn::network::{CurrentConn, ExtConn, Network, NetworkBuilder};
use crate::snn::static_synapse::Static;
use crate::snn::time::delay_steps;
use crate::snn::tsodyks::TsodyksParams;

/// The four tsodyks classes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// E → E.
    Ee,
    /// E → I.
    Ei,
    /// I → E.
    Ie,
    /// I → I.
    Ii,
}

/// IGITUGraz/LSM class table (docs/models.md §2.4): J (×w_scale 10 already applied), U, τ_rec, τ_fac, τ_psc,
/// u0, x0 (the steady state "at 10 Hz" with the Hz·ms slip, as NEST's reference run used).
pub fn class_table(c: Class) -> (f64, TsodyksParams) {
    let (j, big_u, tau_rec, tau_fac, u0, x0) = match c {
        Class::Ee => (50.0, 0.59, 813.0, 1.0, 0.9379719788474763, 0.00013112616162984207),
        Class::Ei => (250.0, 0.049, 399.0, 1790.0, 0.9989169496247728, 0.0002508667954917664),
        Class::Ie => (-200.0, 0.016, 45.0, 376.0, 0.9839089482879699, 0.002255975351070026),
        Class::Ii => (-200.0, 0.25, 706.0, 21.0, 0.9859485038687982, 0.0001436512577901722),
    };
    (j, TsodyksParams { big_u, tau_psc: 2.0, tau_fac, tau_rec, u0, x0 })
}

/// Sign-preserving redraw of N(J, rel·|J|): clipped at 0 on the side that keeps the sign.
pub fn liquid_weight_dist(j: f64, rel: f64) -> Dist {
    let std = rel * j.abs();
    if j >= 0.0 {
        Dist::Redraw { mean: j, std, min: 0.0, max: f64::INFINITY }
    } else {
        Dist::Redraw { mean: j, std, min: f64::NEG_INFINITY, max: 0.0 }
    }
}

/// Delay drawn in ms, rounded to steps (≥ 1 since the bounds are ≥ 0.1 ms).
fn draw_delay(d: &Dist, rng: &mut ChaCha8Rng, name: &str) -> Result<u32> {
    Ok(delay_steps(d.sample(rng, name)?).max(1) as u32)
}

/// Build the network for `p` (validated) and master `seed`.
pub fn build_network(p: &LsmParams, n_in: usize, seed: u64) -> Result<Network> {
    let mut rng = seed::rng(seed, Purpose::Weights);
    let (n_exc, n_inh) = (p.n_exc, p.n_inh);
    let e0 = n_in as u32;
    let i0 = (n_in + n_exc) as u32;
    let mut b = NetworkBuilder::new(n_in + n_exc + n_inh, p.izh(), p.u_init);

    // generators → encoders (currents)
    let gd = delay_steps(p.gen_delay_ms).max(1) as u32;
    for c in 0..n_in as u32 {
        let g = b.add_generator();
        b.add_current(CurrentConn { gen: g, target: c, delay: gd, w: 1.0 })?;
    }
    // encoders → E (or E + I)
    let in_w = Dist::Uniform { min: p.input_w_low, max: p.input_w_high };
    let in_d = p.input_delay()?;
    for (s, t) in (FixedOutdegree { k: p.outdegree() }).connect(n_in, p.n_targets(), &mut rng)? {
        let w = in_w.sample(&mut rng, "input_w")?;
        let delay = draw_delay(&in_d, &mut rng, "input_delay")?;
        b.add_static(s, Static { target: e0 + t, delay, w })?;
    }
    // liquid (tsodyks)
    let liq_d = p.liquid_delay()?;
    let classes = [
        (Class::Ee, e0, n_exc, e0, n_exc, p.indegree_ee, p.w_scale_ee),
        (Class::Ei, e0, n_exc, i0, n_inh, p.indegree_ei, p.w_scale_ei),
        (Class::Ie, i0, n_inh, e0, n_exc, p.indegree_ie, p.w_scale_ie),
        (Class::Ii, i0, n_inh, i0, n_inh, p.indegree_ii, p.w_scale_ii),
    ];
    for (class, s0, ns, t0, nt, k, scale) in classes {
        if ns == 0 || nt == 0 || k == 0 {
            continue;
        }
        let (j_ref, mut stp) = class_table(class);
        let from_e = matches!(class, Class::Ee | Class::Ei);
        let j = match p.liquid_weights {
            LiquidWeights::Igitugraz => j_ref,
            LiquidWeights::SignedFifty => if from_e { 50.0 } else { -50.0 },
            LiquidWeights::AllFifty => 50.0,
        } * scale;
        if p.stp_init == StpInit::Fresh {
            stp.u0 = 0.0;
            stp.x0 = 1.0;
        }
        let wd = liquid_weight_dist(j, p.w_rel_std);
        for (s, t) in (FixedIndegree { k }).connect(ns, nt, &mut rng)? {
            let w = wd.sample(&mut rng, "liquid weight")?;
            let delay = draw_delay(&liq_d, &mut rng, "liquid_delay")?;
            b.add_tsodyks(s0 + s, stp.synapse(t0 + t, delay, w))?;
        }
    }
    // noise (one train per liquid neuron)
    let nw = Dist::Normal { mean: p.noise_w_mean, std: p.noise_w_std };
    let nd = p.noise_delay()?;
    for t in 0..(n_exc + n_inh) as u32 {
        let w = nw.sample(&mut rng, "noise_w")?;
        let delay = draw_delay(&nd, &mut rng, "noise_delay")?;
        b.add_external(ExtConn { target: e0 + t, delay, w })?;
    }
    Ok(b.build())
}
