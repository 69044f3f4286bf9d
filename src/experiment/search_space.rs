//! Search spaces of the frontier (docs/protocol.md §11): for each searchable kind, the parameters that change
//! the model's regime, sampled under a neuron budget N. Every value is rounded to three
//! significant digits (integers exactly) so that the canonical params, and so the trial keys,
//! stay short and stable. The readout ridge is sampled too (log-uniform) for every kind.
//!
//! LSM (docs/models.md §2.5 knobs; budget: n_exc + n_inh = N):
//!
//! | parameter | distribution |
//! |---|---|
//! | n_exc | round(f·N), f ~ U[0.5, 0.95], clamped to [1, N − 1]; n_inh = N − n_exc |
//! | input_targets | `exc` or `all` (½ each) |
//! | input_outdegree | log-U integer in [1, max(1, targets/2)] |
//! | input_w_low, input_w_high | m·(1 ∓ s/2), m ~ logU[30, 600] mV, s ~ U[0, 1] |
//! | w_scale_ee, _ei, _ie, _ii | logU[0.05, 5] each |
//! | indegree_ee, _ei | log-U integer in [1, max(1, min(n_exc, 2 + N/10))] |
//! | indegree_ie, _ii | log-U integer in [1, max(1, min(n_inh, 1 + N/20))] |
//! | stp_init | `depleted` or `fresh` |
//! | noise_rate_hz | U[0, 100] Hz; noise_w_mean ~ U[0, 3] mV, noise_w_std = 0.7·mean |
//! | input_delay_mean, _std | U[1, 15], U[0.5, 10] ms (low bound 1 ms) |
//! | liquid_delay_mean, _std | U[1, 20], U[0.5, 20] ms (low bound 1 ms) |
//! | state_tau_ms | logU[5, 100] ms; state_window_ms ~ U[10, 180] ms (whole ms) |
//! | readout_inh | true or false |
//!
//! ESN (budget: units = N): sr ~ U[0.1, 1.5], lr ~ logU[0.05, 1], input_scaling ~
//! logU[0.05, 2], bias ~ U[0, 1], rc_connectivity ~ logU[min(1, 2/N), 0.5], input_connectivity ~
//! logU[0.05, 1].
//!
//! Ridge: logU[1e-7, 1e-1] for both.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use toml::Value;

use crate::error::{Error, Result};
use crate::reservoir::ParamMap;

fn sig3(v: f64) -> f64 {
    format!("{v:.2e}").parse().unwrap_or(v)
}

struct Sampler<'a> {
    r: &'a mut ChaCha8Rng,
    p: ParamMap,
}

impl Sampler<'_> {
    fn u(&mut self, lo: f64, hi: f64) -> f64 {
        lo + self.r.random::<f64>() * (hi - lo)
    }
    fn log_u(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + self.r.random::<f64>() * (hi.ln() - lo.ln())).exp().clamp(lo, hi)
    }
    fn log_int(&mut self, lo: usize, hi: usize) -> usize {
        let hi = hi.max(lo);
        (self.log_u(lo as f64, hi as f64 + 1.0).floor() as usize).clamp(lo, hi)
    }
    fn coin(&mut self) -> bool {
        self.r.random::<f64>() < 0.5
    }
    fn float(&mut self, k: &str, v: f64) {
        self.p.insert(k.into(), Value::Float(sig3(v)));
    }
    fn int(&mut self, k: &str, v: usize) {
        self.p.insert(k.into(), Value::Integer(v as i64));
    }
    fn text(&mut self, k: &str, v: &str) {
        self.p.insert(k.into(), Value::String(v.into()));
    }
}

/// One candidate of `kind` under `budget` neurons: params over `base` and a readout ridge.
/// Draws a fixed number of values per kind, in a fixed order, so trajectories are reproducible.
pub fn sample(kind: &str, budget: usize, base: &ParamMap, r: &mut ChaCha8Rng) -> Result<(ParamMap, f64)> {
    let mut s = Sampler { r, p: base.clone() };
    match kind {
        "lsm" => lsm(&mut s, budget),
        "esn" => esn(&mut s, budget),
        _ => return Err(Error::param("frontier model kind", kind, "a searchable kind (lsm, esn)")),
    }
    let ridge = sig3(s.log_u(1e-7, 1e-1));
    Ok((s.p, ridge))
}

fn lsm(s: &mut Sampler, n: usize) {
    let f = s.u(0.5, 0.95);
    let n_exc = ((f * n as f64).round() as usize).clamp(1, n.saturating_sub(1).max(1));
    let n_inh = n - n_exc;
    s.int("n_exc", n_exc);
    s.int("n_inh", n_inh);
    let all = s.coin();
    s.text("input_targets", if all { "all" } else { "exc" });
    let targets = if all { n } else { n_exc };
    let od = s.log_int(1, (targets / 2).max(1));
    s.int("input_outdegree", od);
    let m = s.log_u(30.0, 600.0);
    let spread = s.u(0.0, 1.0);
    let lo = sig3(m * (1.0 - spread / 2.0));
    let hi = sig3(m * (1.0 + spread / 2.0)).max(lo);
    s.float("input_w_low", lo);
    s.float("input_w_high", hi);
    for k in ["w_scale_ee", "w_scale_ei", "w_scale_ie", "w_scale_ii"] {
        let v = s.log_u(0.05, 5.0);
        s.float(k, v);
    }
    let ke = (2 + n / 10).min(n_exc).max(1);
    let ki = (1 + n / 20).min(n_inh).max(1);
    for (k, hi) in [("indegree_ee", ke), ("indegree_ei", ke), ("indegree_ie", ki), ("indegree_ii", ki)] {
        let v = s.log_int(1, hi);
        s.int(k, v);
    }
    let fresh = s.coin();
    s.text("stp_init", if fresh { "fresh" } else { "depleted" });
    let rate = s.u(0.0, 100.0);
    s.float("noise_rate_hz", rate);
    let w = sig3(s.u(0.0, 3.0));
    s.float("noise_w_mean", w);
    s.float("noise_w_std", 0.7 * w);
    for (k, mean, std) in [("input_delay", (1.0, 15.0), (0.5, 10.0)), ("liquid_delay", (1.0, 20.0), (0.5, 20.0))] {
        let m = s.u(mean.0, mean.1);
        let sd = s.u(std.0, std.1);
        s.float(&format!("{k}_mean"), m);
        s.float(&format!("{k}_std"), sd);
        s.float(&format!("{k}_low"), 1.0);
    }
    let tau = s.log_u(5.0, 100.0);
    s.float("state_tau_ms", tau);
    let win = s.u(10.0, 180.0).round();
    s.float("state_window_ms", win);
    let inh = s.coin();
    s.p.insert("readout_inh".into(), Value::Boolean(inh && n_inh > 0));
}

fn esn(s: &mut Sampler, n: usize) {
    s.int("units", n);
    for (k, lo, hi, log) in [
        ("sr", 0.1, 1.5, false),
        ("lr", 0.05, 1.0, true),
        ("input_scaling", 0.05, 2.0, true),
        ("bias", 0.0, 1.0, false),
        ("rc_connectivity", (2.0 / n as f64).min(0.5), 0.5, true),
        ("input_connectivity", 0.05, 1.0, true),
    ] {
        let v = if log { s.log_u(lo, hi) } else { s.u(lo, hi) };
        s.float(k, v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reservoir::params::from_map;
    use crate::reservoir::{esn::params::EsnParams, lsm::params::LsmParams};
    use crate::seed::{rng, Purpose};

    #[test]
    fn lsm_candidates_respect_the_budget_and_validate() {
        let mut r = rng(7, Purpose::Search);
        for budget in [2, 18, 50, 200] {
            for _ in 0..50 {
                let (p, ridge) = sample("lsm", budget, &ParamMap::new(), &mut r).unwrap();
                let lp: LsmParams = from_map("lsm", &p).unwrap();
                assert_eq!(lp.n_exc + lp.n_inh, budget, "{p}");
                assert!(lp.n_exc >= 1 && lp.input_outdegree >= 1 && lp.input_outdegree <= lp.n_targets().max(1));
                lp.validate().unwrap_or_else(|e| panic!("{e}: {p}"));
                assert!((1e-7..=1e-1).contains(&ridge));
            }
        }
    }

    #[test]
    fn esn_candidates_have_budget_units_and_validate() {
        let mut r = rng(7, Purpose::Search);
        for _ in 0..50 {
            let (p, _) = sample("esn", 100, &ParamMap::new(), &mut r).unwrap();
            let ep: EsnParams = from_map("esn", &p).unwrap();
            assert_eq!(ep.units, 100);
            ep.validate().unwrap_or_else(|e| panic!("{e}: {p}"));
        }
        assert!(sample("tdl", 10, &ParamMap::new(), &mut r).is_err());
    }
}
