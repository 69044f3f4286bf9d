//! `LsmParams`: every parameter of the paper's LSM with the reference default
//! (docs/models.md §2), every ambiguity of §2.5 as a named option, and the knobs a search
//! tunes. Flat keys, so `--set noise_rate_hz=50` works. Times in ms, rates in Hz, weights in mV
//! (jumps of V_m), currents in pA.

use crate::error::{Error, Result};
use crate::validate;
use crate::snn::draw::Dist;
use crate::snn::izhikevich::{IzhParams, UInit};

/// docs/models.md §2.5 "input delays ν=10, σ=5": which symbol is the mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InputDelayReading {
    /// The paper's own definition (ν = std, σ = mean): mean 5 ms, std 10 ms (reference default).
    #[default]
    Mean5Std10,
    /// The usual reading: mean 10 ms, std 5 ms.
    Mean10Std5,
}

/// docs/models.md §2.5 "liquid weights Gaussian, ν=50, σ=0.7·|ν|": the mean J of each class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LiquidWeights {
    /// IGITUGraz per class: EE 50, EI 250, IE −200, II −200 (reference default).
    #[default]
    Igitugraz,
    /// ±50 by the sign of the source (E +50, I −50).
    SignedFifty,
    /// +50 for every class.
    AllFifty,
}

/// docs/models.md §2.5 stimulus: what the generators do in the 10 ms after the 50 ms stimulus.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Gap {
    /// 0 pA (reference default).
    #[default]
    Zero,
    /// Keep the pattern's value for the whole interval.
    Hold,
}

/// docs/models.md §2.5 state: the window sum (IGITUGraz) or the paper's eq. (5) last-spike trace.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StateKind {
    /// Σ exp(−(r − s)/τ) over spikes s in (r − W, r) (reference default).
    #[default]
    WindowSum,
    /// exp(−(r − s*)/τ) with s* ≤ r the last spike (eq. 5).
    LastSpike,
}

/// docs/models.md §2.5 "fixed out-degree … of the neuron targets": which neurons the encoders reach.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InputTargets {
    /// The excitatory neurons (IGITUGraz input nodes; reference default).
    #[default]
    Exc,
    /// Every liquid neuron (E and I).
    All,
}

/// Initial state of the tsodyks synapses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StpInit {
    /// IGITUGraz u0/x0 (nearly depleted, §2.4 table; reference default).
    #[default]
    Depleted,
    /// Fresh synapses: u = 0, x = 1.
    Fresh,
}

/// The paper's LSM. Defaults are the reference's (docs/models.md §2.5 table).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LsmParams {
    /// Excitatory liquid neurons. Default 14; range [1, 100000].
    pub n_exc: usize,
    /// Inhibitory liquid neurons. Default 4; range [0, 100000].
    pub n_inh: usize,

    /// Izhikevich a (all neurons). Default 0.02; (0, 1].
    pub izh_a: f64,
    /// Izhikevich b. Default 0.2; [−10, 10].
    pub izh_b: f64,
    /// Izhikevich c (mV). Default −65.
    pub izh_c: f64,
    /// Izhikevich d (mV). Default 2 (paper).
    pub izh_d: f64,
    /// Initial U_m: `nest3` (−13, default) or `nest2` (0).
    pub u_init: UInit,

    /// First pattern onset t0 (ms, on the 0.1 ms grid, > 0). Default 0.1.
    pub t0_ms: f64,
    /// Pattern interval (ms). Default 60; [0.2, 10000].
    pub stim_interval_ms: f64,
    /// Stimulus length (ms). Default 50; (0, stim_interval_ms].
    pub stim_length_ms: f64,
    /// Readout delay after the stimulus (ms). Default 10; the readout of pattern k is at
    /// onset_k + length + delay (= the next onset with the defaults); [0, 10000].
    pub readout_delay_ms: f64,
    /// After the stimulus: `zero` (default) or `hold`.
    pub gap: Gap,
    /// Generator → encoder delay (ms). Default 1.0 (NEST's static_synapse default); [0.1, 100].
    pub gen_delay_ms: f64,

    /// Which neurons the encoders reach: `exc` (default) or `all`.
    pub input_targets: InputTargets,
    /// Encoder out-degree; 0 = int(0.1 · number of targets), at least 1 (default 0 → 1 for 14).
    pub input_outdegree: usize,
    /// Input weights U[low, high) (mV). Default 125.
    pub input_w_low: f64,
    /// Default 375; ≥ input_w_low.
    pub input_w_high: f64,
    /// §2.5 input delay reading: `mean5_std10` (default) or `mean10_std5`.
    pub input_delay_reading: InputDelayReading,
    /// Overrides the reading's mean (ms) when ≥ 0. Default −1 (use the reading).
    pub input_delay_mean: f64,
    /// Overrides the reading's std (ms) when ≥ 0. Default −1 (use the reading).
    pub input_delay_std: f64,
    /// Input delay redraw bounds (ms). Default 3.
    pub input_delay_low: f64,
    /// Default 200.
    pub input_delay_high: f64,

    /// §2.5 liquid weight reading: `igitugraz` (default), `signed_fifty`, `all_fifty`.
    pub liquid_weights: LiquidWeights,
    /// Relative std of the liquid weights (σ = rel · |J|). Default 0.7; [0, 10].
    pub w_rel_std: f64,
    /// Scale of J_EE. Default 1; [0, 1000].
    pub w_scale_ee: f64,
    /// Scale of J_EI (E → I). Default 1.
    pub w_scale_ei: f64,
    /// Scale of J_IE (I → E). Default 1.
    pub w_scale_ie: f64,
    /// Scale of J_II. Default 1.
    pub w_scale_ii: f64,
    /// In-degrees (fixed_indegree K) of E → E. Default 2; [0, 10000].
    pub indegree_ee: usize,
    /// E → I. Default 2.
    pub indegree_ei: usize,
    /// I → E. Default 1.
    pub indegree_ie: usize,
    /// I → I. Default 1.
    pub indegree_ii: usize,
    /// Tsodyks initial state: `depleted` (IGITUGraz u0/x0, default) or `fresh`.
    pub stp_init: StpInit,
    /// Liquid delay normal mean (ms). Default 10.
    pub liquid_delay_mean: f64,
    /// Default 20.
    pub liquid_delay_std: f64,
    /// Default 3.
    pub liquid_delay_low: f64,
    /// Default 200.
    pub liquid_delay_high: f64,

    /// Poisson noise rate per liquid neuron (Hz). Default 25; [0, 10000].
    pub noise_rate_hz: f64,
    /// Noise weight normal mean (mV, unclipped). Default 1.
    pub noise_w_mean: f64,
    /// Noise weight std. Default 0.7; ≥ 0.
    pub noise_w_std: f64,
    /// Noise delay mean (ms). Default 10.
    pub noise_delay_mean: f64,
    /// Default 20.
    pub noise_delay_std: f64,
    /// Default 3.
    pub noise_delay_low: f64,
    /// Default 200.
    pub noise_delay_high: f64,

    /// Readout state: `window_sum` (default) or `last_spike` (eq. 5).
    pub state: StateKind,
    /// State decay τ (ms). Default 20; (0, 10000].
    pub state_tau_ms: f64,
    /// Window W (ms) of the window sum. Default 60 (= 3τ); [0.1, 10000].
    pub state_window_ms: f64,
    /// Also read out the inhibitory neurons. Default false (IGITUGraz records E only).
    pub readout_inh: bool,
    /// Leading patterns dropped from readout training (IGITUGraz drops 5). Default 5.
    pub washout: usize,
}

impl Default for LsmParams {
    fn default() -> Self {
        LsmParams {
            n_exc: 14,
            n_inh: 4,
            izh_a: 0.02,
            izh_b: 0.2,
            izh_c: -65.0,
            izh_d: 2.0,
            u_init: UInit::Nest3,
            t0_ms: 0.1,
            stim_interval_ms: 60.0,
            stim_length_ms: 50.0,
            readout_delay_ms: 10.0,
            gap: Gap::Zero,
            gen_delay_ms: 1.0,
            input_targets: InputTargets::Exc,
            input_outdegree: 0,
            input_w_low: 125.0,
            input_w_high: 375.0,
            input_delay_reading: InputDelayReading::Mean5Std10,
            input_delay_mean: -1.0,
            input_delay_std: -1.0,
            input_delay_low: 3.0,
            input_delay_high: 200.0,
            liquid_weights: LiquidWeights::Igitugraz,
            w_rel_std: 0.7,
            w_scale_ee: 1.0,
            w_scale_ei: 1.0,
            w_scale_ie: 1.0,
            w_scale_ii: 1.0,
            indegree_ee: 2,
            indegree_ei: 2,
            indegree_ie: 1,
            indegree_ii: 1,
            stp_init: StpInit::Depleted,
            liquid_delay_mean: 10.0,
            liquid_delay_std: 20.0,
            liquid_delay_low: 3.0,
            liquid_delay_high: 200.0,
            noise_rate_hz: 25.0,
            noise_w_mean: 1.0,
            noise_w_std: 0.7,
            noise_delay_mean: 10.0,
            noise_delay_std: 20.0,
            noise_delay_low: 3.0,
            noise_delay_high: 200.0,
            state: StateKind::WindowSum,
            state_tau_ms: 20.0,
            state_window_ms: 60.0,
            readout_inh: false,
            washout: 5,
        }
    }
}

fn on_grid(name: &str, v: f64, lo: f64, hi: f64) -> Result<()> {
    validate::in_range(name, v, lo, hi)?;
    if ((v / 0.1).round() * 0.1 - v).abs() > 1e-9 {
        return Err(Error::param(name, v, "a multiple of the 0.1 ms resolution"));
    }
    Ok(())
}

fn delay(name: &str, mean: f64, std: f64, low: f64, high: f64) -> Result<Dist> {
    validate::in_range(&format!("{name}_mean"), mean, 0.0, 10_000.0)?;
    validate::in_range(&format!("{name}_std"), std, 0.0, 10_000.0)?;
    validate::in_range(&format!("{name}_low"), low, 0.1, 10_000.0)?;
    validate::in_range(&format!("{name}_high"), high, low, 10_000.0)?;
    let d = Dist::Redraw { mean, std, min: low, max: high };
    d.validate(&format!("{name} (mean, std, low, high)"))?;
    Ok(d)
}

impl LsmParams {
    /// Check every field; errors name the field and its range.
    pub fn validate(&self) -> Result<()> {
        validate::count("n_exc", self.n_exc, 1, 100_000)?;
        validate::count("n_inh", self.n_inh, 0, 100_000)?;
        self.izh().validate()?;
        on_grid("t0_ms", self.t0_ms, 0.1, 10_000.0)?;
        on_grid("stim_interval_ms", self.stim_interval_ms, 0.2, 10_000.0)?;
        on_grid("stim_length_ms", self.stim_length_ms, 0.1, self.stim_interval_ms)?;
        on_grid("readout_delay_ms", self.readout_delay_ms, 0.0, 10_000.0)?;
        on_grid("gen_delay_ms", self.gen_delay_ms, 0.1, 100.0)?;
        validate::count("input_outdegree", self.input_outdegree, 0, self.n_targets().max(1) * 100)?;
        validate::in_range("input_w_low", self.input_w_low, -1e4, 1e4)?;
        validate::in_range("input_w_high", self.input_w_high, self.input_w_low, 1e4)?;
        self.input_delay()?;
        validate::in_range("w_rel_std", self.w_rel_std, 0.0, 10.0)?;
        for (n, v) in [("w_scale_ee", self.w_scale_ee), ("w_scale_ei", self.w_scale_ei), ("w_scale_ie", self.w_scale_ie), ("w_scale_ii", self.w_scale_ii)] {
            validate::in_range(n, v, 0.0, 1000.0)?;
        }
        for (n, v) in [("indegree_ee", self.indegree_ee), ("indegree_ei", self.indegree_ei), ("indegree_ie", self.indegree_ie), ("indegree_ii", self.indegree_ii)] {
            validate::count(n, v, 0, 10_000)?;
        }
        // With n_inh = 0 the I-sourced rules have no sources and are skipped (not an error).
        self.liquid_delay()?;
        validate::in_range("noise_rate_hz", self.noise_rate_hz, 0.0, 10_000.0)?;
        validate::in_range("noise_w_mean", self.noise_w_mean, -1e4, 1e4)?;
        validate::in_range("noise_w_std", self.noise_w_std, 0.0, 1e4)?;
        self.noise_delay()?;
        validate::in_range("state_tau_ms", self.state_tau_ms, 1e-3, 10_000.0)?;
        on_grid("state_window_ms", self.state_window_ms, 0.1, 10_000.0)?;
        validate::count("washout", self.washout, 0, 1_000_000)?;
        Ok(())
    }

    /// The neuron parameters.
    pub fn izh(&self) -> IzhParams {
        IzhParams { a: self.izh_a, b: self.izh_b, c: self.izh_c, d: self.izh_d, ..IzhParams::default() }
    }

    /// Number of neurons the encoders may reach.
    pub fn n_targets(&self) -> usize {
        match self.input_targets {
            InputTargets::Exc => self.n_exc,
            InputTargets::All => self.n_exc + self.n_inh,
        }
    }

    /// The encoder out-degree: `input_outdegree`, or int(0.1·targets) (≥ 1) when 0.
    pub fn outdegree(&self) -> usize {
        if self.input_outdegree > 0 { self.input_outdegree } else { ((0.1 * self.n_targets() as f64) as usize).max(1) }
    }

    /// Input delay distribution (ms).
    pub fn input_delay(&self) -> Result<Dist> {
        let (m, s) = match self.input_delay_reading {
            InputDelayReading::Mean5Std10 => (5.0, 10.0),
            InputDelayReading::Mean10Std5 => (10.0, 5.0),
        };
        let m = if self.input_delay_mean >= 0.0 { self.input_delay_mean } else { m };
        let s = if self.input_delay_std >= 0.0 { self.input_delay_std } else { s };
        delay("input_delay", m, s, self.input_delay_low, self.input_delay_high)
    }

    /// Liquid delay distribution (ms).
    pub fn liquid_delay(&self) -> Result<Dist> {
        delay("liquid_delay", self.liquid_delay_mean, self.liquid_delay_std, self.liquid_delay_low, self.liquid_delay_high)
    }

    /// Noise delay distribution (ms).
    pub fn noise_delay(&self) -> Result<Dist> {
        delay("noise_delay", self.noise_delay_mean, self.noise_delay_std, self.noise_delay_low, self.noise_delay_high)
    }
}
