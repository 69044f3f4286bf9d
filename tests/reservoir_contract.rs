//! The `Reservoir` contract, checked for every registered variant (docs/models.md §1):
//! a variant added to the registry is covered here without editing this file.
//!
//! For each model built with its defaults: states are n × state_dim and finite; a second run and
//! a second build with the same seed give bit-identical states; a wrong input width is an error,
//! not a panic; the washout leaves samples to train on; the reported sizes are consistent.

use ndarray::Array2;
use rand::{RngExt, SeedableRng};
use resbench::data::encoding::Encoding;
use resbench::reservoir::{build, ParamMap, Reservoir, REGISTRY};

const N: usize = 400;

/// Inputs spanning the model's encoded range (centre ± half_range, and a little beyond as test
/// torques may be).
fn encoded_inputs(model: &dyn Reservoir, seed: u64) -> Array2<f64> {
    let Encoding::Symmetric { centre, half_range } = model.encoding();
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    Array2::from_shape_fn((N, model.input_dim()), |_| centre + half_range * r.random_range(-1.1..1.1))
}

#[test]
fn registry_names_are_unique_and_include_the_baselines() {
    let names: Vec<&str> = REGISTRY.iter().map(|s| s.name).collect();
    for want in ["identity", "esn", "tdl"] {
        assert!(names.contains(&want), "{want} missing from {names:?}");
    }
    let mut sorted = names.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(sorted.len(), names.len(), "duplicate names in {names:?}");
}

#[test]
fn every_registered_model_keeps_the_contract() {
    let none = ParamMap::new();
    for spec in REGISTRY {
        let name = spec.name;
        let model = build(name, &none, 7).unwrap_or_else(|e| panic!("{name}: default build failed: {e}"));
        assert_eq!(model.name(), name);
        assert!(model.input_dim() > 0 && model.state_dim() > 0, "{name}: empty dimensions");
        assert!(model.washout() < N / 2, "{name}: washout {} leaves too little of {N} samples", model.washout());
        let u = encoded_inputs(model.as_ref(), 3);
        let a = model.run(u.view()).unwrap_or_else(|e| panic!("{name}: run failed: {e}"));
        assert_eq!(a.states.dim(), (N, model.state_dim()), "{name}: states shape");
        assert!(a.states.iter().all(|v| v.is_finite()), "{name}: non-finite state");
        assert!(a.states.iter().any(|v| *v != 0.0), "{name}: all states zero on a random input");

        let again = model.run(u.view()).unwrap();
        assert_eq!(a.states, again.states, "{name}: second run differs");
        assert_eq!(a.ops, again.ops, "{name}: ops differ between runs");
        let rebuilt = build(name, &none, 7).unwrap().run(u.view()).unwrap();
        assert_eq!(a.states, rebuilt.states, "{name}: same seed, different states");

        // A shorter sequence gives the prefix of the longer one (states depend on the past only).
        let short = model.run(u.slice(ndarray::s![..N / 2, ..])).unwrap();
        assert_eq!(short.states, a.states.slice(ndarray::s![..N / 2, ..]), "{name}: not causal");

        for bad in [model.input_dim() - 1, model.input_dim() + 1] {
            let w = Array2::<f64>::zeros((10, bad));
            assert!(model.run(w.view()).is_err(), "{name}: accepted {bad} input columns");
        }
        let empty = model.run(Array2::<f64>::zeros((0, model.input_dim())).view()).unwrap();
        assert_eq!(empty.states.dim(), (0, model.state_dim()), "{name}: empty input");
    }
}

#[test]
fn unknown_parameter_is_an_error_for_every_model() {
    let mut p = ParamMap::new();
    p.insert("no_such_parameter".into(), toml::Value::Integer(1));
    for spec in REGISTRY {
        let e = build(spec.name, &p, 1).err().unwrap_or_else(|| panic!("{} accepted an unknown key", spec.name));
        assert!(e.to_string().contains("no_such_parameter"), "{}: {e}", spec.name);
    }
}
