//! The `iaf_psc_exp` neuron as NEST 3.10 integrates it (docs/nest-semantics.md §3.1): exact
//! integration of a leaky membrane driven by two exponentially decaying synaptic currents, on the
//! 0.1 ms grid. With y = V_m − E_L (the state NEST keeps), per step:
//!
//! ```text
//! P22 = exp(−h/τ_m)      P11ex = exp(−h/τ_ex)      P11in = exp(−h/τ_in)
//! P20 = τ_m/C_m · (1 − P22)
//! P21x = γ·exp(−h·(1/τ_x))·expm1(h·(τ_m − τ_x)/(τ_x·τ_m)),  γ = (τ_x·τ_m/(τ_m − τ_x))/C_m
//!        (expm1 = NEST's series, [`nest_expm1`])
//!        (if that is not a normal positive double: h/C_m·exp(−h·(1/τ_m)), the τ_x = τ_m limit)
//!
//! if r = 0:  y ← y·P22 + I_ex·P21ex + I_in·P21in + (I_e + I_0)·P20     (old currents)
//! else:      r ← r − 1
//! I_ex ← I_ex·P11ex;  I_in ← I_in·P11in
//! I_ex ← I_ex + S_ex;  I_in ← I_in + S_in         (spike slot of this step, split by sign)
//! if y ≥ θ − E_L:  r ← round(t_ref/h);  y ← V_reset − E_L;  spike with stamp m+1
//! I_0 ← current slot of this step                  (used in the next step: one-step lag)
//! ```
//!
//! A spike that arrives in step m moves V_m first in step m+1 (through I_ex·P21ex); during the
//! refractory period V_m is clamped at V_reset while the synaptic currents keep integrating.
//! The bracketing is NEST's left-to-right C++ evaluation (no FMA, no reassociation).

use crate::error::Result;
use crate::validate;

/// The propagators of one (τ_m, C_m, τ_ex, τ_in) at resolution h.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Propagators {
    /// exp(−h/τ_m).
    pub p22: f64,
    /// Synaptic (excitatory) current → membrane.
    pub p21ex: f64,
    /// Synaptic (inhibitory) current → membrane.
    pub p21in: f64,
    /// Constant current → membrane: τ_m/C_m·(1 − P22).
    pub p20: f64,
    /// exp(−h/τ_ex).
    pub p11ex: f64,
    /// exp(−h/τ_in).
    pub p11in: f64,
}

/// NEST's own `numerics::expm1` as the PyPI build of NEST 3.10 compiles it (without
/// `HAVE_EXPM1`): the Taylor series x + x²/2! + … summed until a term is below ε·|sum|, and
/// eˣ − 1 for |x| > ln 2. It differs from the C library's expm1 in the last bit for some x (the
/// τ_in = 6 ms propagator of the paper's neuron is one), which the replay against NEST sees.
pub fn nest_expm1(x: f64) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    if x.abs() > 2.0f64.ln() {
        return x.exp() - 1.0;
    }
    let mut sum = x;
    let mut term = x * x / 2.0;
    let mut n = 2i64;
    while term.abs() > sum.abs() * f64::EPSILON {
        sum += term;
        n += 1;
        term *= x / n as f64;
    }
    sum
}

/// NEST's `IAFPropagatorExp(tau_syn, tau_m, c_m).evaluate(h)` (libnestutil/iaf_propagator.cpp),
/// with [`nest_expm1`].
pub fn p21(tau_syn: f64, tau_m: f64, c_m: f64, h: f64) -> f64 {
    let beta = tau_syn * tau_m / (tau_m - tau_syn);
    let gamma = beta / c_m;
    let inv_tau_syn = 1.0 / tau_syn;
    let inv_beta = (tau_m - tau_syn) / (tau_syn * tau_m);
    let p32 = gamma * (-h * inv_tau_syn).exp() * nest_expm1(h * inv_beta);
    if p32.is_normal() && p32 > 0.0 {
        p32
    } else {
        h * (1.0 / c_m) * (-h * (1.0 / tau_m)).exp()
    }
}

impl Propagators {
    /// For membrane τ_m (ms), capacitance C_m (pF), synaptic τ_ex, τ_in (ms), step h (ms).
    pub fn new(tau_m: f64, c_m: f64, tau_ex: f64, tau_in: f64, h: f64) -> Result<Self> {
        validate::positive("lif.tau_m_ms", tau_m)?;
        validate::positive("lif.c_m", c_m)?;
        validate::positive("lif.tau_syn_exc_ms", tau_ex)?;
        validate::positive("lif.tau_syn_inh_ms", tau_in)?;
        let p22 = (-h / tau_m).exp();
        Ok(Propagators {
            p22,
            p21ex: p21(tau_ex, tau_m, c_m, h),
            p21in: p21(tau_in, tau_m, c_m, h),
            p20: tau_m / c_m * (1.0 - p22),
            p11ex: (-h / tau_ex).exp(),
            p11in: (-h / tau_in).exp(),
        })
    }
}

/// One neuron's state (y = V_m − E_L, pA currents, refractory steps left).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// V_m − E_L (mV).
    pub y: f64,
    /// Excitatory synaptic current (pA).
    pub i_ex: f64,
    /// Inhibitory synaptic current (pA).
    pub i_in: f64,
    /// Refractory steps left.
    pub r: u32,
}

/// Per-neuron constants: threshold and reset relative to E_L, refractory steps, I_e.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Consts {
    /// θ − E_L (mV).
    pub theta: f64,
    /// V_reset − E_L (mV).
    pub reset: f64,
    /// Refractory period in steps.
    pub ref_steps: u32,
    /// Constant current I_e (pA).
    pub i_e: f64,
}

/// One step (the module's formula) on one neuron's state fields: `s_ex`, `s_in` the spike slot
/// of this step, `i0` the current stored in the previous step. Returns true on a spike.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn step_fields(p: &Propagators, c: &Consts, y: &mut f64, i_ex: &mut f64, i_in: &mut f64, r: &mut u32, i0: f64, s_ex: f64, s_in: f64) -> bool {
    if *r == 0 {
        *y = *y * p.p22 + *i_ex * p.p21ex + *i_in * p.p21in + (c.i_e + i0) * p.p20;
    } else {
        *r -= 1;
    }
    *i_ex *= p.p11ex;
    *i_in *= p.p11in;
    *i_ex += s_ex;
    *i_in += s_in;
    if *y >= c.theta {
        *r = c.ref_steps;
        *y = c.reset;
        true
    } else {
        false
    }
}

/// [`step_fields`] on a [`State`].
#[inline(always)]
pub fn step(p: &Propagators, c: &Consts, st: &mut State, i0: f64, s_ex: f64, s_in: f64) -> bool {
    step_fields(p, c, &mut st.y, &mut st.i_ex, &mut st.i_in, &mut st.r, i0, s_ex, s_in)
}

/// The `iaf_psc_exp` model on the engine ([`super::model`]): the propagators, shared by the
/// population; per neuron threshold, reset, refractory period and I_e ([`IafArrays`]). Two
/// receptors, excitatory (0) and inhibitory (1), chosen by the sign of the weight as
/// `iaf_psc_exp::handle` does (`w > 0` excitatory). The recorded membrane variable is
/// y = V_m − E_L.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IafPscExp {
    /// Propagators.
    pub prop: Propagators,
    /// τ_syn of the two receptors (ms): excitatory, inhibitory.
    pub tau_syn: [f64; 2],
    /// C_m (pF).
    pub c_m: f64,
}

impl IafPscExp {
    /// For membrane τ_m (ms), capacitance C_m (pF), synaptic τ_ex, τ_in (ms), step h (ms).
    pub fn new(tau_m: f64, c_m: f64, tau_ex: f64, tau_in: f64, h: f64) -> Result<Self> {
        Ok(IafPscExp { prop: Propagators::new(tau_m, c_m, tau_ex, tau_in, h)?, tau_syn: [tau_ex, tau_in], c_m })
    }
}

/// The per-neuron constants of the `iaf_psc_*` models, one array each (relative to E_L as in
/// [`Consts`]; the refractory period as an exact f64, so that every array has 8-byte lanes).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ConstArrays {
    /// θ − E_L (mV).
    pub theta: Vec<f64>,
    /// V_reset − E_L (mV).
    pub reset: Vec<f64>,
    /// Refractory period (steps).
    pub ref_steps: Vec<f64>,
    /// I_e (pA).
    pub i_e: Vec<f64>,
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

    /// Append `o`'s neurons.
    pub fn append(&mut self, o: &Self) {
        self.theta.extend_from_slice(&o.theta);
        self.reset.extend_from_slice(&o.reset);
        self.ref_steps.extend_from_slice(&o.ref_steps);
        self.i_e.extend_from_slice(&o.i_e);
    }

    /// The read-only inputs of the iaf lane functions for neurons `lo .. hi`, in the order θ,
    /// reset, t_ref, I_e, the current `cur`, and the two receptors' spike slots of `s_in`
    /// (excitatory, inhibitory, `stride` apart; [`super::model::Model::update`]).
    #[inline(always)]
    pub fn lane_inputs<'a>(&'a self, lo: usize, hi: usize, cur: &'a [f64], s_in: &'a [f64], stride: usize) -> [&'a [f64]; 7] {
        let (s_ex, s_inh) = s_in.split_at(stride);
        [&self.theta[lo..hi], &self.reset[lo..hi], &self.ref_steps[lo..hi], &self.i_e[lo..hi], &cur[lo..hi], &s_ex[lo..hi], &s_inh[lo..hi]]
    }

    /// Padded to `n` neurons with idle ones: an infinite threshold (they never fire), zeros.
    pub fn pad(&mut self, n: usize) {
        self.theta.resize(n, f64::INFINITY);
        for v in [&mut self.reset, &mut self.ref_steps, &mut self.i_e] {
            v.resize(n, 0.0);
        }
    }
}

/// The per-neuron arrays: state (y, I_ex, I_in, refractory count as an exact f64) and constants.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IafArrays {
    /// V_m − E_L (mV).
    pub y: Vec<f64>,
    /// Excitatory synaptic current (pA).
    pub i_ex: Vec<f64>,
    /// Inhibitory synaptic current (pA).
    pub i_in: Vec<f64>,
    /// Refractory steps left.
    pub r: Vec<f64>,
    /// Per-neuron constants.
    pub c: ConstArrays,
}

impl IafArrays {
    /// Neurons with the constants `consts`, initial potentials `v_init` (V_m − E_L), no current,
    /// not refractory.
    pub fn new(consts: &[Consts], v_init: &[f64]) -> Self {
        let n = v_init.len();
        IafArrays { y: v_init.to_vec(), i_ex: vec![0.0; n], i_in: vec![0.0; n], r: vec![0.0; n], c: ConstArrays::new(consts) }
    }
}

impl super::model::Arrays for IafArrays {
    fn len(&self) -> usize {
        self.y.len()
    }
    fn append(&mut self, o: &Self) {
        for (a, b) in [(&mut self.y, &o.y), (&mut self.i_ex, &o.i_ex), (&mut self.i_in, &o.i_in), (&mut self.r, &o.r)] {
            a.extend_from_slice(b);
        }
        self.c.append(&o.c);
    }
    fn observed(&self) -> (&[f64], &[f64]) {
        (&self.y, &self.y)
    }
}

impl super::model::Model for IafPscExp {
    type Arrays = IafArrays;
    const RECEPTORS: usize = 2;
    #[inline(always)]
    fn receptor(w: f64) -> usize {
        if w > 0.0 { 0 } else { 1 }
    }
    /// The PSC w·e^{−t/τ_syn} carries the charge w·τ_syn.
    fn jump(&self, receptor: usize, w: f64) -> f64 {
        w.abs() * self.tau_syn[receptor] / self.c_m
    }
    fn same_update(&self, other: &Self) -> bool {
        let f = |p: &Propagators| [p.p22, p.p21ex, p.p21in, p.p20, p.p11ex, p.p11in].map(f64::to_bits);
        f(&self.prop) == f(&other.prop)
    }
    /// Idle neurons: y = 0, no current, an infinite threshold (never fire).
    fn padded(&self, a: &IafArrays, n: usize) -> IafArrays {
        let mut out = a.clone();
        let n = n.max(a.y.len());
        for v in [&mut out.y, &mut out.i_ex, &mut out.i_in, &mut out.r] {
            v.resize(n, 0.0);
        }
        out.c.pad(n);
        out
    }
    /// The pass of every neuron ([`super::lanes::pass`]), written without branches so that each
    /// block becomes packed code of the level's width; per neuron, with `free = (r = 0)`:
    ///
    /// ```text
    /// y' = y·P22 + I_ex·P21ex + I_in·P21in + (I_e + I_0)·P20      (computed always, kept if free)
    /// y  ← free ? y' : y;            r ← free ? r : r − 1
    /// I_ex ← I_ex·P11ex + S_ex;      I_in ← I_in·P11in + S_in
    /// spike = y ≥ θ − E_L;           r ← spike ? t_ref/h : r;      y ← spike ? V_reset − E_L : y
    /// ```
    ///
    /// Each lane performs exactly the IEEE operations of [`step_fields`] in the same order (the
    /// value computed while refractory is discarded by a select, never used).
    #[inline(always)]
    fn update<const SCALAR: bool>(&self, a: &mut IafArrays, lo: usize, hi: usize, cur: &[f64], s_in: &[f64], stride: usize, fired: &mut [u8]) -> bool {
        // The propagators as values: read through `self` inside the `r = 0` select, they were
        // fetched with masked gathers on AVX-512.
        let p = self.prop;
        let inputs = a.c.lane_inputs(lo, hi, cur, s_in, stride);
        let state = [&mut a.y[lo..hi], &mut a.i_ex[lo..hi], &mut a.i_in[lo..hi], &mut a.r[lo..hi]];
        super::lanes::pass::<SCALAR, 4, 7, _>(state, inputs, &mut fired[lo..hi], |s, x, l| {
            let [y, i_ex, i_in, r] = s;
            let [theta, reset, ref_steps, i_e, i0, s_ex, s_in] = x;
            lane(&p, theta[l], reset[l], ref_steps[l], i_e[l], &mut y[l], &mut i_ex[l], &mut i_in[l], &mut r[l], i0[l], s_ex[l], s_in[l])
        })
    }
}

/// The pass's formula on one neuron ([`IafPscExp::update`]); 1 on a spike.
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

crate::simd::multiversion! {
    /// [`IafPscExp::update`] over all neurons of `a` on the level `simd` (for tests and benches).
    pub fn update_on(m: &IafPscExp, a: &mut IafArrays, cur: &[f64], s_in: &[f64], fired: &mut [u8]) -> bool {
        scalar => { let n = a.y.len(); super::model::Model::update::<true>(m, a, 0, n, cur, s_in, n, fired) },
        vector => { let n = a.y.len(); super::model::Model::update::<false>(m, a, 0, n, cur, s_in, n, fired) },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: f64 = 0.1;

    fn maass() -> (Propagators, Consts) {
        let p = Propagators::new(30.0, 30000.0, 3.0, 6.0, H).unwrap();
        (p, Consts { theta: 15.0, reset: 13.5, ref_steps: 30, i_e: 0.0 })
    }

    /// Sub-threshold response to a current step: V(t) = R·I·(1 − exp(−t/τ_m)) exactly.
    #[test]
    fn current_step_follows_the_exponential_solution() {
        let (p, c) = maass();
        let mut st = State::default();
        let i = 10_000.0; // 10 nA through 1 MΩ: V∞ = 10 mV
        for k in 1..=3000 {
            assert!(!step(&p, &c, &mut st, i, 0.0, 0.0));
            let t = k as f64 * H;
            let exact = 10.0 * (1.0 - (-t / 30.0).exp());
            assert!((st.y - exact).abs() < 1e-11, "t {t}: {} vs {exact}", st.y);
        }
    }

    /// A PSC of amplitude A (decay τ_s) gives V(t) = A·τ_s·τ_m/(C(τ_m − τ_s))·(e^{−t/τ_m} − e^{−t/τ_s}),
    /// one step after its arrival.
    #[test]
    fn psc_response_is_the_difference_of_exponentials() {
        let (p, c) = maass();
        let mut st = State::default();
        let a = 30_000.0;
        step(&p, &c, &mut st, 0.0, a, 0.0);
        assert_eq!(st.y, 0.0, "the spike enters V one step later");
        for k in 1..=1000 {
            step(&p, &c, &mut st, 0.0, 0.0, 0.0);
            let t = k as f64 * H;
            let exact = a * 3.0 * 30.0 / (30000.0 * 27.0) * ((-t / 30.0).exp() - (-t / 3.0).exp());
            assert!((st.y - exact).abs() < 1e-10, "t {t}: {} vs {exact}", st.y);
        }
        // inhibitory channel: τ_s = 6 ms, negative
        let mut st = State::default();
        step(&p, &c, &mut st, 0.0, 0.0, -a);
        for k in 1..=500 {
            step(&p, &c, &mut st, 0.0, 0.0, 0.0);
            let t = k as f64 * H;
            let exact = -a * 6.0 * 30.0 / (30000.0 * 24.0) * ((-t / 30.0).exp() - (-t / 6.0).exp());
            assert!((st.y - exact).abs() < 1e-10);
        }
    }

    /// Threshold, reset and the refractory clamp: after a spike V stays at V_reset for exactly
    /// t_ref/h steps, then integrates again; the interspike interval under a constant current is
    /// t_ref + τ_m·ln((R·I − V_reset)/(R·I − θ)), rounded up to the grid.
    #[test]
    fn refractory_period_and_interspike_interval() {
        let (p, c) = maass();
        let mut st = State { y: 13.5, ..State::default() };
        let i = 20_000.0; // V∞ = 20 mV
        let mut spikes = vec![];
        for m in 0..20_000u64 {
            let y_before = st.y;
            let r_before = st.r;
            if step(&p, &c, &mut st, i, 0.0, 0.0) {
                spikes.push(m);
            } else if r_before > 0 {
                assert_eq!(st.y, y_before, "clamped while refractory");
            }
        }
        let free = 30.0 * ((20.0f64 - 13.5) / (20.0 - 15.0)).ln();
        let isi_steps = spikes.windows(2).map(|w| w[1] - w[0]).collect::<Vec<_>>();
        let want = 30 + (free / H).ceil() as u64;
        assert!(isi_steps.len() > 10);
        assert!(isi_steps.iter().all(|&d| d == want), "{isi_steps:?} vs {want}");
        // zero refractory period: no clamp
        let c0 = Consts { ref_steps: 0, ..c };
        let mut st = State { y: 14.99, ..State::default() };
        assert!(step(&p, &c0, &mut st, 100_000.0, 0.0, 0.0));
        assert!(!step(&p, &c0, &mut st, 0.0, 0.0, 0.0));
        assert!(st.y < 13.5, "integrates right after the reset");
    }

    /// NEST's series agrees with the C library's expm1 to an ulp or two, and is not always the
    /// same double (the replay needs NEST's): the paper's τ_in = 6 ms propagator differs.
    #[test]
    fn nest_expm1_is_the_series() {
        for x in [1e-10, -3e-3, 2.5e-3, 0.3, -0.6, 0.7, 1.0, -2.0] {
            let (a, b) = (nest_expm1(x), f64::exp_m1(x));
            assert!((a - b).abs() <= 4.0 * f64::EPSILON * b.abs(), "{x}: {a} vs {b}");
        }
        assert_eq!(nest_expm1(0.0), 0.0);
        let x = 0.1 * ((30.0 - 6.0) / (6.0 * 30.0));
        assert_ne!(nest_expm1(x).to_bits(), x.exp_m1().to_bits());
    }

    /// The f–I curve of one neuron against NEST 3.10 (scripts/peers/nest_lif_fi.py): spike count in
    /// 1000 ms and the first three spike stamps, for six currents and both refractory periods.
    #[test]
    fn f_i_curve_matches_nest() {
        #[rustfmt::skip]
        let nest: [(f64, f64, usize, &[u64]); 12] = [
            (3.0, 15000.0, 0, &[]), (3.0, 15500.0, 22, &[416, 862, 1308]), (3.0, 17000.0, 50, &[168, 366, 564]),
            (3.0, 20000.0, 92, &[79, 188, 297]), (3.0, 30000.0, 170, &[29, 88, 147]), (3.0, 60000.0, 250, &[10, 50, 90]),
            (2.0, 15000.0, 0, &[]), (2.0, 15500.0, 22, &[416, 852, 1288]), (2.0, 17000.0, 53, &[168, 356, 544]),
            (2.0, 20000.0, 101, &[79, 178, 277]), (2.0, 30000.0, 204, &[29, 78, 127]), (2.0, 60000.0, 334, &[10, 40, 70]),
        ];
        let p = Propagators::new(30.0, 30000.0, 3.0, 6.0, H).unwrap();
        for (t_ref, i_e, count, first) in nest {
            let c = Consts { theta: 15.0, reset: 13.5, ref_steps: (t_ref / H).round() as u32, i_e };
            let mut st = State { y: 13.5, ..State::default() };
            let stamps: Vec<u64> = (0..10_000u64).filter_map(|m| step(&p, &c, &mut st, 0.0, 0.0, 0.0).then_some(m + 1)).collect();
            assert_eq!(stamps.len(), count, "t_ref {t_ref}, I_e {i_e}");
            assert_eq!(&stamps[..first.len()], first, "t_ref {t_ref}, I_e {i_e}");
        }
    }

    #[test]
    fn equal_time_constants_use_the_singular_limit() {
        let v = p21(30.0, 30.0, 30000.0, H);
        let want = H / 30000.0 * (-H / 30.0).exp();
        assert!((v - want).abs() < 1e-18);
        let near = p21(29.999999, 30.0, 30000.0, H);
        assert!((near - want).abs() / want < 1e-6);
    }

    /// Every level's pass equals the one-neuron step bit for bit, on states that cover free,
    /// refractory, firing and sub-threshold neurons and both refractory periods.
    #[test]
    fn every_level_equals_the_one_neuron_step() {
        use crate::simd::Simd;
        use rand::{RngExt, SeedableRng};
        let model = IafPscExp::new(30.0, 30000.0, 3.0, 6.0, 0.1).unwrap();
        let p = model.prop;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let n = 37; // not a multiple of any vector width
        let consts: Vec<Consts> = (0..n)
            .map(|k| Consts { theta: 15.0, reset: 13.5, ref_steps: if k % 5 == 0 { 20 } else { 30 }, i_e: rng.random_range(13_000.0..16_000.0) })
            .collect();
        let v0: Vec<f64> = (0..n).map(|_| rng.random_range(13.5..15.0)).collect();
        for simd in Simd::available() {
            let mut st = IafArrays::new(&consts, &v0);
            let mut fired = vec![0u8; n];
            let mut reference: Vec<(f64, f64, f64, u32)> = v0.iter().map(|&y| (y, 0.0, 0.0, 0)).collect();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
            let mut spikes = 0;
            for _ in 0..3000 {
                let i0: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..3000.0)).collect();
                let sx: Vec<f64> = (0..n).map(|_| if rng.random_bool(0.05) { rng.random_range(0.0..40_000.0) } else { 0.0 }).collect();
                let si: Vec<f64> = (0..n).map(|_| if rng.random_bool(0.03) { -rng.random_range(0.0..40_000.0) } else { 0.0 }).collect();
                let s_in: Vec<f64> = sx.iter().chain(&si).copied().collect();
                let any = update_on(simd, &model, &mut st, &i0, &s_in, &mut fired);
                let mut want_any = false;
                for k in 0..n {
                    let (y, ie, ii, r) = &mut reference[k];
                    let f = step_fields(&p, &consts[k], y, ie, ii, r, i0[k], sx[k], si[k]);
                    want_any |= f;
                    spikes += f as u32;
                    assert_eq!(fired[k] == 1, f, "{}: neuron {k} spike", simd.name());
                    assert_eq!((st.y[k].to_bits(), st.i_ex[k].to_bits(), st.i_in[k].to_bits(), st.r[k]), (y.to_bits(), ie.to_bits(), ii.to_bits(), *r as f64), "{}: neuron {k}", simd.name());
                }
                assert_eq!(any, want_any);
            }
            assert!(spikes > 100, "the test drives neurons through threshold and refractoriness ({spikes} spikes)");
        }
    }
}
