//! Shared-prefix runs (`Reservoir::run_forked`, `reservoir::run_shared`, `snn::fork`): a clean
//! input and copies with sensor faults from some sample on, as the harness runs a seed's fault
//! scenarios. Every run's states and counts must be bit for bit its own `run`'s, for every
//! registered model, for LSM variants on every SIMD level, and whatever the fault sample.

mod common;

use common::inputs::{bits, encoded_inputs};
use ndarray::{s, Array2};
use resbench::data::encoding::Encoding;
use resbench::reservoir::lsm::{params::Gap, params::StateKind, Lsm, LsmParams};
use resbench::reservoir::{build, run_shared, ParamMap, Reservoir, REGISTRY};
use resbench::simd::Simd;

/// The clean input, an identical copy, and faulted copies: channels forced to the encoded value
/// of 0 N·m (the centre) from sample `from` on, for several `from` including the first sample.
fn with_faults(model: &dyn Reservoir, clean: &Array2<f64>) -> Vec<Array2<f64>> {
    let Encoding::Symmetric { centre, .. } = model.encoding();
    let n = clean.nrows();
    let mut out = vec![clean.clone(), clean.clone()];
    for (from, channels) in [(n * 4 / 5, 0..3), (n / 2, 5..6), (0, 9..12), (n - 1, 0..12)] {
        let mut x = clean.clone();
        x.slice_mut(s![from.., channels]).fill(centre);
        out.push(x);
    }
    out
}

fn assert_shared_is_single(model: &dyn Reservoir, inputs: &[Array2<f64>], what: &str) {
    let views: Vec<_> = inputs.iter().map(|x| x.view()).collect();
    let shared = run_shared(model, &views);
    assert_eq!(shared.len(), inputs.len(), "{what}");
    for (k, (x, r)) in inputs.iter().zip(shared).enumerate() {
        let shared = r.unwrap_or_else(|e| panic!("{what}: input {k}: {e}"));
        let single = model.run(x.view()).unwrap();
        assert_eq!(bits(&shared.states), bits(&single.states), "{what}: input {k}: states differ");
        assert_eq!(shared.ops, single.ops, "{what}: input {k}: counts differ");
    }
}

#[test]
fn every_registered_model_shares_a_prefix_without_changing_a_bit() {
    for spec in REGISTRY {
        for seed in [1u64, 7] {
            let model = build(spec.name, &ParamMap::new(), seed).unwrap();
            let clean = encoded_inputs(model.as_ref(), 120, 10 + seed, 1.0);
            let inputs = with_faults(model.as_ref(), &clean);
            assert_shared_is_single(model.as_ref(), &inputs, &format!("{} seed {seed}", spec.name));
        }
    }
}

#[test]
fn the_lsm_and_the_esn_take_the_shared_path() {
    // the test above would pass on the fallback too: check that these models really fork
    for name in ["lsm", "esn", "maass"] {
        let model = build(name, &ParamMap::new(), 3).unwrap();
        let clean = encoded_inputs(model.as_ref(), 60, 5, 1.0);
        let inputs = with_faults(model.as_ref(), &clean);
        let views: Vec<_> = inputs.iter().map(|x| x.view()).collect();
        let runs = model.run_forked(&views).unwrap_or_else(|| panic!("{name} has no shared path")).unwrap();
        assert_eq!(runs.len(), inputs.len());
        // the faults change something, so the comparison above compares different runs
        assert_ne!(bits(&runs[0].states), bits(&runs[2].states), "{name}: a fault changed nothing");
        assert_eq!(bits(&runs[0].states), bits(&runs[1].states), "{name}: identical inputs, different states");
    }
}

#[test]
fn lsm_variants_share_a_prefix_on_every_simd_level() {
    let variants = [
        LsmParams::default(),
        LsmParams { n_exc: 30, n_inh: 8, readout_inh: true, state: StateKind::LastSpike, ..LsmParams::default() },
        LsmParams { gap: Gap::Hold, n_exc: 5, n_inh: 2, ..LsmParams::default() },
    ];
    for simd in Simd::available() {
        for (i, p) in variants.iter().enumerate() {
            let model = Lsm::new(p.clone(), 2 + i as u64).unwrap().with_simd(simd);
            let clean = encoded_inputs(&model, 90, 40 + i as u64, 1.0);
            let inputs = with_faults(&model, &clean);
            assert!(model.run(clean.view()).unwrap().ops.synaptic_events > 0, "the liquid is not silent");
            assert_shared_is_single(&model, &inputs, &format!("lsm variant {i} on {}", simd.name()));
        }
    }
}

#[test]
fn maass_variants_share_a_prefix_and_poisson_input_falls_back() {
    let mut vm = ParamMap::new();
    vm.insert("state".into(), toml::Value::String("vm".into()));
    let model = build("maass", &vm, 4).unwrap();
    let clean = encoded_inputs(model.as_ref(), 80, 9, 1.0);
    assert_shared_is_single(model.as_ref(), &with_faults(model.as_ref(), &clean), "maass, V_m states");
    let mut poisson = ParamMap::new();
    poisson.insert("input".into(), toml::Value::String("poisson".into()));
    let model = build("maass", &poisson, 4).unwrap();
    let inputs = with_faults(model.as_ref(), &encoded_inputs(model.as_ref(), 40, 9, 1.0));
    let views: Vec<_> = inputs.iter().map(|x| x.view()).collect();
    assert!(model.run_forked(&views).is_none(), "Poisson input draws its spikes from the inputs: no shared path");
    assert_shared_is_single(model.as_ref(), &inputs, "maass, Poisson input (one by one)");
}

#[test]
fn inputs_of_different_lengths_are_run_one_by_one() {
    let model = build("lsm", &ParamMap::new(), 1).unwrap();
    let a = encoded_inputs(model.as_ref(), 50, 1, 1.0);
    let b = a.slice(s![..40, ..]).to_owned();
    assert!(model.run_forked(&[a.view(), b.view()]).is_none(), "no shared path for different lengths");
    assert_shared_is_single(model.as_ref(), &[a, b], "lsm, two lengths");
}
