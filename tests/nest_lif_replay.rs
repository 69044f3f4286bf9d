//! The NEST 3.10 reference run of the `lif` liquid (tests/fixtures/nest-lif-n200,
//! docs/nest-semantics.md §3.3): the library code behind `resbench replay` must reproduce every
//! spike, V_m bit for bit and the final tsodyks states bit for bit.

use std::path::Path;

use resbench::nest::lif::{is_lif_dir, LifCase};

#[test]
fn nest_lif_reference_run_is_reproduced_exactly() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/nest-lif-n200");
    assert!(is_lif_dir(&dir));
    let case = LifCase::load(&dir).expect("fixture loads");
    assert_eq!(case.n_steps, 100_024);
    assert_eq!(case.net.n, 135);
    assert_eq!(case.inputs.nrows(), 200);
    let rep = case.check().expect("replay runs");
    println!("{rep}");
    assert_eq!(rep.spikes_expected, 52_477);
    assert_eq!(rep.spikes_got, rep.spikes_expected, "spike count");
    assert_eq!(rep.spikes_matched, rep.spikes_expected, "every (index, step) identical");
    assert_eq!(rep.vm_samples, 135 * 100);
    assert_eq!(rep.vm_matched, rep.vm_samples, "V_m bit-equal");
    assert!(rep.states_skipped);
    assert_eq!(rep.synapses, 648);
    assert_eq!(rep.synapses_matched, rep.synapses, "final tsodyks u, x, y equal");
    assert!(rep.all_match());
}

/// The third NEST model on the one engine (issue 28): the same column with `iaf_psc_alpha`
/// neurons (tests/fixtures/nest-lif-alpha-n200), every spike, V_m and final synapse state equal.
#[test]
fn nest_alpha_reference_run_is_reproduced_exactly() {
    use resbench::reservoir::lif::{Lif, LifNeuron, LifParams};
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/nest-lif-alpha-n200");
    let case = LifCase::load(&dir).expect("fixture loads");
    assert_eq!(case.net.membrane.neuron, LifNeuron::IafPscAlpha);
    let rep = case.check().expect("replay runs");
    println!("{rep}");
    assert_eq!(rep.spikes_expected, 71_939);
    assert_eq!(rep.spikes_matched, rep.spikes_expected, "every (index, step) identical");
    assert_eq!(rep.spikes_got, rep.spikes_expected, "spike count");
    assert_eq!(rep.vm_matched, 135 * 100, "V_m bit-equal");
    assert_eq!(rep.synapses_matched, 648, "final tsodyks u, x, y equal");
    assert!(rep.all_match());
    // the fixture is the model's own liquid of seed 1
    let m = Lif::new(LifParams { neuron: LifNeuron::IafPscAlpha, ..LifParams::default() }, 1).unwrap();
    assert!(m.network().synapses().iter().zip(case.net.synapses()).all(|(a, b)| a == b));
    assert_eq!(m.network().currents, case.net.currents);
}

/// The exported network is the one the model runs: the same seed gives the fixture's liquid.
#[test]
fn the_fixture_is_the_default_liquid_of_seed_1() {
    use resbench::reservoir::lif::{Lif, LifParams};
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/nest-lif-n200");
    let case = LifCase::load(&dir).unwrap();
    let m = Lif::new(LifParams::default(), 1).unwrap();
    let net = m.network();
    assert_eq!(net.inh, case.net.inh);
    assert_eq!(net.synapses().len(), case.net.synapses().len());
    assert!(net.synapses().iter().zip(case.net.synapses()).all(|(a, b)| a == b));
    assert_eq!(net.currents, case.net.currents);
    assert_eq!(net.v_init.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), case.net.v_init.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
}

/// A damaged directory is an error naming the file, row and column.
#[test]
fn a_bad_cell_is_named() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/nest-lif-n200");
    let dir = std::env::temp_dir().join(format!("resbench-lif-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for e in std::fs::read_dir(&src).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, dir.join(p.file_name().unwrap())).unwrap();
    }
    let n = std::fs::read_to_string(dir.join("neurons.csv")).unwrap().replacen("0,E,", "0,X,", 1);
    std::fs::write(dir.join("neurons.csv"), n).unwrap();
    let e = LifCase::load(&dir).unwrap_err().to_string();
    std::fs::remove_dir_all(&dir).ok();
    assert!(e.contains("neurons.csv") && e.contains("type"), "{e}");
}

/// The Poisson-input run (tests/fixtures/nest-lif-poisson-n200): NEST fed resbench's input
/// spike times through `spike_generator`s and static synapses; every liquid spike, V_m bit for
/// bit and the final tsodyks states must be reproduced.
#[test]
fn nest_lif_poisson_reference_run_is_reproduced_exactly() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/nest-lif-poisson-n200");
    assert!(is_lif_dir(&dir));
    let case = LifCase::load(&dir).expect("fixture loads");
    assert!(case.net.spike_input);
    assert_eq!(case.inputs.nrows(), 200);
    assert_eq!(case.spikes.len(), 2_781, "input spikes in input_spikes.csv");
    let rep = case.check().expect("replay runs");
    println!("{rep}");
    assert_eq!(rep.spikes_expected, 80_466);
    assert_eq!(rep.spikes_got, rep.spikes_expected, "spike count");
    assert_eq!(rep.spikes_matched, rep.spikes_expected, "every (index, step) identical");
    assert_eq!(rep.vm_matched, 135 * 100, "V_m bit-equal");
    assert_eq!(rep.synapses_matched, 648, "final tsodyks u, x, y equal");
    assert!(rep.all_match());
}

/// The fixture's input spikes are the model's: the same seed and parameters draw exactly the
/// spike steps of input_spikes.csv, through the same synapses.
#[test]
fn the_poisson_fixture_is_the_models_draw() {
    use resbench::reservoir::lif::{Lif, LifInput, LifParams};
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/nest-lif-poisson-n200");
    let case = LifCase::load(&dir).unwrap();
    let m = Lif::new(LifParams { input: LifInput::Poisson, rate_max_hz: 50.0, ..LifParams::default() }, 1).unwrap();
    assert_eq!(m.network().currents, case.net.currents);
    assert!(m.network().currents.iter().all(|c| c.w == if m.network().inh[c.target as usize] { 9000.0 } else { 18000.0 }));
    let ours = m.input_spikes(case.inputs.view());
    assert_eq!(ours.pending, case.spikes.pending);
}
