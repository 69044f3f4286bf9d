//! The NEST 3.10 reference run (tests/fixtures/nest-replay-n200, docs/nest-semantics.md §2.3): the same
//! library code as `resbench replay` must reproduce every spike, V_m/U_m bit for bit, the states
//! within 1e-12 and the final tsodyks states bit for bit.

use std::path::Path;

use resbench::nest::replay::Case;

#[test]
fn nest_reference_run_is_reproduced_exactly() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/nest-replay-n200");
    let case = Case::load(&dir).expect("fixture loads");
    assert_eq!(case.n_steps, 120_010);
    assert_eq!(case.net.neurons(), 30);
    let rep = case.check().expect("replay runs");
    println!("{rep}");
    assert_eq!(rep.spikes_expected, 46_370);
    assert_eq!(rep.spikes_got, rep.spikes_expected, "spike count");
    assert_eq!(rep.spikes_matched, rep.spikes_expected, "every (index, step) identical");
    assert_eq!(rep.vm_samples, 15_000);
    assert_eq!(rep.vm_matched, rep.vm_samples, "V_m/U_m bit-equal");
    assert_eq!(rep.states, 2 * 200 * 14);
    assert_eq!(rep.states_matched, rep.states, "states within 1e-12 (max {})", rep.max_state_err);
    assert_eq!(rep.synapses, 54);
    assert_eq!(rep.synapses_matched, rep.synapses, "final tsodyks u, x, y equal");
    assert!(rep.all_match());
}

/// Without `vm_first50ms.csv` the replay still compares spikes, states and synapses, and says it
/// skipped the V_m samples.
#[test]
fn a_directory_without_vm_samples_is_replayed_and_says_so() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/nest-replay-n200");
    let dir = std::env::temp_dir().join(format!("resbench-replay-novm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for e in std::fs::read_dir(&src).unwrap() {
        let p = e.unwrap().path();
        if p.file_name().is_some_and(|n| n != "vm_first50ms.csv") && p.is_file() {
            std::fs::copy(&p, dir.join(p.file_name().unwrap())).unwrap();
        }
    }
    let rep = Case::load(&dir).expect("fixture loads").check().expect("replay runs");
    std::fs::remove_dir_all(&dir).ok();
    assert!(rep.vm_skipped && rep.vm_samples == 0);
    assert_eq!(rep.spikes_matched, 46_370);
    assert_eq!(rep.states_matched, rep.states);
    assert!(rep.all_match());
    assert!(rep.to_string().contains("skipped"), "{rep}");
}
