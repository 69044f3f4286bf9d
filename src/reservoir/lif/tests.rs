//! Model-level checks: the synapse against the Tsodyks–Markram recursion, the run's protocol and
//! determinism, and the stepper.

use ndarray::Array2;

use super::*;
use crate::snn::tsodyks::TsodyksParams;

/// With τ_psc ≪ Δ the 3-state `tsodyks_synapse` reduces to the Markram et al. (1998) recursion
/// for a regular train: u₁ = U, u_{n+1} = U + u_n(1 − U)e^{−Δ/F}, R₁ = 1,
/// R_{n+1} = 1 + (R_n − u_n R_n − 1)e^{−Δ/D}, PSC amplitude A·u_n·R_n (up to O(τ_psc/D)).
#[test]
fn synapse_follows_the_tsodyks_markram_recursion() {
    for (big_u, d, f) in [(0.5, 1100.0, 50.0), (0.05, 125.0, 1200.0), (0.25, 700.0, 20.0), (0.32, 144.0, 60.0)] {
        let tp = TsodyksParams { big_u, tau_psc: 1e-3, tau_fac: f, tau_rec: d, u0: 0.0, x0: 1.0 };
        let mut syn = tp.synapse(0, 1, 30_000.0);
        let (mut u, mut r) = (big_u, 1.0);
        let mut t = 10.0;
        for (n, dt) in [20.0, 20.0, 5.0, 50.0, 3.0, 3.0, 200.0, 10.0, 1.0].into_iter().enumerate() {
            let got = syn.on_spike(t);
            let want = 30_000.0 * u * r;
            // the 3-state model recovers through z with a lag τ_psc: an O(τ_psc/D) difference
            assert!((got - want).abs() <= 10.0 * 1e-3 / d * want.abs(), "U {big_u}, spike {n}: {got} vs {want}");
            let (ef, ed) = ((-dt / f).exp(), (-dt / d).exp());
            let u_next = big_u + u * (1.0 - big_u) * ef;
            r = 1.0 + (r - u * r - 1.0) * ed;
            u = u_next;
            t += dt;
        }
    }
}

fn ramp(n: usize) -> Array2<f64> {
    Array2::from_shape_fn((n, 12), |(k, c)| 25.0 + 25.0 * (((k * 7 + c * 3) % 11) as f64 / 5.0 - 1.0))
}

#[test]
fn runs_are_deterministic_and_the_column_is_active() {
    let m = Lif::new(LifParams::default(), 3).unwrap();
    let x = ramp(40);
    let a = m.run(x.view()).unwrap();
    let b = m.run(x.view()).unwrap();
    assert_eq!(a.states.shape(), &[40, 135]);
    let bits = |s: &Array2<f64>| s.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.states), bits(&b.states));
    let stamps = m.spike_stamps(x.view()).unwrap();
    let dur_s = m.steps_for(40) as f64 * 1e-4;
    let rate = stamps.iter().map(|s| s.len()).sum::<usize>() as f64 / 135.0 / dur_s;
    assert!(rate > 1.0 && rate < 200.0, "mean rate {rate} Hz");
    assert!(a.ops.synaptic_events > 0 && a.ops.neuron_updates == 135 * m.steps_for(40));
    // a different seed is a different column
    let other = Lif::new(LifParams::default(), 4).unwrap();
    assert_ne!(bits(&other.run(x.view()).unwrap().states), bits(&a.states));
}

/// The whole liquid gives the same states and synapse states on every compiled level of the
/// neuron pass (the pass itself is checked lane by lane in `pass.rs`).
#[test]
fn every_simd_level_gives_the_same_run() {
    let x = ramp(30);
    let bits = |s: &Array2<f64>| s.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    let runs: Vec<(Vec<u64>, u64)> = crate::simd::Simd::available()
        .into_iter()
        .map(|simd| {
            let r = Lif::new(LifParams::default(), 5).unwrap().with_simd(simd).run(x.view()).unwrap();
            (bits(&r.states), r.ops.synaptic_events)
        })
        .collect();
    assert!(runs.len() >= 2, "scalar and baseline at least");
    assert!(runs.iter().all(|r| *r == runs[0]), "levels differ");
    assert!(runs[0].1 > 0);
}

#[test]
fn stepper_gives_the_batch_states_for_both_readouts() {
    for state in [LifState::Filtered, LifState::Vm] {
        let m = Lif::new(LifParams { state, ..LifParams::default() }, 9).unwrap();
        let x = ramp(12);
        let batch = m.run(x.view()).unwrap().states;
        let mut st = m.start().unwrap();
        let mut row = vec![0.0; 135];
        for k in 0..12 {
            st.step(x.row(k).as_slice().unwrap(), &mut row).unwrap();
            let want: Vec<u64> = batch.row(k).iter().map(|v| v.to_bits()).collect();
            assert_eq!(row.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), want, "{state:?} sample {k}");
        }
    }
}

#[test]
fn poisson_stepper_gives_the_batch_states() {
    for state in [LifState::Filtered, LifState::Vm] {
        let m = Lif::new(LifParams { state, input: LifInput::Poisson, ..LifParams::default() }, 9).unwrap();
        let x = ramp(16);
        let batch = m.run(x.view()).unwrap().states;
        let mut st = m.start().unwrap();
        let mut row = vec![0.0; 135];
        for k in 0..16 {
            st.step(x.row(k).as_slice().unwrap(), &mut row).unwrap();
            let want: Vec<u64> = batch.row(k).iter().map(|v| v.to_bits()).collect();
            assert_eq!(row.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), want, "{state:?} sample {k}");
        }
    }
}

/// The input spike counts follow the rate law: per channel and sample, Binomial(500, r·h) with
/// r = rate_min + (rate_max − rate_min)·x/50; pooled over samples of one level, the mean count
/// is within 5 standard errors, and the spikes of sample k lie in its span.
#[test]
fn poisson_input_counts_follow_the_rate_of_the_torque() {
    let p = LifParams { input: LifInput::Poisson, rate_min_hz: 20.0, rate_max_hz: 220.0, ..LifParams::default() };
    let m = Lif::new(p, 2).unwrap();
    let n = 400;
    let x = Array2::from_shape_fn((n, 12), |(_, c)| c as f64 * 50.0 / 11.0);
    let sp = m.input_spikes(x.view());
    for (c, q) in sp.pending.iter().enumerate() {
        let rate = 20.0 + 200.0 * c as f64 / 11.0;
        let pr = rate * 1e-4;
        let (lo, hi) = (m.spike_span(0).0, m.spike_span(n - 1).1);
        assert!(q.iter().all(|&s| s >= lo && s < hi));
        let mean = q.len() as f64 / n as f64;
        let se = (500.0 * pr * (1.0 - pr) / n as f64).sqrt();
        assert!((mean - 500.0 * pr).abs() < 5.0 * se, "channel {c}: {mean} vs {}", 500.0 * pr);
    }
    // the spans tile the run: sample k's starts at the readout of sample k − 1
    assert_eq!(m.spike_span(1).0, m.readout_stamp(0));
    assert_eq!(m.spike_span(0).1, m.spike_span(1).0);
    // more drive → more liquid spikes than with the same column's rate 0 input
    let quiet = Lif::new(LifParams { input: LifInput::Poisson, rate_max_hz: 0.0, ..LifParams::default() }, 2).unwrap();
    let count = |l: &Lif| l.spike_stamps(x.view()).unwrap().iter().map(Vec::len).sum::<usize>();
    assert!(count(&m) > count(&quiet) + 1000);
    assert!(quiet.input_spikes(x.view()).is_empty());
}

#[test]
fn bad_parameters_are_named() {
    let e = crate::reservoir::build("maass", &crate::reservoir::params::parse_sets(&["input=poisson", "rate_min_hz=300"]).unwrap(), 1).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("rate_min_hz"), "{e}");
    let e = crate::reservoir::build("maass", &crate::reservoir::params::parse_sets(&["rate_max_hz=20000"]).unwrap(), 1).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("rate_max_hz"), "{e}");
    let e = crate::reservoir::build("maass", &crate::reservoir::params::parse_sets(&["v_reset_mv=16"]).unwrap(), 1).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("v_reset_mv"), "{e}");
    let e = crate::reservoir::build("maass", &crate::reservoir::params::parse_sets(&["lambda=-1"]).unwrap(), 1).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("lambda"), "{e}");
    let m = Lif::new(LifParams::default(), 1).unwrap();
    let mut x = ramp(3);
    x[[1, 2]] = f64::NAN;
    assert!(m.run(x.view()).unwrap_err().to_string().contains("lif inputs"));
}
