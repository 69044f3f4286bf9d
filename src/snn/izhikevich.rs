//! The `izhikevich` neuron as NEST 3.10 integrates it (docs/nest-semantics.md §1.2), with
//! `consistent_integration = true` (forward Euler):
//!
//! ```text
//! S     = Σ spike weights in slot m                       (mV jumps; weight × multiplicity)
//! V'    = V + ( h·(((((0.04·V)·V + 5·V) + 140) − U) + I) + I_e)  +  S )   # NEST's `v += … + S`
//! U'    = U + (h·a)·(b·V − U)                               # V, U the old values
//! V'    = max(V', V_min)                                     # no-op with V_min = −DBL_MAX
//! if V' ≥ V_th:  V' = c;  U' = U' + d;  spike with stamp m+1
//! I     = current slot m                                     # enters step m+1 (one-step lag)
//! ```
//!
//! The bracketing is NEST's (C++ left-to-right evaluation); Rust evaluates the same expression
//! tree with the same IEEE operations (no FMA contraction, no reassociation), which is what makes
//! the results bit-identical. The spike weight is a jump in mV (no synaptic current); there is
//! no refractoriness and, by default, no floor: very negative V (< ≈ −385 mV) overshoots past
//! V_th in one Euler step and fires, as in NEST (§1.2 "gotcha").

use crate::error::{Error, Result};

/// Initial U_m convention (§1.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UInit {
    /// NEST ≥ 3.0: U_m = −13 (hard-coded 0.2·(−65), independent of b).
    #[default]
    Nest3,
    /// NEST ≤ 2.20: U_m = 0.
    Nest2,
}

impl UInit {
    /// The initial U_m in mV.
    pub fn value(self) -> f64 {
        match self {
            UInit::Nest3 => 0.2 * -65.0,
            UInit::Nest2 => 0.0,
        }
    }
}

/// Neuron parameters. Defaults are the paper's (NEST's except d = 2).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IzhParams {
    /// Recovery time scale a (1/ms). Default 0.02; range (0, 1].
    pub a: f64,
    /// Recovery sensitivity b. Default 0.2; range [−10, 10].
    pub b: f64,
    /// Reset potential c (mV). Default −65; range [−200, 30).
    pub c: f64,
    /// Reset increment of U, d (mV). Default 2 (the paper; NEST's default is 8); range [−100, 100].
    pub d: f64,
    /// Spike threshold V_th (mV). Default 30.
    pub v_th: f64,
    /// Constant input current I_e (pA). Default 0.
    pub i_e: f64,
    /// Lower bound of V_m (mV). Default −DBL_MAX (no floor).
    pub v_min: f64,
    /// Initial V_m (mV). Default −65.
    pub v_init: f64,
}

impl Default for IzhParams {
    fn default() -> Self {
        IzhParams { a: 0.02, b: 0.2, c: -65.0, d: 2.0, v_th: 30.0, i_e: 0.0, v_min: f64::MIN, v_init: -65.0 }
    }
}

impl IzhParams {
    /// Range checks; errors name the field.
    pub fn validate(&self) -> Result<()> {
        use crate::validate;
        validate::in_range("izhikevich.a", self.a, 1e-9, 1.0)?;
        validate::in_range("izhikevich.b", self.b, -10.0, 10.0)?;
        validate::in_range("izhikevich.c", self.c, -200.0, 29.999)?;
        validate::in_range("izhikevich.d", self.d, -100.0, 100.0)?;
        validate::in_range("izhikevich.v_th", self.v_th, -100.0, 100.0)?;
        validate::in_range("izhikevich.i_e", self.i_e, -1e4, 1e4)?;
        validate::in_range("izhikevich.v_init", self.v_init, -200.0, 29.999)?;
        if self.v_min.is_nan() || self.v_min >= self.v_th {
            return Err(Error::param("izhikevich.v_min", self.v_min, "a number < v_th (default −DBL_MAX)"));
        }
        Ok(())
    }
}

/// One Euler step of one neuron: the one formula of this module, used by every variant of the
/// neuron pass ([`step_all`], [`step_all_scalar`]). `s`: spike input of this step (mV); `i`:
/// current stored in the previous step. Returns true on a spike (V and U already reset).
///
/// Written with selects instead of branches (the same operations as the branching form, the
/// same bits), so that the neuron loop can be vectorised.
#[inline(always)]
pub fn step(p: &IzhParams, h: f64, v: &mut f64, u: &mut f64, i: f64, s: f64) -> bool {
    let v_old = *v;
    let u_old = *u;
    let v_new = v_old + (h * (((((0.04 * v_old) * v_old + 5.0 * v_old) + 140.0) - u_old) + i + p.i_e) + s);
    let u_new = u_old + (h * p.a) * (p.b * v_old - u_old);
    let v_new = if v_new < p.v_min { p.v_min } else { v_new };
    let spike = v_new >= p.v_th;
    *v = if spike { p.c } else { v_new };
    *u = if spike { u_new + p.d } else { u_new };
    spike
}

/// [`step`] behind a call the loop vectoriser cannot look through (the scalar variant).
#[inline(never)]
fn step_outlined(p: &IzhParams, h: f64, v: &mut f64, u: &mut f64, i: f64, s: f64) -> bool {
    step(p, h, v, u, i, s)
}

/// Neurons per block of the vectorised pass: the simulator pads its neuron arrays to a multiple
/// of this (8 f64 = one AVX-512 register, two AVX2, four SSE2; [`super::lanes::BLOCK`]).
pub const LANES: usize = super::lanes::BLOCK;

/// One step of every neuron: `v`, `u` updated in place, `s` the spike slot of this step (read
/// only: the engine zeroes the entries it wrote), `i` the currents stored in the previous step; `fired[k]` = 1 if neuron k fired.
/// Returns whether any neuron fired. All slices have the same length (best a multiple of
/// [`LANES`], so that the vector loop has no remainder).
///
/// A branch-free loop over zipped slices (no bounds checks), which the loop vectoriser turns into
/// vector code of the width the caller is compiled for (see [`super::engine`]). Not
/// [`super::lanes::pass`]: with two state variables, its blocks are vectorised across blocks
/// (a gather per variable and lane, the pass 6× slower on AVX-512, docs/performance.md "Engine
/// changes, A/B"), while the few overlap checks of this loop cost little. Every lane keeps
/// [`step`]'s IEEE operations and their order (Rust never contracts to FMA nor reassociates),
/// so the results are bit-identical to [`step`] at any width.
#[inline(always)]
pub fn step_all(p: &IzhParams, h: f64, v: &mut [f64], u: &mut [f64], i: &[f64], s: &[f64], fired: &mut [u8]) -> bool {
    // A local copy: read through the reference, the reset values c and d (used only where a
    // neuron fires) were compiled to masked gathers; from a copy they are broadcast registers.
    let p = *p;
    let p = &p;
    let mut any = false;
    for ((((v, u), &i), &s), f) in v.iter_mut().zip(u.iter_mut()).zip(i).zip(s).zip(fired.iter_mut()) {
        let spike = step(p, h, v, u, i, s);
        *f = spike as u8;
        any |= spike;
    }
    any
}

/// [`step_all`] one neuron at a time (no packed arithmetic): the `scalar` level of
/// [`crate::simd`].
pub fn step_all_scalar(p: &IzhParams, h: f64, v: &mut [f64], u: &mut [f64], i: &[f64], s: &[f64], fired: &mut [u8]) -> bool {
    let mut any = false;
    for ((((v, u), &i), &s), f) in v.iter_mut().zip(u.iter_mut()).zip(i).zip(s).zip(fired.iter_mut()) {
        let spike = step_outlined(p, h, v, u, i, s);
        *f = spike as u8;
        any |= spike;
    }
    any
}

crate::simd::multiversion! {
    /// [`step_all`] (or [`step_all_scalar`]) compiled for the level `simd`: the neuron pass alone,
    /// without the engine's events (what `benches/neuron_step.rs` measures against the full step).
    pub fn step_all_on(p: &IzhParams, h: f64, v: &mut [f64], u: &mut [f64], i: &[f64], s: &[f64], fired: &mut [u8]) -> bool {
        scalar => step_all_scalar(p, h, v, u, i, s, fired),
        vector => step_all(p, h, v, u, i, s, fired),
    }
}

/// The `izhikevich` model on the engine ([`super::model`]): the parameters, uniform over the
/// population, and the initial-U convention. One receptor (a spike's weight is a jump in mV).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Izhikevich {
    /// Neuron parameters.
    pub p: IzhParams,
    /// Initial U_m convention.
    pub u_init: UInit,
}

/// V_m and U_m of every neuron (mV).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IzhArrays {
    /// V_m (mV).
    pub v: Vec<f64>,
    /// U_m (mV).
    pub u: Vec<f64>,
}

impl Izhikevich {
    /// `n` neurons in the initial state (V_m(0) = `v_init`, U_m(0) by `u_init`).
    pub fn arrays(&self, n: usize) -> IzhArrays {
        IzhArrays { v: vec![self.p.v_init; n], u: vec![self.u_init.value(); n] }
    }
}

impl super::model::Arrays for IzhArrays {
    fn len(&self) -> usize {
        self.v.len()
    }
    fn append(&mut self, other: &Self) {
        self.v.extend_from_slice(&other.v);
        self.u.extend_from_slice(&other.u);
    }
    fn observed(&self) -> (&[f64], &[f64]) {
        (&self.v, &self.u)
    }
}

impl super::model::Model for Izhikevich {
    type Arrays = IzhArrays;
    const RECEPTORS: usize = 1;
    const LANES: usize = LANES;
    #[inline(always)]
    fn receptor(_w: f64) -> usize {
        0
    }
    /// A spike's weight is the jump (mV).
    fn jump(&self, _receptor: usize, w: f64) -> f64 {
        w.abs()
    }
    fn same_update(&self, other: &Self) -> bool {
        let f = |p: &IzhParams| [p.a, p.b, p.c, p.d, p.v_th, p.i_e, p.v_min].map(f64::to_bits);
        f(&self.p) == f(&other.p)
    }
    /// Idle neurons: the initial state, no input (they settle at rest and never fire).
    fn padded(&self, a: &IzhArrays, n: usize) -> IzhArrays {
        let mut out = a.clone();
        out.v.resize(n.max(a.v.len()), self.p.v_init);
        out.u.resize(n.max(a.u.len()), self.u_init.value());
        out
    }
    #[inline(always)]
    fn update<const SCALAR: bool>(&self, a: &mut IzhArrays, lo: usize, hi: usize, cur: &[f64], s_in: &[f64], _stride: usize, fired: &mut [u8]) -> bool {
        let (v, u, i, s, f) = (&mut a.v[lo..hi], &mut a.u[lo..hi], &cur[lo..hi], &s_in[lo..hi], &mut fired[lo..hi]);
        if SCALAR {
            step_all_scalar(&self.p, super::time::H, v, u, i, s, f)
        } else {
            step_all(&self.p, super::time::H, v, u, i, s, f)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_steps_match_nest_trace() {
        // NEST 3.10 V_m/U_m of an unstimulated neuron (fixture vm_first50ms.csv, enc0).
        let p = IzhParams::default();
        let (mut v, mut u) = (-65.0, UInit::Nest3.value());
        step(&p, 0.1, &mut v, &mut u, 0.0, 0.0);
        assert_eq!((v, u), (-65.3, -13.0));
        step(&p, 0.1, &mut v, &mut u, 0.0, 0.0);
        assert_eq!((v, u), (-65.59364, -13.00012));
        step(&p, 0.1, &mut v, &mut u, 0.0, 0.0);
        assert_eq!((v, u), (-65.8803455662016, -13.000357216000001));
    }

    #[test]
    fn jump_past_threshold_fires_in_the_same_step_and_resets() {
        let p = IzhParams::default();
        let (mut v, mut u) = (-65.0, -13.0);
        assert!(step(&p, 0.1, &mut v, &mut u, 0.0, 200.0));
        assert_eq!(v, -65.0);
        assert!((u - (-13.0 + 2.0)).abs() < 1e-3);
    }

    /// The vectorised and the scalar pass give [`step`]'s bits neuron by neuron, across spikes,
    /// the floor and the reset.
    #[test]
    fn neuron_passes_match_step() {
        let p = IzhParams { v_min: -90.0, ..IzhParams::default() };
        let n = 21;
        let mut v: Vec<f64> = (0..n).map(|k| -100.0 + 7.0 * k as f64).collect();
        let mut u: Vec<f64> = (0..n).map(|k| -13.0 + 0.5 * k as f64).collect();
        let (mut v2, mut u2) = (v.clone(), u.clone());
        let (mut v3, mut u3) = (v.clone(), u.clone());
        let i: Vec<f64> = (0..n).map(|k| (k % 5) as f64 * 3.0).collect();
        let mut any_spike = false;
        for round in 0..200 {
            let s_in: Vec<f64> = (0..n).map(|k| if (k + round) % 7 == 0 { 40.0 } else if (k + round) % 11 == 0 { -80.0 } else { 0.0 }).collect();
            let (mut f2, mut f3) = (vec![0u8; n], vec![0u8; n]);
            let a2 = step_all(&p, 0.1, &mut v2, &mut u2, &i, &s_in, &mut f2);
            let a3 = step_all_scalar(&p, 0.1, &mut v3, &mut u3, &i, &s_in, &mut f3);
            let mut any = false;
            for k in 0..n {
                let f = step(&p, 0.1, &mut v[k], &mut u[k], i[k], s_in[k]);
                assert_eq!((f as u8, f as u8), (f2[k], f3[k]), "round {round}, neuron {k}");
                any |= f;
            }
            assert_eq!((a2, a3), (any, any));
            any_spike |= any;
            let bits = |x: &[f64]| x.iter().map(|y| y.to_bits()).collect::<Vec<_>>();
            assert_eq!((bits(&v2), bits(&u2)), (bits(&v), bits(&u)));
            assert_eq!((bits(&v3), bits(&u3)), (bits(&v), bits(&u)));
        }
        assert!(any_spike && v.iter().any(|x| *x == -90.0), "the test exercises spikes and the floor");
    }

    #[test]
    fn very_negative_v_overshoots_without_floor() {
        let p = IzhParams::default();
        let (mut v, mut u) = (-65.0, -13.0);
        assert!(!step(&p, 0.1, &mut v, &mut u, 0.0, -400.0));
        assert!(v < -450.0, "no floor: the jump is taken in full");
        assert!(step(&p, 0.1, &mut v, &mut u, 0.0, 0.0), "Euler overshoot fires (§1.2)");
        let floored = IzhParams { v_min: -100.0, ..p };
        let (mut v, mut u) = (-65.0, -13.0);
        assert!(!step(&floored, 0.1, &mut v, &mut u, 0.0, -400.0));
        assert_eq!(v, -100.0);
        assert!(!step(&floored, 0.1, &mut v, &mut u, 0.0, 0.0));
    }
}
