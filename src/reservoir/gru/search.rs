//! The GRU's frontier search space (budget: hidden = N): lr ~ logU[0.003, 0.03]; the schedule
//! (epochs, patience, window, batch) keeps its defaults, so every candidate costs about the same.

use crate::reservoir::space::{Sampler, SearchSpace};

/// The GRU's search space.
pub const SPACE: SearchSpace = SearchSpace { budget: "GRU: hidden = budget", size: Some("hidden"), sample };

fn sample(n: usize, s: &mut Sampler) {
    s.int("hidden", n);
    let lr = s.log_u(0.003, 0.03);
    s.float("lr", lr);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reservoir::gru::GruParams;
    use crate::reservoir::params::from_map;
    use crate::reservoir::ParamMap;
    use crate::seed::{rng, Purpose};

    #[test]
    fn gru_candidates_have_budget_units_and_validate() {
        let mut r = rng(7, Purpose::Search);
        for b in [18, 50, 100, 200] {
            let (p, _) = SPACE.sample_with_ridge(b, &ParamMap::new(), &mut r);
            let g: GruParams = from_map("gru", &p).unwrap();
            assert_eq!(g.hidden, b);
            g.validate().unwrap_or_else(|e| panic!("{e}: {p}"));
        }
    }
}
