//! Estimated energy per estimate (one sample = one 50 ms GRF estimate), from the counted work of
//! a run (`Run::ops`, per sample) and published per-operation energies (docs/energy.md gives each
//! constant's source and what it leaves out):
//!
//! ```text
//! E = synaptic_events · E_syn + neuron_updates · E_upd          (spiking reservoir on Loihi)
//!   + multiply_adds · E_mac                                      (rate reservoir on a CPU/MCU)
//!   + 4 · (state_dim + 1) · E_mac                                (the linear readout, every model)
//! ```
//!
//! The formula is the same for every model (nothing here names a kind): a spiking model counts no
//! multiply-adds, a rate model no events or updates. The readout (4 legs × (state_dim + 1)
//! weights) is one multiply-add per readout weight and estimate. For a fixed reservoir these are
//! all its trainable parameters; a model that trains its own weights (the GRU) has more, whose
//! inference work is already in its multiply-adds.

use crate::results::ResultRow;

/// Loihi: energy per synaptic spike operation (minimum), pJ. Davies et al., IEEE Micro 38(1),
/// 2018, Table 2 (pre-silicon SDF/SPICE simulation of the 14 nm design; docs/energy.md says how
/// the value was checked).
pub const LOIHI_SYNOP_PJ: f64 = 23.6;
/// Loihi: energy per neuron update (inactive neuron, the common case), pJ. Same table; an active
/// (spiking) update is 81 pJ, so this is a lower bound.
pub const LOIHI_NEURON_UPDATE_PJ: f64 = 52.0;
/// One 32-bit floating-point multiply-add, pJ: 3.7 (fmul) + 0.9 (fadd), 45 nm, 0.9 V. Horowitz,
/// ISSCC 2014, "Computing's energy problem", Fig. 1.1.9. Arithmetic only (no memory access).
pub const FP32_MAC_PJ: f64 = 3.7 + 0.9;

/// What the energy column means, for REPORT.md.
pub const CAPTION: &str = "Energy per estimate (one sample): spiking reservoirs as on Loihi (23.6 pJ per synaptic event, 52 pJ per neuron update; Davies et al., IEEE Micro 2018), \
     rate reservoirs and every readout as 32-bit multiply-adds (4.6 pJ, 45 nm; Horowitz, ISSCC 2014), arithmetic only; sources and caveats in docs/energy.md.";

/// Energy per estimate in nJ from per-sample counts and the readout's trainable parameters.
pub fn per_estimate_nj(synaptic_events: f64, neuron_updates: f64, multiply_adds: f64, trainable_params: f64) -> f64 {
    (synaptic_events * LOIHI_SYNOP_PJ + neuron_updates * LOIHI_NEURON_UPDATE_PJ + (multiply_adds + trainable_params) * FP32_MAC_PJ) * 1e-3
}

/// [`per_estimate_nj`] of one result row (its counts over all samples it ran).
pub fn of_row(r: &ResultRow) -> f64 {
    let n = (r.n_train + r.n_val + r.n_test).max(1) as f64;
    // the GRF readout's weights (never more than the row's trainable parameters)
    let readout = (crate::data::channels::N_LEGS * (r.state_dim + 1)).min(r.trainable_params);
    per_estimate_nj(r.synaptic_events as f64 / n, r.neuron_updates as f64 / n, r.multiply_adds as f64 / n, readout as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_costs() {
        // 1000 synaptic events and 30 neurons × 600 steps per sample, 76 readout weights:
        // 1000·23.6 + 18000·52 + 76·4.6 pJ = 23600 + 936000 + 349.6 pJ = 959.9496 nJ
        assert!((per_estimate_nj(1000.0, 18000.0, 0.0, 76.0) - 959.9496).abs() < 1e-9);
        // an ESN of 100 units, 12 inputs: 100·(100 + 12) multiply-adds, 404 readout weights
        assert!((per_estimate_nj(0.0, 0.0, 11200.0, 404.0) - 11604.0 * 4.6e-3).abs() < 1e-9);
        assert_eq!(per_estimate_nj(0.0, 0.0, 0.0, 0.0), 0.0);
    }
}
