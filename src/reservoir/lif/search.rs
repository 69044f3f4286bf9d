//! The liquid's frontier search space under a neuron budget N (distributions of
//! `crate::reservoir::space`): the grid is ⌈N/9⌉ × 3 × 3 trimmed so that X·Y·Z ≤ N (N < 9:
//! N × 1 × 1), and the regime parameters are drawn around the paper's values:
//!
//! | parameter | distribution |
//! |---|---|
//! | grid_x, grid_y, grid_z | X = ⌊N/9⌋, Y = Z = 3 (N ≥ 9); N × 1 × 1 otherwise |
//! | lambda | logU[0.5, 8] (the paper explores 2, 4, 8) |
//! | w_scale | logU[0.1, 10] |
//! | input_prob | U[0.05, 1] |
//! | input_w_exc | logU[3, 300]; input_w_inh = input_w_exc / 2 |
//! | i_b_na | U[10, 15] nA |
//! | frac_inh | U[0.1, 0.4] |
//! | state_tau_ms | logU[5, 100] ms |

use crate::reservoir::space::{Sampler, SearchSpace};

/// The liquid's search space.
pub const SPACE: SearchSpace = SearchSpace { budget: "LIF: grid_x·grid_y·grid_z ≤ budget", size: None, sample };

fn sample(n: usize, s: &mut Sampler) {
    let (x, y, z) = if n >= 9 { (n / 9, 3, 3) } else { (n.max(1), 1, 1) };
    s.int("grid_x", x);
    s.int("grid_y", y);
    s.int("grid_z", z);
    let l = s.log_u(0.5, 8.0);
    s.float("lambda", l);
    let w = s.log_u(0.1, 10.0);
    s.float("w_scale", w);
    let ip = s.u(0.05, 1.0);
    s.float("input_prob", ip);
    let iw = s.log_u(3.0, 300.0);
    s.float("input_w_exc", iw);
    s.float("input_w_inh", iw / 2.0);
    let ib = s.u(10.0, 15.0);
    s.float("i_b_na", ib);
    let fi = s.u(0.1, 0.4);
    s.float("frac_inh", fi);
    let tau = s.log_u(5.0, 100.0);
    s.float("state_tau_ms", tau);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reservoir::lif::params::LifParams;
    use crate::reservoir::params::from_map;
    use crate::reservoir::ParamMap;
    use crate::seed::{rng, Purpose};

    #[test]
    fn lif_candidates_respect_the_budget_and_validate() {
        let mut r = rng(7, Purpose::Search);
        for budget in [2, 18, 50, 135, 400] {
            for _ in 0..30 {
                let (p, _) = SPACE.sample_with_ridge(budget, &ParamMap::new(), &mut r);
                let lp: LifParams = from_map("lif", &p).unwrap();
                assert!(lp.neurons() <= budget && lp.neurons() >= budget.min(9) * 8 / 9, "{p}");
                lp.validate().unwrap_or_else(|e| panic!("{e}: {p}"));
            }
        }
    }
}
