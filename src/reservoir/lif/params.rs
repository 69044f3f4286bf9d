//! `LifParams`: the liquid of Maass, Natschläger & Markram (2002), appendix "Details of the
//! computer simulation", as flat keys with the paper's values as defaults (docs/models.md §6).
//! Units: ms, mV, nA for the paper's amplitudes (A, I_b; converted to NEST's pA when built),
//! MΩ, s for the paper's D and F (converted to τ_rec, τ_fac in ms). Where the paper leaves a
//! choice open, the reading is a named parameter (docs/models.md §6.3).

use crate::error::{Error, Result};
use crate::validate;

/// The top of the spiking models' current encoding ([0, 50] pA), where the Poisson rate
/// reaches `rate_max_hz`.
pub const ENCODED_TOP_PA: f64 = 50.0;

/// What the state handed to the readout is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LifState {
    /// Each neuron's spike train filtered with exp(−t/τ) (the paper's readout, τ = 30 ms),
    /// summed over the window W before each readout.
    #[default]
    Filtered,
    /// Each neuron's membrane potential V_m (mV) at the readout.
    Vm,
}

/// How the encoded torques enter the liquid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LifInput {
    /// Injected currents: channel c holds w × X[k, c] (pA) during sample k (the paper's analog
    /// input).
    #[default]
    Current,
    /// Poisson spike trains, one per channel, whose rate follows the encoded torque (the
    /// paper's spike-train input), into static synapses of amplitude `poisson_a_exc` /
    /// `poisson_a_inh` (nA).
    Poisson,
}

/// The neuron model of the column (NEST 3.10 models on the one engine, [`crate::snn::model`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LifNeuron {
    /// `iaf_psc_exp`: exponential PSCs of amplitude A decaying with τ_syn (the paper's
    /// "exponentially decaying" currents).
    #[default]
    IafPscExp,
    /// `iaf_psc_alpha`: alpha-shaped PSCs A·(t/τ_syn)·e^{1 − t/τ_syn} of the same peak A (hence
    /// e ≈ 2.72 times the charge of the exponential PSC of the same A), every other constant
    /// unchanged.
    IafPscAlpha,
}

/// One class's Markram–Tsodyks means (U, D in s, F in s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stp {
    /// U (utilisation).
    pub u: f64,
    /// D (s): recovery from depression.
    pub d: f64,
    /// F (s): recovery from facilitation.
    pub f: f64,
}

/// Every parameter of the liquid. Defaults: the paper's column.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LifParams {
    /// Grid columns along x. Default 15 (the 15 × 3 × 3 column); range [1, 100].
    pub grid_x: usize,
    /// Grid size along y. Default 3; range [1, 100].
    pub grid_y: usize,
    /// Grid size along z. Default 3; range [1, 100].
    pub grid_z: usize,
    /// Fraction of inhibitory neurons (chosen at random). Default 0.2; range [0, 1].
    pub frac_inh: f64,
    /// λ of the connection probability C·exp(−(D(a,b)/λ)²), grid units. Default 2; range (0, 100].
    pub lambda: f64,
    /// C for E → E. Default 0.3; range [0, 1].
    pub c_ee: f64,
    /// C for E → I. Default 0.2; range [0, 1].
    pub c_ei: f64,
    /// C for I → E. Default 0.4; range [0, 1].
    pub c_ie: f64,
    /// C for I → I. Default 0.1; range [0, 1].
    pub c_ii: f64,
    /// Mean synaptic amplitude A for E → E (nA). Default 30; range [0, 1000].
    pub a_ee: f64,
    /// A for E → I (nA). Default 60; range [0, 1000].
    pub a_ei: f64,
    /// A for I → E (nA, negative). Default −19; range [−1000, 0].
    pub a_ie: f64,
    /// A for I → I (nA, negative). Default −19; range [−1000, 0].
    pub a_ii: f64,
    /// Common factor on every A (for the search). Default 1; range [0, 100].
    pub w_scale: f64,
    /// Coefficient of variation of A (gamma-distributed, the paper's "SD 100 % of the mean";
    /// 0 = fixed). Default 1; range [0, 10].
    pub a_cv: f64,
    /// U, D (s), F (s) means for E → E. Defaults 0.5, 1.1, 0.05.
    pub u_ee: f64,
    /// D for E → E (s).
    pub d_ee: f64,
    /// F for E → E (s).
    pub f_ee: f64,
    /// U for E → I. Default 0.05.
    pub u_ei: f64,
    /// D for E → I (s). Default 0.125.
    pub d_ei: f64,
    /// F for E → I (s). Default 1.2.
    pub f_ei: f64,
    /// U for I → E. Default 0.25.
    pub u_ie: f64,
    /// D for I → E (s). Default 0.7.
    pub d_ie: f64,
    /// F for I → E (s). Default 0.02.
    pub f_ie: f64,
    /// U for I → I. Default 0.32.
    pub u_ii: f64,
    /// D for I → I (s). Default 0.144.
    pub d_ii: f64,
    /// F for I → I (s). Default 0.06.
    pub f_ii: f64,
    /// SD of U, D, F as a fraction of the mean (Gaussian; a draw ≤ 0, or U > 1, is replaced by a
    /// uniform draw in (0, 2·mean], capped at 1 for U). Default 0.5; range [0, 10].
    pub stp_sd: f64,
    /// Transmission delay E → E (ms). Default 1.5; range [0.1, 100].
    pub delay_ee_ms: f64,
    /// Delay of the other classes (ms). Default 0.8; range [0.1, 100].
    pub delay_other_ms: f64,
    /// Membrane time constant τ_m (ms). Default 30; range (0, 1000].
    pub tau_m_ms: f64,
    /// Input resistance R (MΩ); C_m = τ_m/R. Default 1; range (0, 1000].
    pub r_m_mohm: f64,
    /// Threshold θ (mV above rest). Default 15.
    pub theta_mv: f64,
    /// Reset potential (mV above rest). Default 13.5; below θ.
    pub v_reset_mv: f64,
    /// Absolute refractory period of excitatory neurons (ms). Default 3; range [0, 100].
    pub t_ref_exc_ms: f64,
    /// Absolute refractory period of inhibitory neurons (ms). Default 2; range [0, 100].
    pub t_ref_inh_ms: f64,
    /// Decay of excitatory PSCs (ms). Default 3; range (0, 100], ≠ τ_m.
    pub tau_syn_exc_ms: f64,
    /// Decay of inhibitory PSCs (ms). Default 6; range (0, 100], ≠ τ_m.
    pub tau_syn_inh_ms: f64,
    /// Background current I_b (nA), as NEST's I_e. Default 13.5; range [−1000, 1000].
    pub i_b_na: f64,
    /// Initial V_m drawn from U[v_init_low, v_init_high) (mV). Defaults 13.5, 15.
    pub v_init_low: f64,
    /// Upper end of the initial V_m.
    pub v_init_high: f64,
    /// Probability that a neuron receives a given input channel (analog input, each channel
    /// into its own random subset). Default 0.3; range [0, 1].
    pub input_prob: f64,
    /// Weight of an input channel into an excitatory neuron: injected current = w × encoded
    /// value (pA). Default 30 (an encoded 25 pA gives 0.75 nA); range [0, 1e5].
    pub input_w_exc: f64,
    /// Same into an inhibitory neuron. Default 15 (the paper's 18 : 9 nA ratio of input
    /// synapses); range [0, 1e5].
    pub input_w_inh: f64,
    /// Generator → neuron delay (ms). Default 1; range [0.1, 100].
    pub input_delay_ms: f64,
    /// Input form: `current` (default) or `poisson`.
    pub input: LifInput,
    /// Neuron model: `iaf_psc_exp` (default, the paper's) or `iaf_psc_alpha`.
    pub neuron: LifNeuron,
    /// Poisson input: rate (Hz) of a channel whose encoded value is at the bottom of the
    /// encoding (0 pA). Default 0; range [0, rate_max_hz].
    pub rate_min_hz: f64,
    /// Poisson input: rate (Hz) at the top of the encoding (50 pA); values outside [0, 50] pA
    /// are clamped. Default 200; range [rate_min_hz, 10000] (at most one spike per 0.1 ms step).
    pub rate_max_hz: f64,
    /// Poisson input: amplitude of an input synapse onto an excitatory neuron (nA). Default 18
    /// (the paper's A for input synapses onto E); range [0, 1000].
    pub poisson_a_exc: f64,
    /// Poisson input: amplitude onto an inhibitory neuron (nA). Default 9 (the paper's A for
    /// input synapses onto I); range [0, 1000].
    pub poisson_a_inh: f64,
    /// Onset of the first sample (ms). Default 1.
    pub t0_ms: f64,
    /// Duration of one sample (ms): sample k's currents hold from t0 + k·interval. Default 50.
    pub interval_ms: f64,
    /// Readout of sample k at t0 + (k+1)·interval + this (ms): the state sees sample k and
    /// not yet k+1 when this ≤ input_delay_ms. Default 1.
    pub readout_delay_ms: f64,
    /// State: `filtered` (default) or `vm`.
    pub state: LifState,
    /// τ of the filtered spike trains (ms). Default 30; range (0, 1000].
    pub state_tau_ms: f64,
    /// Window W of the filtered state (ms): spikes older than W are dropped. Default 200
    /// (exp(−200/30) ≈ 0.13 % left); range [0.1, 10000].
    pub state_window_ms: f64,
    /// Leading samples not used to train the readout. Default 4.
    pub washout: usize,
}

impl Default for LifParams {
    fn default() -> Self {
        LifParams {
            grid_x: 15,
            grid_y: 3,
            grid_z: 3,
            frac_inh: 0.2,
            lambda: 2.0,
            c_ee: 0.3,
            c_ei: 0.2,
            c_ie: 0.4,
            c_ii: 0.1,
            a_ee: 30.0,
            a_ei: 60.0,
            a_ie: -19.0,
            a_ii: -19.0,
            w_scale: 1.0,
            a_cv: 1.0,
            u_ee: 0.5,
            d_ee: 1.1,
            f_ee: 0.05,
            u_ei: 0.05,
            d_ei: 0.125,
            f_ei: 1.2,
            u_ie: 0.25,
            d_ie: 0.7,
            f_ie: 0.02,
            u_ii: 0.32,
            d_ii: 0.144,
            f_ii: 0.06,
            stp_sd: 0.5,
            delay_ee_ms: 1.5,
            delay_other_ms: 0.8,
            tau_m_ms: 30.0,
            r_m_mohm: 1.0,
            theta_mv: 15.0,
            v_reset_mv: 13.5,
            t_ref_exc_ms: 3.0,
            t_ref_inh_ms: 2.0,
            tau_syn_exc_ms: 3.0,
            tau_syn_inh_ms: 6.0,
            i_b_na: 13.5,
            v_init_low: 13.5,
            v_init_high: 15.0,
            input_prob: 0.3,
            input_w_exc: 30.0,
            input_w_inh: 15.0,
            input_delay_ms: 1.0,
            input: LifInput::Current,
            neuron: LifNeuron::IafPscExp,
            rate_min_hz: 0.0,
            rate_max_hz: 200.0,
            poisson_a_exc: 18.0,
            poisson_a_inh: 9.0,
            t0_ms: 1.0,
            interval_ms: 50.0,
            readout_delay_ms: 1.0,
            state: LifState::Filtered,
            state_tau_ms: 30.0,
            state_window_ms: 200.0,
            washout: 4,
        }
    }
}

impl LifParams {
    /// Number of neurons (grid_x · grid_y · grid_z).
    pub fn neurons(&self) -> usize {
        self.grid_x * self.grid_y * self.grid_z
    }

    /// Number of inhibitory neurons: round(frac_inh · N).
    pub fn n_inh(&self) -> usize {
        ((self.frac_inh * self.neurons() as f64).round() as usize).min(self.neurons())
    }

    /// C of class (pre inhibitory?, post inhibitory?).
    pub fn c(&self, pre_inh: bool, post_inh: bool) -> f64 {
        match (pre_inh, post_inh) {
            (false, false) => self.c_ee,
            (false, true) => self.c_ei,
            (true, false) => self.c_ie,
            (true, true) => self.c_ii,
        }
    }

    /// Mean amplitude A (pA, w_scale applied) of a class.
    pub fn a_pa(&self, pre_inh: bool, post_inh: bool) -> f64 {
        let a = match (pre_inh, post_inh) {
            (false, false) => self.a_ee,
            (false, true) => self.a_ei,
            (true, false) => self.a_ie,
            (true, true) => self.a_ii,
        };
        1000.0 * a * self.w_scale
    }

    /// U, D, F means of a class.
    pub fn stp(&self, pre_inh: bool, post_inh: bool) -> Stp {
        match (pre_inh, post_inh) {
            (false, false) => Stp { u: self.u_ee, d: self.d_ee, f: self.f_ee },
            (false, true) => Stp { u: self.u_ei, d: self.d_ei, f: self.f_ei },
            (true, false) => Stp { u: self.u_ie, d: self.d_ie, f: self.f_ie },
            (true, true) => Stp { u: self.u_ii, d: self.d_ii, f: self.f_ii },
        }
    }

    /// Delay (ms) of a class.
    pub fn delay_ms(&self, pre_inh: bool, post_inh: bool) -> f64 {
        if !pre_inh && !post_inh { self.delay_ee_ms } else { self.delay_other_ms }
    }

    /// Poisson input: the rate (Hz) of a channel with encoded value `x` (pA):
    /// rate_min + (rate_max − rate_min)·clamp(x / 50, 0, 1).
    pub fn rate_hz(&self, x: f64) -> f64 {
        self.rate_min_hz + (self.rate_max_hz - self.rate_min_hz) * (x / ENCODED_TOP_PA).clamp(0.0, 1.0)
    }

    /// C_m in pF: τ_m (ms) / R (MΩ) = nF, × 1000.
    pub fn c_m_pf(&self) -> f64 {
        1000.0 * self.tau_m_ms / self.r_m_mohm
    }

    /// Range checks; errors name the key and its range.
    pub fn validate(&self) -> Result<()> {
        validate::count("lif.grid_x", self.grid_x, 1, 100)?;
        validate::count("lif.grid_y", self.grid_y, 1, 100)?;
        validate::count("lif.grid_z", self.grid_z, 1, 100)?;
        validate::count("lif neurons (grid_x·grid_y·grid_z)", self.neurons(), 1, 20_000)?;
        validate::in_range("lif.frac_inh", self.frac_inh, 0.0, 1.0)?;
        validate::in_range("lif.lambda", self.lambda, 1e-6, 100.0)?;
        for (k, v) in [("c_ee", self.c_ee), ("c_ei", self.c_ei), ("c_ie", self.c_ie), ("c_ii", self.c_ii), ("input_prob", self.input_prob)] {
            validate::in_range(&format!("lif.{k}"), v, 0.0, 1.0)?;
        }
        validate::in_range("lif.a_ee", self.a_ee, 0.0, 1000.0)?;
        validate::in_range("lif.a_ei", self.a_ei, 0.0, 1000.0)?;
        validate::in_range("lif.a_ie", self.a_ie, -1000.0, 0.0)?;
        validate::in_range("lif.a_ii", self.a_ii, -1000.0, 0.0)?;
        validate::in_range("lif.w_scale", self.w_scale, 0.0, 100.0)?;
        validate::in_range("lif.a_cv", self.a_cv, 0.0, 10.0)?;
        for (k, v) in [("u_ee", self.u_ee), ("u_ei", self.u_ei), ("u_ie", self.u_ie), ("u_ii", self.u_ii)] {
            validate::in_range(&format!("lif.{k}"), v, 1e-6, 1.0)?;
        }
        for (k, v) in [("d_ee", self.d_ee), ("d_ei", self.d_ei), ("d_ie", self.d_ie), ("d_ii", self.d_ii)] {
            validate::in_range(&format!("lif.{k}"), v, 1e-6, 100.0)?;
        }
        for (k, v) in [("f_ee", self.f_ee), ("f_ei", self.f_ei), ("f_ie", self.f_ie), ("f_ii", self.f_ii)] {
            validate::in_range(&format!("lif.{k}"), v, 1e-6, 100.0)?;
        }
        validate::in_range("lif.stp_sd", self.stp_sd, 0.0, 10.0)?;
        validate::in_range("lif.delay_ee_ms", self.delay_ee_ms, 0.1, 100.0)?;
        validate::in_range("lif.delay_other_ms", self.delay_other_ms, 0.1, 100.0)?;
        validate::in_range("lif.tau_m_ms", self.tau_m_ms, 1e-3, 1000.0)?;
        validate::in_range("lif.r_m_mohm", self.r_m_mohm, 1e-3, 1000.0)?;
        validate::in_range("lif.theta_mv", self.theta_mv, -100.0, 100.0)?;
        if !(self.v_reset_mv < self.theta_mv) || !self.v_reset_mv.is_finite() {
            return Err(Error::param("lif.v_reset_mv", self.v_reset_mv, &format!("a value below theta_mv = {}", self.theta_mv)));
        }
        validate::in_range("lif.t_ref_exc_ms", self.t_ref_exc_ms, 0.0, 100.0)?;
        validate::in_range("lif.t_ref_inh_ms", self.t_ref_inh_ms, 0.0, 100.0)?;
        validate::in_range("lif.tau_syn_exc_ms", self.tau_syn_exc_ms, 1e-3, 100.0)?;
        validate::in_range("lif.tau_syn_inh_ms", self.tau_syn_inh_ms, 1e-3, 100.0)?;
        for (k, v) in [("tau_syn_exc_ms", self.tau_syn_exc_ms), ("tau_syn_inh_ms", self.tau_syn_inh_ms)] {
            if v == self.tau_m_ms {
                return Err(Error::param(&format!("lif.{k}"), v, "a value ≠ tau_m_ms (NEST's iaf_psc_exp singular case is not replayed)"));
            }
        }
        validate::in_range("lif.i_b_na", self.i_b_na, -1000.0, 1000.0)?;
        validate::in_range("lif.v_init_low", self.v_init_low, -100.0, 100.0)?;
        validate::in_range("lif.v_init_high", self.v_init_high, self.v_init_low, 100.0)?;
        validate::in_range("lif.input_w_exc", self.input_w_exc, 0.0, 1e5)?;
        validate::in_range("lif.input_w_inh", self.input_w_inh, 0.0, 1e5)?;
        validate::in_range("lif.input_delay_ms", self.input_delay_ms, 0.1, 100.0)?;
        validate::in_range("lif.rate_max_hz", self.rate_max_hz, 0.0, 10_000.0)?;
        validate::in_range("lif.rate_min_hz", self.rate_min_hz, 0.0, self.rate_max_hz)?;
        validate::in_range("lif.poisson_a_exc", self.poisson_a_exc, 0.0, 1000.0)?;
        validate::in_range("lif.poisson_a_inh", self.poisson_a_inh, 0.0, 1000.0)?;
        validate::in_range("lif.t0_ms", self.t0_ms, 0.1, 1e4)?;
        validate::in_range("lif.interval_ms", self.interval_ms, 0.1, 1e4)?;
        validate::in_range("lif.readout_delay_ms", self.readout_delay_ms, 0.1, self.input_delay_ms)?;
        validate::in_range("lif.state_tau_ms", self.state_tau_ms, 1e-3, 1000.0)?;
        validate::in_range("lif.state_window_ms", self.state_window_ms, 0.1, 1e4)?;
        validate::count("lif.washout", self.washout, 0, 1_000_000)?;
        Ok(())
    }
}
