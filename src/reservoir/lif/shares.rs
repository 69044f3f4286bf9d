//! The liquid's input shares ([`crate::reservoir::InputShares`]) for the diagnostics: for every
//! neuron, the input from the excitatory liquid, the inhibitory liquid, the torque input and the
//! background current over one run.
//!
//! The liquid's synapses deliver currents, not membrane jumps, so every source is measured by
//! the jump its charge would make on the membrane without leak, Q/C_m (mV):
//!
//! ```text
//! PSC of weight w (pA), decay τ_s:         |w|·τ_s / C_m      (the liquid's and Poisson input synapses)
//! current I (pA) held for one step h:       |I|·h / C_m        (analog input, background I_b)
//! ```
//!
//! (an alpha PSC of peak w carries e·w·τ_s: [`crate::snn::model::Model::jump`]) with w the weight
//! actually delivered (a tsodyks synapse's w·Δy from its own state at the spike time), tallied
//! from the engine's own deliveries ([`crate::snn::input_tally`]): spikes of the last slice are
//! not delivered, an event counts if it lands inside the run (m + d < steps); an input current
//! counts over the steps it is used; the background over every step. The columns are, in order, `liquid E`,
//! `liquid I`, `input` (the `encoders` column of `diagnostics.csv`) and `background` (its
//! `noise` column).

use ndarray::ArrayView2;

use super::{build, Lif};
use crate::error::Result;
use crate::reservoir::InputShares;
use crate::snn::input_tally::InputTally;
use crate::snn::sim::Source;
use crate::snn::time::H;

/// Source groups, in column order.
pub const SOURCES: [&str; 4] = ["liquid E", "liquid I", "input", "background"];
const INPUT: usize = 2;

impl Lif {
    /// Input shares of every neuron over a run on `inputs` (encoded currents, pA).
    pub fn input_shares_of(&self, inputs: ArrayView2<f64>) -> Result<InputShares> {
        let net = &self.net;
        let n_steps = self.steps_for(inputs.nrows());
        let (mut amount, mut events) = build::on_network!(&net.net, nw => {
            let mut tally = InputTally::new(nw.model(), net.n, SOURCES.len(), n_steps, |s| match s {
                Source::Neuron(j) => net.inh[j as usize] as usize,
                Source::Train(_) => INPUT,
            });
            self.simulate_with(inputs, &mut tally)?;
            (tally.amount, tally.events)
        });
        let p = &self.params;
        let c_m = p.c_m_pf();
        if !net.spike_input {
            let (on, iv, _) = self.grid();
            for c in &net.currents {
                for (k, &x) in inputs.column(c.gen as usize).iter().enumerate() {
                    let from = (on + iv * k as u64 + c.delay as u64).min(n_steps);
                    let to = if k + 1 == inputs.nrows() { n_steps } else { (on + iv * (k as u64 + 1) + c.delay as u64).min(n_steps) };
                    let steps = to - from;
                    amount[c.target as usize][INPUT] += (c.w * x).abs() * H * steps as f64 / c_m;
                    events[c.target as usize][INPUT] += steps;
                }
            }
        }
        for (i, k) in net.consts.iter().enumerate() {
            amount[i][3] += k.i_e.abs() * H * n_steps as f64 / c_m;
            events[i][3] += n_steps;
        }
        let labels = (0..net.n).map(|i| format!("{}{i}", if net.inh[i] { "I" } else { "E" })).collect();
        Ok(InputShares { sources: SOURCES.iter().map(|s| s.to_string()).collect(), neurons: labels, amount_mv: amount, events })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reservoir::lif::{LifInput, LifParams};
    use crate::reservoir::Reservoir;
    use ndarray::Array2;

    /// Without synapses and without background, all input comes from the input channels, and its
    /// amount is the closed-form charge: a constant 25 pA × w over the run's used steps.
    #[test]
    fn shares_follow_the_charge_of_each_source() {
        let p = LifParams { c_ee: 0.0, c_ei: 0.0, c_ie: 0.0, c_ii: 0.0, i_b_na: 0.0, ..LifParams::default() };
        let m = Lif::new(p.clone(), 4).unwrap();
        let x = Array2::from_elem((20, 12), 25.0);
        let sh = m.input_shares(x.view()).unwrap().unwrap();
        assert_eq!(sh.sources, SOURCES);
        let pooled = sh.pooled();
        assert_eq!(pooled[2], 1.0, "{pooled:?}");
        let n_steps = m.steps_for(20);
        let (on, _, _) = m.grid();
        for (i, row) in sh.amount_mv.iter().enumerate() {
            let want: f64 = m.network().currents.iter().filter(|c| c.target as usize == i).map(|c| c.w * 25.0 * H * (n_steps - on - c.delay as u64) as f64 / p.c_m_pf()).sum();
            assert!((row[2] - want).abs() <= 1e-9 * want.max(1.0), "neuron {i}: {} vs {want}", row[2]);
        }
        // the default column on the same inputs: every source contributes; the background is
        // I_b·steps·h/C_m per neuron
        let d = Lif::new(LifParams::default(), 4).unwrap();
        let sh = d.input_shares(x.view()).unwrap().unwrap();
        let bg = 13_500.0 * H * d.steps_for(20) as f64 / 30_000.0;
        assert!(sh.amount_mv.iter().all(|r| (r[3] - bg).abs() < 1e-9));
        assert!(sh.pooled().iter().all(|&v| v > 0.0), "{:?}", sh.pooled());
        // Poisson input: the input column counts the delivered spikes × |w|·τ_ex/C_m
        let pp = LifParams { input: LifInput::Poisson, ..p };
        let m = Lif::new(pp.clone(), 4).unwrap();
        let sh = m.input_shares(x.view()).unwrap().unwrap();
        let spikes = m.input_spikes(x.view());
        let total: f64 = sh.amount_mv.iter().map(|r| r[2]).sum();
        let n_ev: u64 = sh.events.iter().map(|r| r[2]).sum();
        let mut want = 0.0;
        let mut want_ev = 0;
        for (g, q) in spikes.pending.iter().enumerate() {
            for &s in q {
                for c in m.network().currents.iter().filter(|c| c.gen as usize == g) {
                    if s + (c.delay as u64) < n_steps {
                        want += c.w * 3.0 / 30_000.0;
                        want_ev += 1;
                    }
                }
            }
        }
        assert!(want_ev > 100 && n_ev == want_ev && (total - want).abs() < 1e-9 * want, "{n_ev} vs {want_ev}, {total} vs {want}");
    }
}
