//! The LSM's frontier search space: the parameters that change the liquid's regime, drawn under
//! a neuron budget N (the distributions of `crate::reservoir::space`; budget: n_exc + n_inh = N).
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

use crate::reservoir::space::{sig3, Sampler, SearchSpace};

/// The LSM's search space.
pub const SPACE: SearchSpace = SearchSpace { budget: "LSM: n_exc + n_inh = budget", size: None, sample };

fn sample(n: usize, s: &mut Sampler) {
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
    s.flag("readout_inh", inh && n_inh > 0);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reservoir::lsm::params::LsmParams;
    use crate::reservoir::params::from_map;
    use crate::reservoir::ParamMap;
    use crate::seed::{rng, Purpose};

    #[test]
    fn lsm_candidates_respect_the_budget_and_validate() {
        let mut r = rng(7, Purpose::Search);
        for budget in [2, 18, 50, 200] {
            for _ in 0..50 {
                let (p, ridge) = SPACE.sample_with_ridge(budget, &ParamMap::new(), &mut r);
                let lp: LsmParams = from_map("lsm", &p).unwrap();
                assert_eq!(lp.n_exc + lp.n_inh, budget, "{p}");
                assert!(lp.n_exc >= 1 && lp.input_outdegree >= 1 && lp.input_outdegree <= lp.n_targets().max(1));
                lp.validate().unwrap_or_else(|e| panic!("{e}: {p}"));
                assert!((1e-7..=1e-1).contains(&ridge));
            }
        }
    }
}
