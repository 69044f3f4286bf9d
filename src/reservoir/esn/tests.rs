//! ESN properties: echo state property, spectral radius, a hand-computed 3-unit network,
//! determinism, storage independence, parameter validation.

use ndarray::{array, Array1, Array2};
use rand::{RngExt, SeedableRng};

use super::*;
use crate::reservoir::params::parse_sets;

fn inputs(n: usize, d: usize, seed: u64) -> Array2<f64> {
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    Array2::from_shape_fn((n, d), |_| r.random_range(-1.0..1.0))
}

fn dist(a: ndarray::ArrayView1<f64>, b: ndarray::ArrayView1<f64>) -> f64 {
    a.iter().zip(b.iter()).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
}

/// Two different initial states driven by the same input end within 1e-6 of each other before
/// the washout is over, for sr < 1 (leaky and non-leaky), and the distance does shrink.
#[test]
fn echo_state_property_within_washout() {
    for (sr, lr) in [(0.9, 1.0), (0.5, 1.0), (0.9, 0.7)] {
        let p = EsnParams { sr, lr, washout: 100, ..Default::default() };
        let esn = Esn::new(&p, 12, 11).unwrap();
        let u = inputs(p.washout, 12, 5);
        let a = esn.run_from(u.view(), Array1::from_elem(p.units, 0.9).view()).unwrap().states;
        let b = esn.run_from(u.view(), Array1::from_shape_fn(p.units, |i| if i % 2 == 0 { -0.9 } else { 0.4 }).view()).unwrap().states;
        let d0 = dist(a.row(0), b.row(0));
        let end = dist(a.row(p.washout - 1), b.row(p.washout - 1));
        assert!(d0 > 1e-2, "initial states must differ ({d0})");
        assert!(end < 1e-6, "sr {sr}, lr {lr}: distance after washout {end}");
    }
}

/// The same check fails to converge for a strongly expanding W (the test can fail).
#[test]
fn no_convergence_for_large_spectral_radius() {
    let p = EsnParams { sr: 3.0, input_scaling: 0.01, bias: 0.0, ..Default::default() };
    let esn = Esn::new(&p, 12, 11).unwrap();
    let u = inputs(100, 12, 5);
    let a = esn.run_from(u.view(), Array1::from_elem(p.units, 0.9).view()).unwrap().states;
    let b = esn.run_from(u.view(), Array1::from_elem(p.units, -0.9).view()).unwrap().states;
    assert!(dist(a.row(99), b.row(99)) > 1e-3);
}

/// ρ(W) of the built matrix equals `sr` to 1e-9, by the Hessenberg QR and by an independent power
/// iteration estimate (‖Wᵏv‖^(1/k), loose).
#[test]
fn spectral_radius_equals_sr() {
    for (units, sr, seed) in [(100, 0.9, 1), (50, 0.5, 2), (200, 1.2, 3)] {
        let p = EsnParams { units, sr, ..Default::default() };
        let w = weights::recurrent(&p, seed).unwrap();
        let rho = weights::spectral_radius(w.view()).unwrap();
        assert!((rho - sr).abs() < 1e-9, "units {units}: ρ = {rho}, sr = {sr}");
        let mut v = Array1::from_elem(units, 1.0);
        let mut log_growth = 0.0;
        let k = 2000;
        for _ in 0..k {
            v = w.dot(&v);
            let n = v.dot(&v).sqrt();
            log_growth += n.ln();
            v /= n;
        }
        let est = (log_growth / k as f64).exp();
        assert!((est - sr).abs() < 0.05 * sr, "power estimate {est} vs sr {sr}");
    }
}

/// A 3-unit, 1-input leaky network with hand-written weights, stepped by hand: the
/// pre-activations are written out term by term, and the values are also checked against an
/// independent Python evaluation of the same equations.
#[test]
fn three_unit_network_matches_hand_computation() {
    let w = array![[0.0, 0.5, 0.0], [0.0, 0.0, -0.4], [0.3, 0.0, 0.2]];
    let w_in = array![[0.1, 1.0], [0.0, -0.5], [-0.2, 0.8]];
    let u = array![[0.5], [-1.0], [0.25]];
    let python = [
        [0.26852478349901765, -0.12245933120185457, 0.098687660112452],
        [-0.23815003839486837, 0.15402631043382753, -0.30873327757514446],
        [0.08233605112562198, 0.07625981130200084, -0.22057144300726886],
    ];
    let lr = 0.5;
    let leak = |x: f64, pre: f64| (1.0 - lr) * x + lr * pre.tanh();
    // t = 0 from x = 0.
    let x0 = [leak(0.0, 0.1 + 1.0 * 0.5), leak(0.0, -0.5 * 0.5), leak(0.0, -0.2 + 0.8 * 0.5)];
    let x1 = [
        leak(x0[0], 0.1 + 1.0 * -1.0 + 0.5 * x0[1]),
        leak(x0[1], -0.5 * -1.0 - 0.4 * x0[2]),
        leak(x0[2], -0.2 + 0.8 * -1.0 + 0.3 * x0[0] + 0.2 * x0[2]),
    ];
    let x2 = [
        leak(x1[0], 0.1 + 1.0 * 0.25 + 0.5 * x1[1]),
        leak(x1[1], -0.5 * 0.25 - 0.4 * x1[2]),
        leak(x1[2], -0.2 + 0.8 * 0.25 + 0.3 * x1[0] + 0.2 * x1[2]),
    ];
    let hand = [x0, x1, x2];
    for storage in [Storage::Dense, Storage::Sparse] {
        let esn = Esn::from_matrices(w.view(), w_in.view(), lr, 0, true, storage).unwrap();
        assert_eq!((esn.input_dim(), esn.state_dim()), (1, 4));
        let s = esn.run(u.view()).unwrap().states;
        for t in 0..3 {
            for i in 0..3 {
                assert!((s[[t, i]] - hand[t][i]).abs() < 1e-14, "{storage:?} t {t} unit {i}: {} vs {}", s[[t, i]], hand[t][i]);
                assert!((s[[t, i]] - python[t][i]).abs() < 1e-14);
            }
            assert_eq!(s[[t, 3]], u[[t, 0]], "include_input appends u(t)");
        }
    }
}

#[test]
fn same_seed_same_states_other_seed_other_states() {
    let p = EsnParams::default();
    let u = inputs(300, 12, 9);
    let a = Esn::new(&p, 12, 42).unwrap().run(u.view()).unwrap();
    let b = Esn::new(&p, 12, 42).unwrap().run(u.view()).unwrap();
    assert_eq!(a.states, b.states);
    assert_eq!(a.ops, b.ops);
    let c = Esn::new(&p, 12, 43).unwrap().run(u.view()).unwrap();
    assert_ne!(a.states, c.states);
}

/// Dense and sparse storage give the same states (the auto rule picks sparse at density 0.1
/// and dense at 0.6: both forms are exercised through the public model).
#[test]
fn dense_and_sparse_storage_give_the_same_states() {
    for conn in [0.1, 0.6] {
        let u = inputs(200, 12, 1);
        let mk = |storage| Esn::new(&EsnParams { rc_connectivity: conn, storage, ..Default::default() }, 12, 7).unwrap();
        let (d, s, a) = (mk(Storage::Dense), mk(Storage::Sparse), mk(Storage::Auto));
        assert!(!d.recurrent().is_sparse() && s.recurrent().is_sparse());
        assert_eq!(a.recurrent().is_sparse(), conn <= matrix::SPARSE_MAX_DENSITY);
        let (rd, rs) = (d.run(u.view()).unwrap(), s.run(u.view()).unwrap());
        assert_eq!(rd.states, rs.states, "connectivity {conn}");
        assert_eq!(rd.states, a.run(u.view()).unwrap().states);
        assert!(rd.ops.multiply_adds > rs.ops.multiply_adds);
    }
}

#[test]
fn parameter_counts_and_ops() {
    let p = EsnParams::default(); // 100 units, density 0.1 → 1000 in W; 120 inputs + 10 bias
    let esn = Esn::new(&p, 12, 1).unwrap();
    assert_eq!(esn.fixed_params(), 1000 + 120 + 10);
    assert_eq!((esn.neurons(), esn.state_dim(), esn.washout()), (100, 100, 100));
    let run = esn.run(inputs(50, 12, 2).view()).unwrap();
    let per_step = esn.recurrent().work() + esn.input_matrix().work() + 100;
    assert_eq!(run.ops.multiply_adds, 50 * per_step as u64);
    let p0 = EsnParams { sr: 0.0, bias: 0.0, include_input: true, ..Default::default() };
    let e0 = Esn::new(&p0, 12, 1).unwrap();
    assert_eq!((e0.fixed_params(), e0.state_dim()), (120, 112));
}

#[test]
fn validation_errors_name_the_parameter() {
    for (set, name) in [
        ("units=0", "units"),
        ("sr=-1", "sr"),
        ("lr=0", "lr"),
        ("lr=1.5", "lr"),
        ("rc_connectivity=0", "rc_connectivity"),
        ("rc_connectivity=1.2", "rc_connectivity"),
        ("input_connectivity=0", "input_connectivity"),
        ("input_connectivity=2", "input_connectivity"),
        ("input_scaling=-0.1", "input_scaling"),
        ("bias=nan", "bias"),
        ("storage=\"diagonal\"", "storage"),
        ("spectral_radius=0.9", "spectral_radius"),
    ] {
        let e = match crate::reservoir::build("esn", &parse_sets(&[set]).unwrap(), 1) {
            Ok(_) => panic!("`{set}` was accepted"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains(name), "`{set}`: {e}");
    }
    assert!(crate::reservoir::build("esn", &parse_sets(&["units=20", "lr=1", "sr=0.5"]).unwrap(), 1).is_ok());
}

#[test]
fn bad_inputs_are_errors() {
    let esn = Esn::new(&EsnParams { units: 10, ..Default::default() }, 12, 1).unwrap();
    assert!(esn.run(Array2::zeros((5, 11)).view()).is_err());
    let mut u = Array2::zeros((5, 12));
    u[[3, 4]] = f64::NAN;
    let e = esn.run(u.view()).unwrap_err().to_string();
    assert!(e.contains("sample 3") && e.contains("channel 4"), "{e}");
    assert!(esn.run_from(Array2::zeros((5, 12)).view(), Array1::zeros(9).view()).is_err());
    assert_eq!(esn.run(Array2::zeros((0, 12)).view()).unwrap().states.dim(), (0, 10));
}
