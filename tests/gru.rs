//! The trained GRU (`kind = "gru"`), checked against properties, not against its own output:
//!
//! * a synthetic task with a known delay dependence, y(t) = u(t − 5) with u i.i.d. U[−1, 1]:
//!   no memory-less model can do better than predicting the mean (MSE = Var u = 1/3, which the
//!   `identity` model with the same ridge readout reaches), while the trained GRU's hidden
//!   states must carry u(t − 5) (stated error: test MSE below 0.005, R² > 0.985; measured 0.0008);
//! * its training curve has one entry per epoch with finite train and held-out MSE, and the
//!   trial keeps the weights of the lowest held-out MSE;
//! * the trained model streams: stepping gives `run`'s states bit for bit;
//! * training sees only the trial's training rows: changing every test row (torques and GRFs)
//!   leaves the trained network, hence the training rows' states, unchanged;
//! * a second training on the same seed and data gives the same weights bit for bit; the counts
//!   are the GRU's formula.

#![cfg(feature = "gru")]

mod common;

use common::inputs::bits;
use ndarray::{s, Array2};
use rand::{RngExt, SeedableRng};
use resbench::data::split::Split;
use resbench::experiment::{run_trial, TrialSpec};
use resbench::readout::Ridge;
use resbench::reservoir::gru::{Gru, GruParams};
use resbench::reservoir::identity::Identity;
use resbench::reservoir::{build, ParamMap, Reservoir, Supervision};

const DELAY: usize = 5;

/// u ~ U[−1, 1] (1 channel) and y(t) = u(t − DELAY) (0 before the start).
fn delay_task(n: usize, seed: u64) -> (Array2<f64>, Array2<f64>) {
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let u = Array2::from_shape_fn((n, 1), |_| r.random_range(-1.0..1.0));
    let y = Array2::from_shape_fn((n, 1), |(t, _)| if t >= DELAY { u[[t - DELAY, 0]] } else { 0.0 });
    (u, y)
}

/// Test MSE of a ridge readout fitted on states[washout..n_train] → y, scored on the rest.
fn readout_mse(states: &Array2<f64>, y: &Array2<f64>, washout: usize, n_train: usize) -> f64 {
    let fit = Ridge { ridge: 1e-6 }.fit(states.slice(s![washout..n_train, ..]), y.slice(s![washout..n_train, ..])).unwrap();
    let pred = fit.predict(states.slice(s![n_train.., ..]));
    let err = &pred - &y.slice(s![n_train.., ..]);
    err.iter().map(|e| e * e).sum::<f64>() / err.len() as f64
}

#[test]
fn a_trained_gru_learns_a_delay_that_no_memoryless_model_can() {
    let (n, n_train) = (3000, 2400);
    let (u, y) = delay_task(n, 11);
    let p = GruParams { hidden: 24, epochs: 40, patience: 8, ..GruParams::default() };
    let gru = Gru::new(&p, 1, 3).unwrap();
    let sup = Supervision { inputs: u.slice(s![..n_train, ..]), targets: y.slice(s![..n_train, ..]) };
    let trained = gru.train(&sup).unwrap();
    let curve = &trained.curve;
    assert!(!curve.is_empty() && curve.len() <= p.epochs);
    assert!(curve.iter().enumerate().all(|(i, e)| e.epoch == i + 1 && e.train_mse.is_finite() && e.val_mse.is_finite() && e.lr > 0.0));
    let best = curve.iter().min_by(|a, b| a.val_mse.total_cmp(&b.val_mse)).unwrap();
    assert_eq!(trained.best_epoch, best.epoch, "the kept weights are the lowest held-out MSE's");
    assert!(curve.last().unwrap().train_mse < 0.5 * curve[0].train_mse, "training reduced the loss: {curve:?}");

    let m = trained.model;
    assert!(!m.trains(), "a trained model runs as a fixed one");
    let gru_mse = readout_mse(&m.run(u.view()).unwrap().states, &y, m.washout(), n_train);
    let id_mse = readout_mse(&Identity::new(1).run(u.view()).unwrap().states, &y, 0, n_train);
    let var = 1.0 / 3.0;
    eprintln!("delay-{DELAY} task: trained GRU test MSE {gru_mse:.5}, identity {id_mse:.5} (Var u = {var:.4}); {} epochs, best {}", curve.len(), best.epoch);
    assert!(id_mse > 0.9 * var, "the memory-less model cannot beat the variance: {id_mse}");
    assert!(gru_mse < 0.005, "the trained GRU should recall u(t − {DELAY}): test MSE {gru_mse}");
    // the untrained GRU at its initial weights is a (poor) random recurrent reservoir
    let untrained = readout_mse(&gru.run(u.view()).unwrap().states, &y, p.washout, n_train);
    eprintln!("untrained GRU (initial weights) test MSE {untrained:.5}");
    assert!(gru_mse < untrained);
}

#[test]
fn the_trained_gru_streams_and_trains_deterministically() {
    let (n, n_train) = (700, 500);
    let (u, y) = delay_task(n, 5);
    let p = GruParams { hidden: 8, epochs: 3, batch: 4, ..GruParams::default() };
    let gru = Gru::new(&p, 1, 9).unwrap();
    let sup = Supervision { inputs: u.slice(s![..n_train, ..]), targets: y.slice(s![..n_train, ..]) };
    let (a, fit) = gru.fit(&sup).unwrap();
    let states = a.run(u.view()).unwrap().states;
    // stepped = batch
    let mut st = a.start().unwrap();
    let mut stepped = Array2::<f64>::zeros(states.dim());
    for t in 0..n {
        st.step(&u.row(t).to_vec(), stepped.row_mut(t).as_slice_mut().unwrap()).unwrap();
    }
    assert_eq!(bits(&stepped), bits(&states), "stepped states of the trained GRU differ from its batch run");
    // the same data and seed → the same weights, bit for bit (a second training, not the memo)
    let init = gru.weights().clone().with_head(1, 9);
    let again = resbench::reservoir::gru::train::fit(init.clone(), &p, &sup, resbench::simd::Simd::chosen().unwrap()).unwrap();
    let wbits = |w: &resbench::reservoir::gru::Weights| [&w.w_ih, &w.w_hh, &w.b_ih, &w.b_hh, &w.w_out, &w.b_out].iter().flat_map(|v| v.iter().map(|x| x.to_bits())).collect::<Vec<_>>();
    assert_eq!(wbits(&again.weights), wbits(&fit.weights));
    assert_eq!(wbits(a.weights()), wbits(&fit.weights));
    // a training row changed: other weights
    let mut u3 = u.clone();
    u3[[100, 0]] += 0.25;
    let sup3 = Supervision { inputs: u3.slice(s![..n_train, ..]), targets: y.slice(s![..n_train, ..]) };
    assert!(wbits(&gru.fit(&sup3).unwrap().1.weights) != wbits(&fit.weights));
}

/// The trial hands the model its training rows only: two datasets that differ in every row after
/// the training part (torques and GRFs) give the same trained network, hence bit-identical
/// states on the training rows; a change inside the training part changes them.
#[test]
fn the_trial_trains_on_the_training_rows_only() {
    let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/synthetic.csv"));
    let ds = resbench::data::csv::read_dataset(path, 1).unwrap();
    let split = Split::chronological(ds.len(), 0.8, 0.0, 10).unwrap();
    let end = split.train.end;
    let mut other = ds.clone();
    other.torques.slice_mut(s![end.., ..]).mapv_inplace(|v| -0.5 * v);
    other.grf.slice_mut(s![end.., ..]).mapv_inplace(|v| 2.0 * v + 1.0);
    let mut inside = ds.clone();
    inside.grf[[end / 2 + 7, 0]] += 5.0;
    let p = resbench::reservoir::params::parse_sets(&["hidden=6", "epochs=3"]).unwrap();
    let model = build("gru", &p, 4).unwrap();
    let states = |d: &resbench::data::Dataset| {
        let spec = TrialSpec { dataset: d, split: split.clone(), ridge: Ridge { ridge: 1e-3 }, rls: None, faults: vec![] };
        run_trial(model.as_ref(), &spec).unwrap().states.slice(s![..end, ..]).to_owned()
    };
    let a = states(&ds);
    assert!(bits(&states(&other)) == bits(&a), "test rows changed the trained network");
    let b = states(&inside);
    eprintln!("max |Δ state| after one training target changed: {:e}", (&b - &a).iter().fold(0.0f64, |m, v| m.max(v.abs())));
    assert!(bits(&b) != bits(&a), "a training target did not change the trained network");
}

#[test]
fn the_trial_trains_the_gru_and_counts_every_trained_parameter() {
    let ds = resbench::data::csv::read_dataset(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/synthetic.csv")), 1).unwrap();
    let mut p = ParamMap::new();
    p.insert("hidden".into(), toml::Value::Integer(6));
    p.insert("epochs".into(), toml::Value::Integer(4));
    let model = build("gru", &p, 2).unwrap();
    assert!(model.trains());
    let split = Split::chronological(ds.len(), 0.8, 0.0, 10).unwrap();
    let spec = TrialSpec { dataset: &ds, split, ridge: Ridge { ridge: 1e-3 }, rls: None, faults: vec![] };
    let o = run_trial(model.as_ref(), &spec).unwrap();
    let (h, d, q) = (6, 12, 4);
    let gru_params = 3 * h * (d + h) + 6 * h + (h + 1) * q;
    let readout = (h + 1) * q;
    assert_eq!(o.trainable_params, gru_params + readout);
    assert!(!o.curve.is_empty() && o.curve.len() <= 4, "{:?}", o.curve);
    assert!(o.timings.train_s > 0.0);
    assert_eq!(o.ops.multiply_adds, ds.len() as u64 * (3 * h * (d + h) + 3 * h) as u64);
    assert!(o.test.mean.mse.is_finite());
    // the trial's states are the trained network's, not the initial weights'
    let inputs = resbench::experiment::trial::trial_inputs(model.as_ref(), &spec).unwrap();
    assert!(bits(&o.states) != bits(&model.run(inputs.view()).unwrap().states), "the trial ran the untrained network");
    assert_eq!((model.neurons(), model.fixed_params(), model.state_dim()), (h, 0, h));
}

#[test]
fn bad_gru_params_and_rows_are_errors_naming_them() {
    for (set, name) in [("hidden=0", "hidden"), ("lr=2.0", "lr"), ("washout=10", "washout"), ("val_frac=0.01", "val_frac"), ("units=5", "units")] {
        let e = build("gru", &resbench::reservoir::params::parse_sets(&[set]).unwrap(), 1).err().unwrap().to_string();
        assert!(e.contains(name), "{set}: {e}");
    }
    let gru = Gru::new(&GruParams::default(), 1, 1).unwrap();
    let (u, y) = delay_task(6, 1);
    let e = gru.train(&Supervision { inputs: u.view(), targets: y.view() }).err().unwrap().to_string();
    assert!(e.contains("gru training rows"), "{e}");
    let mut bad = u.clone();
    bad[[3, 0]] = f64::NAN;
    let e = gru.run(bad.view()).err().unwrap().to_string();
    assert!(e.contains("sample 3"), "{e}");
}
