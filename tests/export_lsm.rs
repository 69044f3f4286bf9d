//! `nest::export`: exporting an LSM and loading the directory with the replay loader
//! gives the same network, and re-running it on the loaded noise and input gives the same states
//! as `Lsm::run` for that seed (checks the export independently of NEST).

use ndarray::Array2;
use resbench::nest::export;
use resbench::reservoir::lsm::{Lsm, LsmParams};
use resbench::reservoir::Reservoir;
use resbench::snn::liquid_state::LiquidState;
use resbench::snn::poisson::{NoTrains, Replayed};
use resbench::nest::replay::Case;
use resbench::snn::sim::simulate;

fn inputs(n: usize) -> Array2<f64> {
    Array2::from_shape_fn((n, 12), |(k, c)| 25.0 + 24.0 * ((0.21 * k as f64 + 0.9 * c as f64).sin()))
}

fn states(case: &Case, noise: bool) -> Vec<f64> {
    let mut st = LiquidState::new(&case.readout, case.net.neurons(), case.first_readout, case.interval, case.n_patterns, case.window, case.tau);
    if noise {
        simulate(&case.net, case.n_steps, &case.gens, &mut Replayed::new(case.noise.clone()), &mut st).unwrap();
    } else {
        simulate(&case.net, case.n_steps, &case.gens, &mut NoTrains, &mut st).unwrap();
    }
    st.window_sum
}

#[test]
fn export_then_replay_loader_reproduces_lsm_run() {
    let dir = std::env::temp_dir().join(format!("resbench-export-lsm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let x = inputs(50);
    for seed in [1u64, 7] {
        let lsm = Lsm::new(LsmParams::default(), seed).unwrap();
        let ex = export::export(&lsm, x.view(), &dir).unwrap();
        assert!(ex.noise_events > 0);
        let case = Case::load(&dir).unwrap();
        // same network
        let (a, b) = (lsm.network(), &case.net);
        assert_eq!(a.neurons(), b.neurons());
        assert_eq!(a.statics(), b.statics());
        assert_eq!(a.tsodyks(), b.tsodyks());
        assert_eq!(a.currents(), b.currents());
        assert_eq!(a.external(), b.external());
        assert_eq!((a.min_delay(), a.max_delay()), (b.min_delay(), b.max_delay()));
        for j in 0..a.neurons() {
            assert_eq!(a.tsodyks_range(j), b.tsodyks_range(j));
            assert_eq!(a.static_out(j), b.static_out(j));
        }
        // same states, bit for bit (the run draws its own noise; the replay uses the file)
        let run = lsm.run(x.view()).unwrap();
        let replayed = states(&case, true);
        assert_eq!(replayed.len(), run.states.len());
        for (r, e) in replayed.iter().zip(run.states.iter()) {
            assert_eq!(r.to_bits(), e.to_bits());
        }
        // the noise matters: without it the states differ (the comparison can fail)
        assert_ne!(states(&case, false), replayed);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn encode_head_fits_on_first_80_percent() {
    use resbench::data::dataset::Dataset;
    let n = 10;
    let torques = Array2::from_shape_fn((n, 12), |(k, c)| if k == 9 { 100.0 } else { (k as f64 + 1.0) * if c % 2 == 0 { 1.0 } else { -1.0 } });
    let ds = Dataset::new("x", ndarray::Array1::zeros(n), torques, Array2::zeros((n, 4)));
    let u = export::encode_head(&ds, n).unwrap();
    // scale = max|τ| over rows 0..8 = 8: row 7 (τ = ±8) maps to 50 / 0, row 9 (100) beyond the range
    assert_eq!(u[[7, 0]], 50.0);
    assert_eq!(u[[7, 1]], 0.0);
    assert_eq!(u[[9, 0]], 25.0 + 25.0 * 100.0 / 8.0);
    assert!(export::encode_head(&ds, 11).is_err());
}
