//! Export of a built LSM and one run's inputs and noise as a network directory in the format of
//! `tests/fixtures/nest-replay-n200/` (its README), so that `scripts/peers/nest_lsm.py` can run
//! the same network in NEST 3.10 and `resbench replay` can compare (docs/nest-semantics.md §2.3).
//!
//! * `connections.csv`: pre, post, synapse_model, weight, delay_ms (steps·h, on the grid), and
//!   for `tsodyks_synapse` U, u, x, y, tau_psc, tau_fac, tau_rec. Rows: encoder → liquid static
//!   synapses, generator → encoder currents (`gen{c}`), noise connections (`noise{j}`, j the
//!   liquid index: E then I), tsodyks synapses; within one presynaptic neuron in insertion order,
//!   so the loader rebuilds the same CSR lists (and the same summation order).
//! * `noise_spikes.csv`: target, stamp_step, time_ms, multiplicity: exactly the Poisson events
//!   [`Lsm::run`] draws for its seed (`seed::rng(seed, Noise)`), recorded by running the same
//!   simulation with a logging train source (the trains share one stream, so the draws are
//!   recorded in the order the run consumes them); events emitted in step m have stamp m + 1.
//! * `input.csv`: the n × 12 generator amplitudes (pA), shortest round-trip decimal.
//! * `meta.json`: the protocol (`args`: stim_interval, stim_length, readout_delay, tau, gap,
//!   u_init, seed, noise_rate, resolution, …), n_patterns, n_steps, t0_ms, t_sim_ms,
//!   readout_window_ms, izhikevich {a, b, c, d}.

use std::fmt::Write as _;
use std::path::Path;

use ndarray::{Array2, ArrayView2};

use crate::atomic_file;
use crate::data::dataset::Dataset;
use crate::data::encoding::Encoding;
use crate::error::{Error, Result};
use crate::reservoir::lsm::params::Gap;
use crate::reservoir::lsm::stimulus::protocol_generators;
use crate::reservoir::lsm::Lsm;
use crate::reservoir::{check_inputs, Reservoir};
use crate::seed::{self, Purpose};
use crate::snn::izhikevich::UInit;
use crate::snn::liquid_state::LiquidState;
use crate::snn::poisson::{Poisson, Trains};
use crate::snn::sim::simulate;
use crate::snn::time::{stamp_ms, H};

use super::fixture::repr as f;

/// Fraction of the exported samples the encoding is fitted on (the harness's training part).
pub const FIT_FRAC: f64 = 0.8;

/// What [`export`] wrote.
#[derive(Debug, Clone)]
pub struct Exported {
    /// Patterns (input rows).
    pub n_patterns: usize,
    /// Steps simulated.
    pub n_steps: u64,
    /// Rows of connections.csv.
    pub connections: usize,
    /// Noise events (rows of noise_spikes.csv).
    pub noise_events: usize,
    /// Spikes of the run that drew the noise.
    pub spikes: u64,
}

/// The first `n` torque samples of `ds`, encoded with [`Encoding::CURRENT_PA`] fitted on the
/// first ⌊0.8·n⌋ of them (as the harness fits on its training part).
pub fn encode_head(ds: &Dataset, n: usize) -> Result<Array2<f64>> {
    if n < 2 || n > ds.len() {
        return Err(Error::param("patterns", n, &format!("2 ..= {} (the dataset's samples)", ds.len())));
    }
    let fit = ((FIT_FRAC * n as f64).floor() as usize).max(1);
    let enc = Encoding::CURRENT_PA.fit_on(ds.torques.view(), 0..fit);
    Ok(enc.apply(ds.torques.slice(ndarray::s![..n, ..])))
}

/// A [`Trains`] source that logs every event it hands out.
struct Logged<T> {
    inner: T,
    events: Vec<(usize, u64, u32)>,
}

impl<T: Trains> Trains for Logged<T> {
    fn next_event(&mut self, k: usize) -> Option<(u64, u32)> {
        let e = self.inner.next_event(k);
        if let Some((s, m)) = e {
            self.events.push((k, s, m));
        }
        e
    }
}

/// Write `lsm` with `inputs` (n × 12, pA) to `dir` in the fixture format.
pub fn export(lsm: &Lsm, inputs: ArrayView2<f64>, dir: &Path) -> Result<Exported> {
    check_inputs(lsm, inputs)?;
    let p = lsm.params();
    let net = lsm.network();
    let n = inputs.nrows();
    let n_in = lsm.input_dim();
    let labels = lsm.labels();
    let (first, interval, n_steps) = lsm.schedule(n);

    // the run, with the noise logged
    let gens = protocol_generators(inputs, n_in, p.t0_ms, p.stim_interval_ms, p.stim_length_ms, p.gap == Gap::Hold)?;
    let window = crate::snn::time::ms_to_steps(p.state_window_ms) as u64;
    let mut state = LiquidState::new(lsm.readout_neurons(), net.neurons(), first, interval, n, window, p.state_tau_ms);
    let poisson = Poisson::new(net.external().len(), p.noise_rate_hz, H, 1, seed::rng(lsm.seed(), Purpose::Noise));
    let mut trains = Logged { inner: poisson, events: Vec::new() };
    let out = simulate(net, n_steps, &gens, &mut trains, &mut state)?;
    let mut events: Vec<(usize, u64, u32)> = trains.events.into_iter().filter(|e| e.1 < n_steps).collect();
    events.sort_unstable();

    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let delay_ms = |d: u32| f(d as f64 * H);

    // connections.csv
    let mut c = String::from("pre,post,synapse_model,weight,delay_ms,U,u,x,y,tau_psc,tau_fac,tau_rec\n");
    let mut rows = 0usize;
    for j in 0..net.neurons() {
        for st in net.static_out(j) {
            let _ = writeln!(c, "{},{},static_synapse,{},{},,,,,,,", labels[j], labels[st.target as usize], f(st.w), delay_ms(st.delay));
            rows += 1;
        }
    }
    for cc in net.currents() {
        let _ = writeln!(c, "gen{},{},static_synapse,{},{},,,,,,,", cc.gen, labels[cc.target as usize], f(cc.w), delay_ms(cc.delay));
        rows += 1;
    }
    for e in net.external() {
        let t = e.target as usize;
        if t < n_in {
            return Err(Error::param("noise target", t, "a liquid neuron"));
        }
        let _ = writeln!(c, "noise{},{},static_synapse,{},{},,,,,,,", t - n_in, labels[t], f(e.w), delay_ms(e.delay));
        rows += 1;
    }
    let tso = net.tsodyks();
    for j in 0..net.neurons() {
        for s in &tso[net.tsodyks_range(j)] {
            let _ = writeln!(
                c,
                "{},{},tsodyks_synapse,{},{},{},{},{},{},{},{},{}",
                labels[j], labels[s.target as usize], f(s.w), delay_ms(s.delay),
                f(s.big_u), f(s.u), f(s.x), f(s.y), f(s.tau_psc), f(s.tau_fac), f(s.tau_rec)
            );
            rows += 1;
        }
    }
    atomic_file::write(&dir.join("connections.csv"), c.as_bytes())?;

    // noise_spikes.csv
    let mut ns = String::from("target,stamp_step,time_ms,multiplicity\n");
    for &(k, step, m) in &events {
        let stamp = step + 1;
        let t = (stamp_ms(stamp) * 1e10).round() / 1e10;
        let _ = writeln!(ns, "{},{},{},{}", labels[net.external()[k].target as usize], stamp, f(t), m);
    }
    atomic_file::write(&dir.join("noise_spikes.csv"), ns.as_bytes())?;

    // input.csv
    let mut inp = String::with_capacity(n * 12 * 20);
    for row in inputs.rows() {
        let cells: Vec<String> = row.iter().map(|v| format!("{v}")).collect();
        let _ = writeln!(inp, "{}", cells.join(","));
    }
    atomic_file::write(&dir.join("input.csv"), inp.as_bytes())?;

    // meta.json
    let izh = p.izh();
    let meta = serde_json::json!({
        "exported_by": format!("resbench {} export-lsm", env!("CARGO_PKG_VERSION")),
        "args": {
            "seed": lsm.seed(),
            "threads": 1,
            "resolution": H,
            "stim_interval": p.stim_interval_ms,
            "stim_length": p.stim_length_ms,
            "readout_delay": p.readout_delay_ms,
            "tau": p.state_tau_ms,
            "window": p.state_window_ms,
            "gap": if p.gap == Gap::Hold { "hold" } else { "zero" },
            "gen_delay": p.gen_delay_ms,
            "noise": "replay",
            "noise_rate": p.noise_rate_hz,
            "u_init": if p.u_init == UInit::Nest2 { "nest2" } else { "nest3" },
        },
        "n_exc": p.n_exc,
        "n_inh": p.n_inh,
        "n_patterns": n,
        "t0_ms": p.t0_ms,
        "t_sim_ms": n_steps as f64 * H,
        "n_steps": n_steps,
        "readout_window_ms": p.state_window_ms,
        "izhikevich": { "a": izh.a, "b": izh.b, "c": izh.c, "d": izh.d },
        "resbench_spikes": out.stats.spikes,
    });
    let text = serde_json::to_string_pretty(&meta).map_err(|e| Error::data(dir, e.to_string()))?;
    atomic_file::write(&dir.join("meta.json"), text.as_bytes())?;
    Ok(Exported { n_patterns: n, n_steps, connections: rows, noise_events: events.len(), spikes: out.stats.spikes })
}
