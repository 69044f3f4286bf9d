//! The `Reservoir` contract, checked for every registered variant (docs/models.md §1)
//! and for a kind added outside the crate (`lif`, `tests/common`): a variant added to the
//! registry is covered here without editing this file.
//!
//! For each model built with its defaults: states are n × state_dim and finite; a second run and
//! a second build with the same seed give bit-identical states; a wrong input width is an error,
//! not a panic; the washout leaves samples to train on; the reported sizes are consistent; the
//! build honours the input dimension it is given; a model that says it spikes records a spike
//! trace whose window-sum states (computed from the spike times alone) are its run's states.

mod common;

use ndarray::Array2;
use resbench::reservoir::{Kinds, ParamMap, Reservoir, REGISTRY};

fn kinds() -> Kinds {
    common::kinds()
}

fn build(name: &str, p: &ParamMap, seed: u64) -> resbench::Result<Box<dyn Reservoir>> {
    kinds().build(name, p, 12, seed)
}

const N: usize = 400;

/// Inputs spanning the model's encoded range, and a little beyond as test torques may be.
fn encoded_inputs(model: &dyn Reservoir, seed: u64) -> Array2<f64> {
    common::inputs::encoded_inputs(model, N, seed, 1.1)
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
    let kinds = kinds();
    assert!(kinds.names().contains(&"lif"), "the out-of-tree kind is covered too");
    for name in kinds.names() {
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

        // self-description
        assert!(model.liquid_neurons() <= model.neurons(), "{name}: liquid neurons beyond neurons");
        if model.is_baseline() {
            assert_eq!(model.neurons(), 0, "{name}: a baseline simulates no neurons");
        }
        let keep = N / 4..N / 2;
        let trace = model.record_spikes(u.view(), keep.clone()).unwrap_or_else(|e| panic!("{name}: record_spikes: {e}"));
        assert_eq!(trace.is_some(), model.spiking(), "{name}: spiking() and record_spikes disagree");
        if let Some(t) = trace {
            assert_eq!(t.readout_ms.len(), keep.len(), "{name}: one readout per kept sample");
            assert!(t.spikes_ms.iter().flatten().count() > 0, "{name}: no spikes recorded");
            // the first n_exc state columns are the E neurons, in trace order; a spike within
            // 1 µs of a window edge (r − W or r) is left out of the comparison, since the edge
            // test in ms floats cannot decide what the model decided on its time grid
            let mut compared = 0;
            for i in 0..t.n_exc.min(model.state_dim()) {
                let want = a.states.slice(ndarray::s![keep.clone(), i]);
                for (k, (s, w)) in t.state(i).iter().zip(want.iter()).enumerate() {
                    let r = t.readout_ms[k];
                    let edge = t.spikes_ms[i].iter().any(|&x| (x - r).abs() < 1e-3 || (x - (r - t.window_ms)).abs() < 1e-3);
                    if !edge {
                        compared += 1;
                        assert!((s - w).abs() <= 1e-9 * w.abs().max(1.0), "{name}: neuron {i}, sample {}: trace state {s} vs run state {w}", keep.start + k);
                    }
                }
            }
            assert!(compared > keep.len(), "{name}: too few states compared ({compared})");
        }

        // the build honours the input dimension it is given
        let narrow = kinds.build(name, &none, 5, 7).unwrap_or_else(|e| panic!("{name}: 5-input build: {e}"));
        assert_eq!(narrow.input_dim(), 5, "{name}: built for 5 inputs");
        let u5 = encoded_inputs(narrow.as_ref(), 4);
        assert_eq!(narrow.run(u5.view()).unwrap().states.dim(), (N, narrow.state_dim()), "{name}: 5-input run");
    }
}

#[test]
fn unknown_parameter_is_an_error_for_every_model() {
    let mut p = ParamMap::new();
    p.insert("no_such_parameter".into(), toml::Value::Integer(1));
    for name in kinds().names() {
        let e = build(name, &p, 1).err().unwrap_or_else(|| panic!("{name} accepted an unknown key"));
        assert!(e.to_string().contains("no_such_parameter"), "{name}: {e}");
    }
}
