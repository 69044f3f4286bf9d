//! The `lsm` reservoir: contract, determinism per seed, parameter validation, the paper's
//! figures of the default network (docs/nest-semantics.md §2.1).

use ndarray::Array2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use resbench::data::encoding::Encoding;
use resbench::reservoir::lsm::{Lsm, LsmParams};
use resbench::reservoir::{self, params::parse_sets, Reservoir};

fn inputs(n: usize, seed: u64) -> Array2<f64> {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    Array2::from_shape_fn((n, 12), |_| r.random_range(0.0..50.0))
}

#[test]
fn contract_and_determinism() {
    let m = reservoir::build("lsm", &parse_sets::<&str>(&[]).unwrap(), 7).unwrap();
    assert_eq!((m.input_dim(), m.state_dim(), m.neurons()), (12, 14, 30));
    assert_eq!(m.encoding(), Encoding::CURRENT_PA);
    let x = inputs(120, 1);
    let a = m.run(x.view()).unwrap();
    let b = m.run(x.view()).unwrap();
    assert_eq!(a.states.dim(), (120, 14));
    assert!(a.states.iter().all(|v| v.is_finite() && *v >= 0.0));
    assert!(a.states.iter().any(|v| *v > 0.0));
    assert_eq!(a.states, b.states, "same seed, same inputs → bit-identical");
    assert_eq!(a.ops, b.ops);
    assert_eq!(a.ops.neuron_updates, 30 * (600 * 120 + 10));
    let m2 = reservoir::build("lsm", &parse_sets::<&str>(&[]).unwrap(), 7).unwrap();
    assert_eq!(m2.run(x.view()).unwrap().states, a.states, "rebuilt with the same seed");
    let other = Lsm::new(LsmParams::default(), 8).unwrap();
    let same = Lsm::new(LsmParams::default(), 7).unwrap();
    let w = |l: &Lsm| l.network().statics().iter().map(|s| s.w).collect::<Vec<_>>();
    assert_ne!(w(&other), w(&same), "different seed → different network");
    assert_ne!(other.run(x.view()).unwrap().states, a.states);
    // fixed params: 12 gen→enc + 12 enc→E + 18 noise static (×2), 28+8+14+4 tsodyks (×8)
    assert_eq!(m.fixed_params(), 2 * (12 + 12 + 18) + 8 * 54);
}

#[test]
fn validation_names_the_field() {
    for (set, field) in [("n_exc=0", "n_exc"), ("state_tau_ms=-1", "state_tau_ms"), ("input_w_high=100", "input_w_high"), ("t0_ms=0.05", "t0_ms")] {
        let e = match reservoir::build("lsm", &parse_sets(&[set]).unwrap(), 1) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("{set} accepted"),
        };
        assert!(e.contains(field), "{set}: {e}");
    }
    assert!(reservoir::build("lsm", &parse_sets(&["no_such_knob=1"]).unwrap(), 1).is_err());
    assert!(reservoir::build("lsm", &parse_sets(&["state=\"last_spike\"", "gap=\"hold\"", "u_init=\"nest2\""]).unwrap(), 1).is_ok());
}

#[test]
fn default_network_behaves_as_the_reference() {
    // §2.1: E neurons fire at the sum of the rates of the encoders reaching them; each encoder hits
    // exactly one E neuron (out-degree int(0.1·14) = 1); encoders at 25 pA ≈ 164 Hz.
    let m = Lsm::new(LsmParams::default(), 3).unwrap();
    let x = Array2::from_elem((100, 12), 25.0);
    let rec = m.run_recorded(x.view()).unwrap();
    assert_eq!(m.network().statics().len(), 12);
    for i in 0..12 {
        // §2.1: encoders 152–163 Hz for inputs centred on 25 pA (50 ms on, 10 ms off)
        assert!((150.0..166.0).contains(&rec.rates_hz[i]), "enc{i}: {}", rec.rates_hz[i]);
    }
    let mut reach = vec![0usize; 14];
    for s in m.network().statics() {
        reach[s.target as usize - 12] += 1;
    }
    for e in 0..14 {
        let r = rec.rates_hz[12 + e];
        if reach[e] == 0 {
            assert!(r < 20.0, "E{e} without encoder input fires at {r} Hz");
        } else {
            assert!(r > 0.8 * reach[e] as f64 * rec.rates_hz[0], "E{e} relay: {r} Hz");
        }
    }
    assert_eq!(rec.states, rec.window_sum);
}
