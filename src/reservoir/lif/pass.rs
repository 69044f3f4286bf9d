//! The neuron pass of one step over the whole liquid, structure of arrays: the
//! [`super::neuron`] step of every neuron, written without branches so that the loop vectoriser
//! turns it into packed code of the width of the [`crate::simd::Simd`] level it is compiled for.
//!
//! Per neuron, with `free = (r = 0)` (docs/nest-semantics.md §3.1):
//!
//! ```text
//! y' = y·P22 + I_ex·P21ex + I_in·P21in + (I_e + I_0)·P20      (computed always, kept if free)
//! y  ← free ? y' : y;            r ← free ? r : r − 1
//! I_ex ← I_ex·P11ex + S_ex;      I_in ← I_in·P11in + S_in;     S_ex, S_in ← 0
//! spike = y ≥ θ − E_L;           r ← spike ? t_ref/h : r;      y ← spike ? V_reset − E_L : y
//! ```
//!
//! Each lane performs exactly the IEEE operations of [`super::neuron::step_fields`] in the same
//! order (Rust neither contracts to FMA nor reassociates; the value computed while refractory is
//! discarded by a select, never used), so every level gives the same bits as the one-neuron step
//! (`tests` below, and the NEST replay). The refractory count is held as an f64 (an exact small
//! integer), so that every array has 8-byte lanes.

use super::neuron::{Consts, Propagators};

/// The per-neuron constants, one array each.
#[derive(Debug, Clone, Default)]
pub struct ConstArrays {
    theta: Vec<f64>,
    reset: Vec<f64>,
    ref_steps: Vec<f64>,
    i_e: Vec<f64>,
}

impl ConstArrays {
    /// The arrays of `consts`.
    pub fn new(consts: &[Consts]) -> Self {
        ConstArrays {
            theta: consts.iter().map(|c| c.theta).collect(),
            reset: consts.iter().map(|c| c.reset).collect(),
            ref_steps: consts.iter().map(|c| c.ref_steps as f64).collect(),
            i_e: consts.iter().map(|c| c.i_e).collect(),
        }
    }
}

/// The state arrays of one liquid (all of the same length n).
#[derive(Debug, Clone)]
pub struct StateArrays {
    /// V_m − E_L (mV).
    pub y: Vec<f64>,
    /// Excitatory synaptic current (pA).
    pub i_ex: Vec<f64>,
    /// Inhibitory synaptic current (pA).
    pub i_in: Vec<f64>,
    /// Refractory steps left (an exact integer).
    pub r: Vec<f64>,
    /// 1 where the neuron fired in this step.
    pub fired: Vec<u8>,
}

impl StateArrays {
    /// Initial potentials `v_init`, no current, not refractory.
    pub fn new(v_init: &[f64]) -> Self {
        let n = v_init.len();
        StateArrays { y: v_init.to_vec(), i_ex: vec![0.0; n], i_in: vec![0.0; n], r: vec![0.0; n], fired: vec![0; n] }
    }
}

crate::simd::multiversion! {
    /// One step of every neuron: `i0` the currents stored in the previous step, `s_ex`, `s_in` the
    /// spike slots of this step (cleared). Returns whether any neuron fired (flags in `st.fired`).
    pub fn step_all(p: &Propagators, c: &ConstArrays, st: &mut StateArrays, i0: &[f64], s_ex: &mut [f64], s_in: &mut [f64]) -> bool {
        scalar => body::<true>(p, c, st, i0, s_ex, s_in),
        vector => body::<false>(p, c, st, i0, s_ex, s_in),
    }
}

#[inline(always)]
fn body<const SCALAR: bool>(p: &Propagators, c: &ConstArrays, st: &mut StateArrays, i0: &[f64], s_ex: &mut [f64], s_in: &mut [f64]) -> bool {
    let n = st.y.len();
    let (y, i_ex, i_in, r, fired) = (&mut st.y[..n], &mut st.i_ex[..n], &mut st.i_in[..n], &mut st.r[..n], &mut st.fired[..n]);
    let (theta, reset, ref_steps, i_e) = (&c.theta[..n], &c.reset[..n], &c.ref_steps[..n], &c.i_e[..n]);
    let (i0, s_ex, s_in) = (&i0[..n], &mut s_ex[..n], &mut s_in[..n]);
    let mut any = 0u8;
    for k in 0..n {
        let f = if SCALAR {
            lane_outlined(p, theta[k], reset[k], ref_steps[k], i_e[k], &mut y[k], &mut i_ex[k], &mut i_in[k], &mut r[k], i0[k], s_ex[k], s_in[k])
        } else {
            lane(p, theta[k], reset[k], ref_steps[k], i_e[k], &mut y[k], &mut i_ex[k], &mut i_in[k], &mut r[k], i0[k], s_ex[k], s_in[k])
        };
        s_ex[k] = 0.0;
        s_in[k] = 0.0;
        fired[k] = f;
        any |= f;
    }
    any != 0
}

/// The module's formula on one neuron; 1 on a spike.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn lane(p: &Propagators, theta: f64, reset: f64, ref_steps: f64, i_e: f64, y: &mut f64, i_ex: &mut f64, i_in: &mut f64, r: &mut f64, i0: f64, s_ex: f64, s_in: f64) -> u8 {
    let free = *r == 0.0;
    let integrated = *y * p.p22 + *i_ex * p.p21ex + *i_in * p.p21in + (i_e + i0) * p.p20;
    let yv = if free { integrated } else { *y };
    let rv = if free { *r } else { *r - 1.0 };
    *i_ex = *i_ex * p.p11ex + s_ex;
    *i_in = *i_in * p.p11in + s_in;
    let spike = yv >= theta;
    *r = if spike { ref_steps } else { rv };
    *y = if spike { reset } else { yv };
    spike as u8
}

/// [`lane`] behind a call the optimiser keeps (the `scalar` level: no packed arithmetic).
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn lane_outlined(p: &Propagators, theta: f64, reset: f64, ref_steps: f64, i_e: f64, y: &mut f64, i_ex: &mut f64, i_in: &mut f64, r: &mut f64, i0: f64, s_ex: f64, s_in: f64) -> u8 {
    lane(p, theta, reset, ref_steps, i_e, y, i_ex, i_in, r, i0, s_ex, s_in)
}

#[cfg(test)]
mod tests {
    use crate::simd::Simd;
    use super::super::neuron::{step_fields, Consts, Propagators};
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// Every level's pass equals the one-neuron step bit for bit, on states that cover free,
    /// refractory, firing and sub-threshold neurons and both refractory periods.
    #[test]
    fn every_level_equals_the_one_neuron_step() {
        let p = Propagators::new(30.0, 30000.0, 3.0, 6.0, 0.1).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let n = 37; // not a multiple of any vector width
        let consts: Vec<Consts> = (0..n)
            .map(|k| Consts { theta: 15.0, reset: 13.5, ref_steps: if k % 5 == 0 { 20 } else { 30 }, i_e: rng.random_range(13_000.0..16_000.0) })
            .collect();
        let v0: Vec<f64> = (0..n).map(|_| rng.random_range(13.5..15.0)).collect();
        let ca = ConstArrays::new(&consts);
        for simd in Simd::available() {
            let mut st = StateArrays::new(&v0);
            let mut reference: Vec<(f64, f64, f64, u32)> = v0.iter().map(|&y| (y, 0.0, 0.0, 0)).collect();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
            let mut spikes = 0;
            for _ in 0..3000 {
                let i0: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..3000.0)).collect();
                let sx: Vec<f64> = (0..n).map(|_| if rng.random_bool(0.05) { rng.random_range(0.0..40_000.0) } else { 0.0 }).collect();
                let si: Vec<f64> = (0..n).map(|_| if rng.random_bool(0.03) { -rng.random_range(0.0..40_000.0) } else { 0.0 }).collect();
                let (mut a, mut b) = (sx.clone(), si.clone());
                let any = step_all(simd, &p, &ca, &mut st, &i0, &mut a, &mut b);
                assert!(a.iter().chain(&b).all(|&s| s == 0.0), "slots cleared");
                let mut want_any = false;
                for k in 0..n {
                    let (y, ie, ii, r) = &mut reference[k];
                    let f = step_fields(&p, &consts[k], y, ie, ii, r, i0[k], sx[k], si[k]);
                    want_any |= f;
                    spikes += f as u32;
                    assert_eq!(st.fired[k] == 1, f, "{}: neuron {k} spike", simd.name());
                    assert_eq!((st.y[k].to_bits(), st.i_ex[k].to_bits(), st.i_in[k].to_bits(), st.r[k]), (y.to_bits(), ie.to_bits(), ii.to_bits(), *r as f64), "{}: neuron {k}", simd.name());
                }
                assert_eq!(any, want_any);
            }
            assert!(spikes > 100, "the test drives neurons through threshold and refractoriness ({spikes} spikes)");
        }
    }
}
