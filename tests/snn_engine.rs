//! Engine checks against independent references: NEST's f–I curve (docs/nest-semantics.md §2.1), the
//! closed-form response of the 3-state Tsodyks model, and the statistics of connection rules,
//! Poisson trains and redraw distributions.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use resbench::snn::connect::{FixedIndegree, FixedOutdegree, Rule};
use resbench::snn::draw::Dist;
use resbench::snn::izhikevich::{IzhParams, UInit};
use resbench::snn::network::{CurrentConn, NetworkBuilder};
use resbench::snn::poisson::{NoTrains, Poisson, Trains};
use resbench::snn::sim::{simulate, SpikeRecorder};
use resbench::snn::step_current::StepCurrent;
use resbench::snn::tsodyks::TsodyksParams;

/// Rate over 1–11 s of an encoder driven by a constant current through a generator (1 ms delay).
fn encoder_rate(pa: f64) -> f64 {
    let mut b = NetworkBuilder::new(1, IzhParams::default(), UInit::Nest3);
    let g = b.add_generator();
    b.add_current(CurrentConn { gen: g, target: 0, delay: 10, w: 1.0 }).unwrap();
    let net = b.build();
    let gens = vec![StepCurrent::from_stamps(vec![1], vec![pa]).unwrap()];
    let mut rec = SpikeRecorder::new(1);
    simulate(&net, 110_000, &gens, &mut NoTrains, &mut rec).unwrap();
    let n = rec.stamps[0].iter().filter(|&&s| (10_000..110_000).contains(&s)).count();
    n as f64 / 10.0
}

#[test]
fn encoder_f_i_curve_matches_nest() {
    // NEST 3.10 reference table (§2.1): 25 pA → 164.0 Hz, 50 pA → 339.3 Hz, 3 pA → 0 Hz.
    for (pa, hz) in [(25.0, 164.0), (50.0, 339.3), (3.0, 0.0), (10.0, 52.3)] {
        let r = encoder_rate(pa);
        assert!((r - hz).abs() <= 0.1, "{pa} pA: {r} Hz, NEST {hz} Hz");
    }
}

/// Independent steady state of the 3-state model under a regular train of period T (ms), from
/// the analytic solution of dy/dt = −y/τp, dz/dt = y/τp − z/τr, x = 1 − y − z, and the
/// facilitation fixed point u⁺ = U / (1 − (1 − U)·e^{−T/τf}).
fn steady_release(p: &TsodyksParams, period: f64) -> f64 {
    let u_plus = if p.tau_fac == 0.0 { p.big_u } else { p.big_u / (1.0 - (1.0 - p.big_u) * (-period / p.tau_fac).exp()) };
    let (mut x, mut y, mut z) = (1.0f64, 0.0f64, 0.0f64);
    for _ in 0..100_000 {
        let dy = u_plus * x;
        let (xp, yp, zp) = (x - dy, y + dy, z);
        let a = yp * p.tau_rec / (p.tau_psc - p.tau_rec);
        let y2 = yp * (-period / p.tau_psc).exp();
        let z2 = a * (-period / p.tau_psc).exp() + (zp - a) * (-period / p.tau_rec).exp();
        let x2 = 1.0 - y2 - z2;
        let conv = (x2 - x).abs() < 1e-16 && (y2 - y).abs() < 1e-16;
        x = x2;
        y = y2;
        z = z2;
        let _ = xp;
        if conv {
            break;
        }
    }
    u_plus * x
}

#[test]
fn tsodyks_matches_closed_form_response() {
    let w = 7.0;
    // NEST's defaults and the EE class depress (large U, no or 1 ms facilitation); the EI class
    // (U = 0.049, τ_fac = 1790 ms) facilitates: its steady release exceeds the first.
    for (p, period, depresses) in [
        (TsodyksParams { big_u: 0.5, tau_psc: 3.0, tau_fac: 0.0, tau_rec: 800.0, u0: 0.0, x0: 1.0 }, 10.0, true),
        (TsodyksParams { big_u: 0.59, tau_psc: 2.0, tau_fac: 1.0, tau_rec: 813.0, u0: 0.0, x0: 1.0 }, 25.0, true),
        (TsodyksParams { big_u: 0.049, tau_psc: 2.0, tau_fac: 1790.0, tau_rec: 399.0, u0: 0.0, x0: 1.0 }, 50.0, false),
    ] {
        let mut s = p.synapse(0, 10, w);
        let first = s.on_spike(period);
        assert!((first - w * p.big_u).abs() < 1e-15, "first weight of a fresh synapse = w·U");
        let mut last = first;
        for k in 2..=4000 {
            last = s.on_spike(period * k as f64);
        }
        let expect = w * steady_release(&p, period);
        assert!((last - expect).abs() < 1e-9 * w, "steady state {last} vs analytic {expect} ({p:?})");
        if depresses {
            assert!(last < 0.5 * first, "depression: steady {last} vs first {first} ({p:?})");
        } else {
            assert!(last > 1.5 * first, "facilitation: steady {last} vs first {first} ({p:?})");
        }
    }
}

#[test]
fn fixed_degrees_are_exact_and_sources_uniform() {
    let (n_src, n_tgt, k) = (10usize, 40usize, 3usize);
    let mut counts_in = vec![0f64; n_src];
    let mut counts_out = vec![0f64; n_tgt];
    for seed in 0..100u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let pairs = FixedIndegree { k }.connect(n_src, n_tgt, &mut rng).unwrap();
        let mut indeg = vec![0usize; n_tgt];
        for (s, t) in &pairs {
            indeg[*t as usize] += 1;
            counts_in[*s as usize] += 1.0;
        }
        assert!(indeg.iter().all(|&d| d == k));
        let pairs = FixedOutdegree { k }.connect(n_src, n_tgt, &mut rng).unwrap();
        let mut outdeg = vec![0usize; n_src];
        for (s, t) in &pairs {
            outdeg[*s as usize] += 1;
            counts_out[*t as usize] += 1.0;
        }
        assert!(outdeg.iter().all(|&d| d == k));
    }
    let chi2 = |c: &[f64]| {
        let e = c.iter().sum::<f64>() / c.len() as f64;
        c.iter().map(|o| (o - e) * (o - e) / e).sum::<f64>()
    };
    // χ² critical values at p = 0.001: df 9 → 27.88, df 39 → 72.05.
    assert!(chi2(&counts_in) < 27.88, "in-degree sources not uniform: {}", chi2(&counts_in));
    assert!(chi2(&counts_out) < 72.05, "out-degree targets not uniform: {}", chi2(&counts_out));
    // NEST defaults: autapses and multapses occur.
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let pairs = FixedIndegree { k: 20 }.connect(5, 5, &mut rng).unwrap();
    assert!(pairs.iter().any(|(s, t)| s == t));
}

#[test]
fn poisson_counts_have_rate_and_unit_fano_factor() {
    let (n, steps) = (20usize, 200_000u64);
    let rate = 1000.0; // λ = 0.1 per 0.1 ms step
    let mut p = Poisson::new(n, rate, 0.1, 1, ChaCha8Rng::seed_from_u64(3));
    let bin = 1000u64; // 100 ms
    let mut bins = vec![0f64; n * (steps / bin) as usize];
    let (mut total, mut multi, mut events) = (0f64, 0usize, 0usize);
    for k in 0..n {
        while let Some((s, m)) = p.next_event(k) {
            assert!(s >= 1, "inactive in step 0");
            if s >= steps {
                break;
            }
            bins[k * (steps / bin) as usize + (s / bin) as usize] += m as f64;
            total += m as f64;
            events += 1;
            multi += (m > 1) as usize;
        }
    }
    let expect = rate * 0.1e-3 * (steps - 1) as f64 * n as f64;
    assert!((total / expect - 1.0).abs() < 0.01, "rate: {total} vs {expect}");
    let mean = bins.iter().sum::<f64>() / bins.len() as f64;
    let var = bins.iter().map(|b| (b - mean) * (b - mean)).sum::<f64>() / (bins.len() - 1) as f64;
    assert!((var / mean - 1.0).abs() < 0.08, "Fano factor {}", var / mean);
    // P(n ≥ 2 | n ≥ 1) = (1 − e^−λ − λe^−λ) / (1 − e^−λ) for λ = 0.1 ≈ 0.0492.
    let l: f64 = 0.1;
    let pm = (1.0 - (-l).exp() - l * (-l).exp()) / (1.0 - (-l).exp());
    assert!((multi as f64 / events as f64 - pm).abs() < 0.004, "multiplicity share {}", multi as f64 / events as f64);
}

#[test]
fn redraw_stays_in_bounds_with_truncated_normal_moments() {
    let d = Dist::Redraw { mean: 5.0, std: 10.0, min: 3.0, max: 200.0 };
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let xs: Vec<f64> = (0..200_000).map(|_| d.sample(&mut rng, "d").unwrap()).collect();
    assert!(xs.iter().all(|&x| (3.0..=200.0).contains(&x)));
    // Truncated normal, α = −0.2, β = 19.5: φ(α) = 0.3910426939754559, 1 − Φ(α) = 0.5792597094391030.
    let (phi, z, a) = (0.3910426939754559, 0.5792597094391030, -0.2);
    let lam = phi / z;
    let mean = 5.0 + 10.0 * lam;
    let var = 100.0 * (1.0 + a * lam - lam * lam);
    let m = xs.iter().sum::<f64>() / xs.len() as f64;
    let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / xs.len() as f64;
    assert!((m - mean).abs() < 0.05, "mean {m} vs {mean}");
    assert!((v / var - 1.0).abs() < 0.02, "var {v} vs {var}");
    let u = Dist::Uniform { min: 125.0, max: 375.0 };
    let us: Vec<f64> = (0..100_000).map(|_| u.sample(&mut rng, "u").unwrap()).collect();
    assert!(us.iter().all(|&x| (125.0..375.0).contains(&x)));
    assert!((us.iter().sum::<f64>() / us.len() as f64 - 250.0).abs() < 1.0);
    let hopeless = Dist::Redraw { mean: 0.0, std: 1.0, min: 50.0, max: 60.0 };
    assert!(hopeless.validate("x").is_err());
    assert!(hopeless.sample(&mut rng, "x").is_err(), "error after 1000 redraws");
}
