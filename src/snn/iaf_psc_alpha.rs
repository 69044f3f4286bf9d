//! The `iaf_psc_alpha` neuron as NEST 3.10 integrates it (`models/iaf_psc_alpha.{h,cpp}`,
//! docs/nest-semantics.md §4): a leaky membrane driven by alpha-shaped synaptic currents,
//! I(t) = w·(t/τ_s)·e^{1 − t/τ_s} per spike of weight w (peak w at t = τ_s), integrated exactly
//! on the 0.1 ms grid. With y = V_m − E_L and, per receptor x ∈ {ex, in}, the current I_x and its
//! derivative state dI_x, per step:
//!
//! ```text
//! P11x = P22x = exp(−h/τ_x)     P21x = h·P11x     P33 = exp(−h/τ_m)     E1 = expm1(−h/τ_m)
//! P30  = −τ_m/C_m · expm1(−h/τ_m)
//! P32x = γ·exp(−h/τ_x)·expm1(h·(τ_m − τ_x)/(τ_x·τ_m)),  γ = (τ_x·τ_m/(τ_m − τ_x))/C_m
//!        (if that is not a normal positive double: h/C_m·exp(−h/τ_m))
//! P31x = γ·exp(−h/τ_x)·(β·expm1(h·(τ_m − τ_x)/(τ_x·τ_m)) − h),  β = τ_x·τ_m/(τ_m − τ_x)
//!        (if h ≤ 1e-7·τ_m²/|τ_m − τ_x|: ½·h²/C_m·exp(−h/τ_m))       (NEST's IAFPropagatorAlpha)
//! expm1 = NEST's series ([`nest_expm1`]); PSC0x = e/τ_x
//!
//! if r = 0:  y ← P30·(I_0 + I_e) + P31ex·dI_ex + P32ex·I_ex + P31in·dI_in + P32in·I_in + E1·y + y
//!            y ← max(y, V_min − E_L)
//! else:      r ← r − 1
//! I_ex ← P21ex·dI_ex + P22ex·I_ex;   dI_ex ← dI_ex·P11ex;   dI_ex ← dI_ex + PSC0ex·S_ex
//! I_in ← P21in·dI_in + P22in·I_in;   dI_in ← dI_in·P11in;   dI_in ← dI_in + PSC0in·S_in
//! if y ≥ θ − E_L:  r ← round(t_ref/h);  y ← V_reset − E_L;  spike with stamp m + 1
//! I_0 ← current slot of this step                            (used in the next step)
//! ```
//!
//! S_x is the spike slot of this step of receptor x (a spike of weight w·n enters `ex` if
//! w·n > 0, else `in`, as `iaf_psc_alpha::handle` does). The bracketing is NEST's left-to-right
//! C++ evaluation; every lane of the vectorised pass performs these IEEE operations in this order
//! (no FMA, no reassociation; a value computed while refractory is discarded by a select), so
//! every [`crate::simd::Simd`] level gives the same bits. The model is one file on the engine
//! ([`super::model`]): nothing else in `snn` knows it.

use super::iaf_psc_exp::{nest_expm1, ConstArrays, Consts};
use super::model::{Arrays, Model};
use crate::error::Result;
use crate::validate;

/// NEST's `IAFPropagator::NUMERICAL_STABILITY_FACTOR_`.
const NUMERICAL_STABILITY_FACTOR: f64 = 1e-7;

/// NEST's `IAFPropagatorAlpha(tau_syn, tau_m, c_m).evaluate(h)`: (P31, P32).
pub fn p31_p32(tau_syn: f64, tau_m: f64, c_m: f64, h: f64) -> (f64, f64) {
    let h_min_regular = NUMERICAL_STABILITY_FACTOR * tau_m * tau_m / (tau_m - tau_syn).abs();
    let beta = tau_syn * tau_m / (tau_m - tau_syn);
    let gamma = beta / c_m;
    let inv_tau_syn = 1.0 / tau_syn;
    let inv_tau_m = 1.0 / tau_m;
    let inv_c_m = 1.0 / c_m;
    let inv_beta = (tau_m - tau_syn) / (tau_syn * tau_m);
    let exp_h_tau_syn = (-h * inv_tau_syn).exp();
    let expm1_h_tau = nest_expm1(h * inv_beta);
    let p32 = gamma * exp_h_tau_syn * expm1_h_tau;
    let (p32, exp_h_tau) = if p32.is_normal() && p32 > 0.0 { (p32, None) } else { let e = (-h * inv_tau_m).exp(); (h * inv_c_m * e, Some(e)) };
    if h > h_min_regular {
        return (gamma * exp_h_tau_syn * (beta * expm1_h_tau - h), p32);
    }
    let exp_h_tau = exp_h_tau.unwrap_or_else(|| (-h * inv_tau_m).exp());
    (0.5 * h * h * inv_c_m * exp_h_tau, p32)
}

/// The model: propagators shared by the population and the lower bound of V_m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IafPscAlpha {
    /// exp(−h/τ_ex) (= P22ex).
    pub p11ex: f64,
    /// h·P11ex.
    pub p21ex: f64,
    /// exp(−h/τ_in) (= P22in).
    pub p11in: f64,
    /// h·P11in.
    pub p21in: f64,
    /// expm1(−h/τ_m).
    pub expm1_tau_m: f64,
    /// −τ_m/C_m·expm1(−h/τ_m).
    pub p30: f64,
    /// Excitatory dI → V.
    pub p31ex: f64,
    /// Excitatory I → V.
    pub p32ex: f64,
    /// Inhibitory dI → V.
    pub p31in: f64,
    /// Inhibitory I → V.
    pub p32in: f64,
    /// e/τ_ex: dI jump per pA of weight.
    pub psc0ex: f64,
    /// e/τ_in.
    pub psc0in: f64,
    /// V_min − E_L (mV); −∞ by default.
    pub lower: f64,
    /// τ_syn of the two receptors (ms): excitatory, inhibitory.
    pub tau_syn: [f64; 2],
    /// C_m (pF).
    pub c_m: f64,
}

impl IafPscAlpha {
    /// For membrane τ_m (ms), capacitance C_m (pF), synaptic τ_ex, τ_in (ms), V_min − E_L
    /// (`lower`, mV), step h (ms): NEST's `pre_run_hook`.
    pub fn new(tau_m: f64, c_m: f64, tau_ex: f64, tau_in: f64, lower: f64, h: f64) -> Result<Self> {
        validate::positive("iaf_psc_alpha.tau_m", tau_m)?;
        validate::positive("iaf_psc_alpha.C_m", c_m)?;
        validate::positive("iaf_psc_alpha.tau_syn_ex", tau_ex)?;
        validate::positive("iaf_psc_alpha.tau_syn_in", tau_in)?;
        let p11ex = (-h / tau_ex).exp();
        let p11in = (-h / tau_in).exp();
        let (p31ex, p32ex) = p31_p32(tau_ex, tau_m, c_m, h);
        let (p31in, p32in) = p31_p32(tau_in, tau_m, c_m, h);
        Ok(IafPscAlpha {
            p11ex,
            p21ex: h * p11ex,
            p11in,
            p21in: h * p11in,
            expm1_tau_m: nest_expm1(-h / tau_m),
            p30: -tau_m / c_m * nest_expm1(-h / tau_m),
            p31ex,
            p32ex,
            p31in,
            p32in,
            psc0ex: 1.0 * std::f64::consts::E / tau_ex,
            psc0in: 1.0 * std::f64::consts::E / tau_in,
            lower,
            tau_syn: [tau_ex, tau_in],
            c_m,
        })
    }
}

/// The per-neuron arrays: state (y, I and dI per receptor, refractory count as an exact f64)
/// and the constants shared with `iaf_psc_exp` ([`ConstArrays`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AlphaArrays {
    /// V_m − E_L (mV).
    pub y: Vec<f64>,
    /// Excitatory current (pA).
    pub i_ex: Vec<f64>,
    /// Excitatory current derivative state (pA/ms).
    pub di_ex: Vec<f64>,
    /// Inhibitory current (pA).
    pub i_in: Vec<f64>,
    /// Inhibitory current derivative state (pA/ms).
    pub di_in: Vec<f64>,
    /// Refractory steps left.
    pub r: Vec<f64>,
    /// Per-neuron constants.
    pub c: ConstArrays,
}

impl AlphaArrays {
    /// Neurons with constants `consts` and initial potentials `v_init` (V_m − E_L), at rest.
    pub fn new(consts: &[Consts], v_init: &[f64]) -> Self {
        let n = v_init.len();
        let z = vec![0.0; n];
        AlphaArrays { y: v_init.to_vec(), i_ex: z.clone(), di_ex: z.clone(), i_in: z.clone(), di_in: z.clone(), r: z, c: ConstArrays::new(consts) }
    }

    fn state(&mut self) -> [&mut Vec<f64>; 6] {
        [&mut self.y, &mut self.i_ex, &mut self.di_ex, &mut self.i_in, &mut self.di_in, &mut self.r]
    }
}

impl Arrays for AlphaArrays {
    fn len(&self) -> usize {
        self.y.len()
    }
    fn append(&mut self, o: &Self) {
        let mut o = o.clone();
        for (a, b) in self.state().into_iter().zip(o.state()) {
            a.extend_from_slice(b);
        }
        self.c.append(&o.c);
    }
    fn observed(&self) -> (&[f64], &[f64]) {
        (&self.y, &self.y)
    }
}

impl Model for IafPscAlpha {
    type Arrays = AlphaArrays;
    const RECEPTORS: usize = 2;
    #[inline(always)]
    fn receptor(w: f64) -> usize {
        if w > 0.0 { 0 } else { 1 }
    }
    /// The alpha PSC w·(t/τ)·e^{1 − t/τ} carries the charge w·e·τ.
    fn jump(&self, receptor: usize, w: f64) -> f64 {
        w.abs() * std::f64::consts::E * self.tau_syn[receptor] / self.c_m
    }
    fn same_update(&self, o: &Self) -> bool {
        let f = |p: &IafPscAlpha| [p.p11ex, p.p21ex, p.p11in, p.p21in, p.expm1_tau_m, p.p30, p.p31ex, p.p32ex, p.p31in, p.p32in, p.psc0ex, p.psc0in, p.lower].map(f64::to_bits);
        f(self) == f(o)
    }
    /// Idle neurons: y = 0, no current, an infinite threshold (never fire).
    fn padded(&self, a: &AlphaArrays, n: usize) -> AlphaArrays {
        let mut out = a.clone();
        let n = n.max(a.y.len());
        for v in out.state() {
            v.resize(n, 0.0);
        }
        out.c.pad(n);
        out
    }
    #[inline(always)]
    fn update<const SCALAR: bool>(&self, a: &mut AlphaArrays, lo: usize, hi: usize, cur: &[f64], s_in: &[f64], stride: usize, fired: &mut [u8]) -> bool {
        // The constants as values: read through `self` inside the `r = 0` select, they would be
        // fetched with masked gathers on AVX-512.
        let p = *self;
        let inputs = a.c.lane_inputs(lo, hi, cur, s_in, stride);
        let state = [&mut a.y[lo..hi], &mut a.i_ex[lo..hi], &mut a.di_ex[lo..hi], &mut a.i_in[lo..hi], &mut a.di_in[lo..hi], &mut a.r[lo..hi]];
        super::lanes::pass::<SCALAR, 6, 7, _>(state, inputs, &mut fired[lo..hi], |s, x, k| {
            let [y, i_ex, di_ex, i_in, di_in, r] = s;
            let [theta, reset, ref_steps, i_e, i0, s_ex, s_in] = x;
            let mut l = Lane { y: y[k], i_ex: i_ex[k], di_ex: di_ex[k], i_in: i_in[k], di_in: di_in[k], r: r[k] };
            let c = LaneConsts { theta: theta[k], reset: reset[k], ref_steps: ref_steps[k], i_e: i_e[k] };
            let f = lane(&p, &c, &mut l, i0[k], s_ex[k], s_in[k]);
            (y[k], i_ex[k], di_ex[k], i_in[k], di_in[k], r[k]) = (l.y, l.i_ex, l.di_ex, l.i_in, l.di_in, l.r);
            f
        })
    }
}

/// One neuron's state in the pass.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Lane {
    /// V_m − E_L.
    pub y: f64,
    /// I_ex.
    pub i_ex: f64,
    /// dI_ex.
    pub di_ex: f64,
    /// I_in.
    pub i_in: f64,
    /// dI_in.
    pub di_in: f64,
    /// Refractory steps left.
    pub r: f64,
}

/// One neuron's constants in the pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneConsts {
    /// θ − E_L.
    pub theta: f64,
    /// V_reset − E_L.
    pub reset: f64,
    /// Refractory steps.
    pub ref_steps: f64,
    /// I_e.
    pub i_e: f64,
}

/// The module's step on one neuron: `i0` the current stored in the previous step, `s_ex`,
/// `s_in` the spike slots of this step. 1 on a spike.
#[inline(always)]
pub fn lane(p: &IafPscAlpha, c: &LaneConsts, l: &mut Lane, i0: f64, s_ex: f64, s_in: f64) -> u8 {
    let free = l.r == 0.0;
    let integrated = p.p30 * (i0 + c.i_e) + p.p31ex * l.di_ex + p.p32ex * l.i_ex + p.p31in * l.di_in + p.p32in * l.i_in + p.expm1_tau_m * l.y + l.y;
    let integrated = if integrated < p.lower { p.lower } else { integrated };
    let yv = if free { integrated } else { l.y };
    let rv = if free { l.r } else { l.r - 1.0 };
    l.i_ex = p.p21ex * l.di_ex + p.p11ex * l.i_ex;
    l.di_ex *= p.p11ex;
    l.di_ex += p.psc0ex * s_ex;
    l.i_in = p.p21in * l.di_in + p.p11in * l.i_in;
    l.di_in *= p.p11in;
    l.di_in += p.psc0in * s_in;
    let spike = yv >= c.theta;
    l.r = if spike { c.ref_steps } else { rv };
    l.y = if spike { c.reset } else { yv };
    spike as u8
}

crate::simd::multiversion! {
    /// [`IafPscAlpha::update`] over all neurons of `a` on the level `simd` (tests and benches).
    pub fn update_on(m: &IafPscAlpha, a: &mut AlphaArrays, cur: &[f64], s_in: &[f64], fired: &mut [u8]) -> bool {
        scalar => { let n = a.y.len(); Model::update::<true>(m, a, 0, n, cur, s_in, n, fired) },
        vector => { let n = a.y.len(); Model::update::<false>(m, a, 0, n, cur, s_in, n, fired) },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simd::Simd;

    const H: f64 = 0.1;

    fn neuron() -> (IafPscAlpha, LaneConsts) {
        (IafPscAlpha::new(30.0, 30000.0, 3.0, 6.0, f64::NEG_INFINITY, H).unwrap(), LaneConsts { theta: 15.0, reset: 13.5, ref_steps: 30.0, i_e: 0.0 })
    }

    /// A spike of weight w gives the alpha current w·(t/τ_s)·e^{1 − t/τ_s} (peak w at τ_s), and
    /// the membrane the closed-form response of a leaky integrator to it,
    /// V(t) = (w·e/(τ_s·C))·e^{−t/τ_m}·(1 − e^{−kt}(1 + kt))/k², k = 1/τ_s − 1/τ_m.
    #[test]
    fn psc_and_membrane_follow_the_alpha_solution() {
        let (p, c) = neuron();
        for (w, tau_s, ex) in [(30_000.0, 3.0, true), (-19_000.0, 6.0, false)] {
            let mut l = Lane::default();
            let (sx, si) = if ex { (w, 0.0) } else { (0.0, w) };
            lane(&p, &c, &mut l, 0.0, sx, si);
            assert_eq!(l.y, 0.0, "the spike enters V one step later");
            let k = 1.0 / tau_s - 1.0 / 30.0;
            let mut peak: f64 = 0.0;
            for step in 1..=2000 {
                lane(&p, &c, &mut l, 0.0, 0.0, 0.0);
                let t = step as f64 * H;
                let i = if ex { l.i_ex } else { l.i_in };
                let i_exact = w * (t / tau_s) * (1.0 - t / tau_s).exp();
                assert!((i - i_exact).abs() < 1e-9 * w.abs(), "t {t}: I {i} vs {i_exact}");
                let v_exact = w * std::f64::consts::E / (tau_s * 30000.0) * (-t / 30.0).exp() * (1.0 - (-k * t).exp() * (1.0 + k * t)) / (k * k);
                assert!((l.y - v_exact).abs() < 1e-9 * v_exact.abs().max(1e-3), "t {t}: V {} vs {v_exact}", l.y);
                peak = peak.max(i.abs());
            }
            assert!((peak - w.abs()).abs() < 1e-3 * w.abs(), "peak {peak} vs |w| {w}");
        }
    }

    /// Under a constant current the membrane follows R·I·(1 − e^{−t/τ_m}) (P30 and E1 exact), and
    /// fires with the interspike interval t_ref + τ_m·ln((RI − V_reset)/(RI − θ)) on the grid.
    #[test]
    fn constant_current_charges_exactly_and_fires_periodically() {
        let (p, c) = neuron();
        let mut l = Lane::default();
        for step in 1..=3000 {
            lane(&p, &c, &mut l, 10_000.0, 0.0, 0.0);
            let exact = 10.0 * (1.0 - (-(step as f64) * H / 30.0).exp());
            assert!((l.y - exact).abs() < 1e-11, "{step}: {} vs {exact}", l.y);
        }
        let mut l = Lane { y: 13.5, ..Lane::default() };
        let stamps: Vec<u64> = (0..20_000u64).filter(|_| lane(&p, &c, &mut l, 20_000.0, 0.0, 0.0) == 1).collect();
        let want = 30 + (30.0 * ((20.0f64 - 13.5) / 5.0).ln() / H).ceil() as u64;
        assert!(stamps.len() > 10 && stamps.windows(2).all(|w| w[1] - w[0] == want), "{:?} vs {want}", &stamps[..4.min(stamps.len())]);
    }

    /// V_min clamps the integrated potential.
    #[test]
    fn lower_bound_clamps() {
        let p = IafPscAlpha::new(30.0, 30000.0, 3.0, 6.0, -5.0, H).unwrap();
        let (_, c) = neuron();
        let mut l = Lane::default();
        for _ in 0..500 {
            lane(&p, &c, &mut l, -1e6, 0.0, 0.0);
        }
        assert_eq!(l.y, -5.0);
    }

    /// The singular branches: τ_s = τ_m uses NEST's limits, continuous with the regular case.
    #[test]
    fn equal_time_constants_use_the_limits() {
        let (p31, p32) = p31_p32(30.0, 30.0, 30000.0, H);
        let (q31, q32) = p31_p32(30.0 * (1.0 + 1e-6), 30.0, 30000.0, H);
        assert!((p32 - q32).abs() / p32 < 1e-5 && (p31 - q31).abs() / p31 < 1e-4, "{p31} {q31} {p32} {q32}");
        // the limits τ_s → τ_m of P32 = γ·e^{−h/τ_s}·expm1(h/β) and P31: h/C·e^{−h/τ_m}, h²/(2C)·e^{−h/τ_m}
        let (l32, l31) = (H / 30000.0 * (-H / 30.0).exp(), 0.5 * H * H / 30000.0 * (-H / 30.0).exp());
        assert!((p32 / l32 - 1.0).abs() < 1e-14 && (p31 / l31 - 1.0).abs() < 1e-14, "{p31} {l31} {p32} {l32}");
    }

    /// Every level's pass gives the bits of the one-neuron step.
    #[test]
    fn every_level_equals_the_one_neuron_step() {
        use rand::{RngExt, SeedableRng};
        let (p, _) = neuron();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let n = 37;
        let consts: Vec<Consts> = (0..n).map(|k| Consts { theta: 15.0, reset: 13.5, ref_steps: if k % 4 == 0 { 20 } else { 30 }, i_e: rng.random_range(13_000.0..16_000.0) }).collect();
        let v0: Vec<f64> = (0..n).map(|_| rng.random_range(13.5..15.0)).collect();
        for simd in Simd::available() {
            let mut a = AlphaArrays::new(&consts, &v0);
            let mut fired = vec![0u8; n];
            let mut reference: Vec<Lane> = v0.iter().map(|&y| Lane { y, ..Lane::default() }).collect();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
            let mut spikes = 0;
            for _ in 0..3000 {
                let i0: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..3000.0)).collect();
                let sx: Vec<f64> = (0..n).map(|_| if rng.random_bool(0.05) { rng.random_range(0.0..40_000.0) } else { 0.0 }).collect();
                let si: Vec<f64> = (0..n).map(|_| if rng.random_bool(0.03) { -rng.random_range(0.0..40_000.0) } else { 0.0 }).collect();
                let s_in: Vec<f64> = sx.iter().chain(&si).copied().collect();
                update_on(simd, &p, &mut a, &i0, &s_in, &mut fired);
                for k in 0..n {
                    let c = LaneConsts { theta: consts[k].theta, reset: consts[k].reset, ref_steps: consts[k].ref_steps as f64, i_e: consts[k].i_e };
                    let f = lane(&p, &c, &mut reference[k], i0[k], sx[k], si[k]);
                    spikes += f as u32;
                    let l = reference[k];
                    assert_eq!(fired[k], f, "{}: neuron {k}", simd.name());
                    assert_eq!([a.y[k], a.i_ex[k], a.di_ex[k], a.i_in[k], a.di_in[k], a.r[k]].map(f64::to_bits), [l.y, l.i_ex, l.di_ex, l.i_in, l.di_in, l.r].map(f64::to_bits), "{}: neuron {k}", simd.name());
                }
            }
            assert!(spikes > 100, "{spikes} spikes");
        }
    }
}
