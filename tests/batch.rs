//! The batch path (`snn::batch`: K networks with their neuron state as one structure of arrays;
//! `Reservoir::run_batch`, `reservoir::run_all`) against one run at a time: for networks that
//! differ in size, neuron parameters, seed, input length and SIMD level, every state, count,
//! spike stamp and final synapse state is bit for bit the single run's.

mod common;

use common::inputs::bits;
use ndarray::Array2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use resbench::reservoir::esn::{Esn, EsnParams};
use resbench::reservoir::lsm::stimulus::protocol_generators;
use resbench::reservoir::lsm::{Lsm, LsmParams};
use resbench::reservoir::{run_all, Reservoir};
use resbench::simd::Simd;
use resbench::snn::batch::{simulate_all_on, Job};
use resbench::snn::poisson::Poisson;
use resbench::snn::sim::{simulate_on, SpikeRecorder};
use resbench::snn::time::H;

fn currents(n: usize, d: usize, seed: u64) -> Array2<f64> {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    Array2::from_shape_fn((n, d), |_| r.random_range(0.0..50.0))
}

/// Different liquids (paper, small, larger with E+I readout and last-spike states), seeds and
/// input lengths, so the runs end at different steps.
fn mixed_lsms(simd: Simd) -> Vec<(Lsm, Array2<f64>)> {
    let cases = [(14, 4, false, 1u64, 60usize), (2, 1, false, 7, 45), (30, 8, true, 3, 80), (14, 4, false, 2, 60)];
    cases
        .iter()
        .enumerate()
        .map(|(i, &(n_exc, n_inh, last, seed, n))| {
            let mut p = LsmParams { n_exc, n_inh, readout_inh: last, ..LsmParams::default() };
            if last {
                p.state = resbench::reservoir::lsm::params::StateKind::LastSpike;
            }
            (Lsm::new(p, seed).unwrap().with_simd(simd), currents(n, 12, 100 + i as u64))
        })
        .collect()
}

#[test]
fn lsm_batch_is_every_single_run_on_every_simd_level() {
    for simd in Simd::available() {
        let models = mixed_lsms(simd);
        let group: Vec<(&dyn Reservoir, _)> = models.iter().map(|(m, x)| (m as &dyn Reservoir, x.view())).collect();
        let batch = models[0].0.run_batch(&group).expect("LSMs on one level batch").unwrap();
        assert_eq!(batch.len(), models.len());
        for ((m, x), b) in models.iter().zip(&batch) {
            let single = m.run(x.view()).unwrap();
            assert_eq!(bits(&b.states), bits(&single.states), "{} states differ on {}", m.params().n_exc, simd.name());
            assert_eq!(b.ops, single.ops, "{} counts differ on {}", m.params().n_exc, simd.name());
            assert!(single.ops.synaptic_events > 0, "the liquid is not silent: the test compares something");
        }
    }
}

/// Networks of one size whose neuron parameters differ (a grid or a search over the neuron):
/// the batch updates them in one array with each block's own parameters, and consecutive
/// blocks with the same parameters in one loop; every network keeps its single run's bits.
#[test]
fn lsm_batch_with_different_neuron_parameters_is_every_single_run() {
    let x = currents(70, 12, 21);
    let variants = [(0.02, 2.0, 1u64), (0.02, 2.0, 2), (0.1, 2.0, 3), (0.02, 8.0, 4), (0.02, 8.0, 5), (0.02, 2.0, 6)];
    for simd in Simd::available() {
        let models: Vec<Lsm> = variants
            .iter()
            .map(|&(a, d, seed)| Lsm::new(LsmParams { izh_a: a, izh_d: d, ..LsmParams::default() }, seed).unwrap().with_simd(simd))
            .collect();
        let group: Vec<(&dyn Reservoir, _)> = models.iter().map(|m| (m as &dyn Reservoir, x.view())).collect();
        let batch = models[0].run_batch(&group).expect("LSMs on one level batch").unwrap();
        let mut differ = false;
        for (k, (m, b)) in models.iter().zip(&batch).enumerate() {
            let single = m.run(x.view()).unwrap();
            assert_eq!(bits(&b.states), bits(&single.states), "network {k} on {}", simd.name());
            assert_eq!(b.ops, single.ops, "network {k} on {}", simd.name());
            differ |= k > 0 && bits(&b.states) != bits(&batch[0].states);
        }
        assert!(differ, "the networks differ, so a mix-up between blocks would show");
    }
}

#[test]
fn engine_batch_keeps_spikes_counts_and_synapse_states() {
    let simd = Simd::best();
    let models: Vec<Lsm> = (1..=3).map(|s| Lsm::new(LsmParams::default(), s).unwrap()).collect();
    let x = currents(40, 12, 9);
    let gens = protocol_generators(x.view(), 12, 20.0, 60.0, 50.0, false).unwrap();
    let steps = [24_000u64, 20_000, 24_010];
    let noise = |k: usize| Poisson::new(models[k].network().external().len(), 1000.0, H, 1, ChaCha8Rng::seed_from_u64(k as u64));
    let jobs: Vec<Job> = models.iter().zip(steps).map(|(m, n_steps)| Job { net: m.network(), n_steps, gens: &gens }).collect();
    let mut trains: Vec<Poisson> = (0..3).map(noise).collect();
    let mut recs: Vec<SpikeRecorder> = models.iter().map(|m| SpikeRecorder::new(m.network().neurons())).collect();
    let outs = simulate_all_on(simd, &jobs, &mut trains, &mut recs).unwrap();
    for (k, m) in models.iter().enumerate() {
        let mut rec = SpikeRecorder::new(m.network().neurons());
        let one = simulate_on(simd, m.network(), steps[k], &gens, &mut noise(k), &mut rec).unwrap();
        assert_eq!(outs[k].stats, one.stats, "network {k}");
        assert!(one.stats.spikes > 0);
        assert_eq!(recs[k].stamps, rec.stamps, "network {k}: spike stamps");
        assert_eq!(outs[k].tsodyks, one.tsodyks, "network {k}: final tsodyks states");
    }
}

#[test]
fn a_mixed_group_falls_back_and_an_error_stays_with_its_run() {
    let lsm = Lsm::new(LsmParams::default(), 1).unwrap();
    let esn = Esn::new(&EsnParams { units: 20, ..EsnParams::default() }, 12, 1).unwrap();
    let x = currents(30, 12, 4);
    let bad = currents(30, 5, 4);
    // a group the LSM cannot batch (an ESN in it): one at a time, same results
    let group: Vec<(&dyn Reservoir, _)> = vec![(&lsm, x.view()), (&esn, x.view())];
    assert!(lsm.run_batch(&group).is_none());
    let runs = run_all(&group);
    assert_eq!(bits(&runs[0].as_ref().unwrap().states), bits(&lsm.run(x.view()).unwrap().states));
    assert_eq!(bits(&runs[1].as_ref().unwrap().states), bits(&esn.run(x.view()).unwrap().states));
    // wrong input width in the second run: that run's error, the first still runs
    let group: Vec<(&dyn Reservoir, _)> = vec![(&lsm, x.view()), (&lsm, bad.view())];
    let runs = run_all(&group);
    assert_eq!(bits(&runs[0].as_ref().unwrap().states), bits(&lsm.run(x.view()).unwrap().states));
    let e = runs[1].as_ref().unwrap_err().to_string();
    assert!(e.contains('5') && e.contains("12"), "{e}");
}
