//! The ESN's frontier search space (budget: units = N), drawn with the distributions of
//! `crate::reservoir::space`:
//!
//! sr ~ U[0.1, 1.5], lr ~ logU[0.05, 1], input_scaling ~
//! logU[0.05, 2], bias ~ U[0, 1], rc_connectivity ~ logU[min(1, 2/N), 0.5], input_connectivity ~
//! logU[0.05, 1].

use crate::reservoir::space::{Sampler, SearchSpace};

/// The ESN's search space.
pub const SPACE: SearchSpace = SearchSpace { budget: "ESN: units = budget", size: Some("units"), sample };

fn sample(n: usize, s: &mut Sampler) {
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
    use crate::reservoir::esn::params::EsnParams;
    use crate::reservoir::params::from_map;
    use crate::reservoir::ParamMap;
    use crate::seed::{rng, Purpose};

    #[test]
    fn esn_candidates_have_budget_units_and_validate() {
        let mut r = rng(7, Purpose::Search);
        for _ in 0..50 {
            let (p, _) = SPACE.sample_with_ridge(100, &ParamMap::new(), &mut r);
            let ep: EsnParams = from_map("esn", &p).unwrap();
            assert_eq!(ep.units, 100);
            ep.validate().unwrap_or_else(|e| panic!("{e}: {p}"));
        }
    }
}
