//! Replay of a NEST reference directory (the format of `tests/fixtures/nest-replay-n200/`, see
//! its README): build the network from `connections.csv`, drive the generators with `input.csv`
//! on the protocol of `meta.json` (docs/models.md §2.2), inject `noise_spikes.csv` through each
//! target's noise connection, run, and compare with NEST's outputs: `spikes.csv` (every index and
//! stamp), `vm_first50ms.csv` (V_m/U_m bit for bit; optional, skipped with a note when absent),
//! `states.csv` / `states_last.csv` (within [`STATE_TOL`]) and `connections_final.csv` (tsodyks
//! u, x, y bit for bit).
//!
//! Neuron indices follow the fixture: enc0… first, then E0…, then I0…; generator c is `gen{c}`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Error, Result};
use crate::reservoir::lsm::stimulus::protocol_generators;
use crate::snn::izhikevich::{IzhParams, UInit};
use crate::snn::liquid_state::LiquidState;
use crate::snn::network::{CurrentConn, ExtConn, Network, NetworkBuilder};
use crate::snn::poisson::Replayed;
use crate::snn::sim::simulate;
use crate::snn::static_synapse::Static;
use crate::snn::step_current::StepCurrent;
use crate::snn::time::{delay_steps, ms_to_steps};
use crate::snn::tsodyks::Tsodyks;

use super::fixture::{self, cell, matrix, table, Meta};
pub use super::report::{Report, STATE_TOL};
use super::report::Wording;
use super::trace::{Trace, VmSample};

/// Population index of a label (`enc3`, `E0`, `I2`, `gen4`, `noise7`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Label {
    Gen(u32),
    Enc(u32),
    E(u32),
    I(u32),
    Noise(u32),
}

fn parse_label(s: &str, file: &Path, row: usize, column: &str) -> Result<Label> {
    let num = |p: &str| s[p.len()..].parse::<u32>().ok();
    let l = if s.starts_with("gen") { num("gen").map(Label::Gen) }
        else if s.starts_with("enc") { num("enc").map(Label::Enc) }
        else if s.starts_with("noise") { num("noise").map(Label::Noise) }
        else if s.starts_with('E') { num("E").map(Label::E) }
        else if s.starts_with('I') { num("I").map(Label::I) }
        else { None };
    l.ok_or_else(|| cell(file, row, column, format!("unknown label `{s}`")))
}

/// Columns of `connections.csv`: the synapse, then its tsodyks state and constants ([`STP`],
/// empty for a static synapse).
const CONN: [&str; 5] = ["pre", "post", "synapse_model", "weight", "delay_ms"];
const STP: [&str; 7] = ["U", "u", "x", "y", "tau_psc", "tau_fac", "tau_rec"];

/// A row of `connections.csv`.
#[derive(Deserialize)]
struct Conn {
    pre: String,
    post: String,
    model: String,
    weight: f64,
    delay_ms: f64,
    stp: [Option<f64>; 7],
}

/// A row of `noise_spikes.csv`: target, stamp, multiplicity (1 where the column is absent).
#[derive(Deserialize)]
struct Noise {
    target: String,
    stamp_step: u64,
    multiplicity: Option<u32>,
}

/// A row of `vm_first50ms.csv`: the sample at time_ms = (m + 1)·h is the state after step m.
#[derive(Deserialize)]
struct Vm {
    index: usize,
    time_ms: f64,
    v: f64,
    u: f64,
}

/// A loaded reference directory.
#[derive(Debug, Clone)]
pub struct Case {
    /// The directory.
    pub dir: PathBuf,
    /// The network.
    pub net: Network,
    /// Generators driven by the input.
    pub gens: Vec<StepCurrent>,
    /// Recorded noise events per external connection.
    pub noise: Vec<Vec<(u64, u32)>>,
    /// Steps to simulate.
    pub n_steps: u64,
    /// Readout neurons (state columns).
    pub readout: Vec<usize>,
    /// Readout stamps: first, interval, count; window (steps); τ (ms).
    pub first_readout: u64,
    /// Steps between readouts.
    pub interval: u64,
    /// Number of patterns.
    pub n_patterns: usize,
    /// Window (steps).
    pub window: u64,
    /// τ (ms).
    pub tau: f64,
    n_enc: usize,
}

impl Case {
    /// Load a directory in the fixture's format.
    pub fn load(dir: &Path) -> Result<Case> {
        let meta = Meta::load(dir)?;
        let f = |k: &str| meta.num(k);
        let izh = IzhParams { a: f("izhikevich.a")?, b: f("izhikevich.b")?, c: f("izhikevich.c")?, d: f("izhikevich.d")?, ..IzhParams::default() };
        let u_init = match meta.text("args.u_init").unwrap_or("nest3") {
            "nest2" => UInit::Nest2,
            _ => UInit::Nest3,
        };
        let n_patterns = f("n_patterns")? as usize;
        let n_steps = f("n_steps")? as u64;
        let t0 = f("t0_ms")?;
        let interval_ms = f("args.stim_interval")?;
        let length_ms = f("args.stim_length")?;
        let delay_ms = f("args.readout_delay")?;
        let tau = f("args.tau")?;
        let window_ms = f("readout_window_ms")?;
        let hold = meta.text("args.gap") == Some("hold");

        // connections
        let cpath = dir.join("connections.csv");
        let conns: Vec<(usize, Conn)> = table(&cpath, &CONN, &STP)?.all()?;
        let (mut n_enc, mut n_exc, mut n_inh, mut n_gen) = (0usize, 0usize, 0usize, 0usize);
        let mut parsed = Vec::with_capacity(conns.len());
        for (r, c) in conns {
            let pre = parse_label(&c.pre, &cpath, r, "pre")?;
            let post = parse_label(&c.post, &cpath, r, "post")?;
            for l in [pre, post] {
                match l {
                    Label::Enc(i) => n_enc = n_enc.max(i as usize + 1),
                    Label::E(i) => n_exc = n_exc.max(i as usize + 1),
                    Label::I(i) => n_inh = n_inh.max(i as usize + 1),
                    Label::Gen(i) => n_gen = n_gen.max(i as usize + 1),
                    Label::Noise(_) => {}
                }
            }
            parsed.push((r, pre, post, c));
        }
        let idx = |l: Label| -> Option<u32> {
            match l {
                Label::Enc(i) => Some(i),
                Label::E(i) => Some(n_enc as u32 + i),
                Label::I(i) => Some((n_enc + n_exc) as u32 + i),
                _ => None,
            }
        };
        let mut b = NetworkBuilder::new(n_enc + n_exc + n_inh, izh, u_init);
        for _ in 0..n_gen {
            b.add_generator();
        }
        let mut ext_of_target: HashMap<u32, usize> = HashMap::new();
        for (r, pre, post, c) in &parsed {
            let w = c.weight;
            let d = delay_steps(c.delay_ms);
            if d < 1 {
                return Err(cell(&cpath, *r, "delay_ms", "delay below one step"));
            }
            let d = d as u32;
            let target = idx(*post).ok_or_else(|| cell(&cpath, *r, "post", "target must be a neuron"))?;
            match (pre, c.model.as_str()) {
                (Label::Gen(g), _) => b.add_current(CurrentConn { gen: *g, target, delay: d, w })?,
                (Label::Noise(_), _) => {
                    let k = b.add_external(ExtConn { target, delay: d, w })?;
                    ext_of_target.insert(target, k);
                }
                (p, "static_synapse") => b.add_static(idx(*p).unwrap_or(0), Static { target, delay: d, w })?,
                (p, "tsodyks_synapse") => {
                    let g = |k: usize| c.stp[k].ok_or_else(|| cell(&cpath, *r, STP[k], "empty cell; a tsodyks_synapse needs a number"));
                    let s = Tsodyks {
                        target, delay: d, w,
                        big_u: g(0)?, u: g(1)?, x: g(2)?, y: g(3)?,
                        tau_psc: g(4)?, tau_fac: g(5)?, tau_rec: g(6)?,
                        t_last: 0.0,
                    };
                    b.add_tsodyks(idx(*p).unwrap_or(0), s)?;
                }
                (_, m) => return Err(cell(&cpath, *r, "synapse_model", format!("unsupported model `{m}`"))),
            }
        }
        let net = b.build();

        // input → generators
        let ipath = dir.join("input.csv");
        let input = matrix(&ipath)?;
        if input.len() != n_patterns || input.iter().any(|r| r.len() != n_gen) {
            return Err(Error::data(&ipath, format!("expected {n_patterns} rows × {n_gen} columns")));
        }
        let flat: Vec<f64> = input.iter().flatten().copied().collect();
        let x = ndarray::ArrayView2::from_shape((n_patterns, n_gen), &flat)
            .map_err(|e| Error::data(&ipath, e.to_string()))?;
        let gens = protocol_generators(x, n_gen, t0, interval_ms, length_ms, hold)?;

        // noise
        let npath = dir.join("noise_spikes.csv");
        let mut noise = vec![Vec::new(); net.external().len()];
        for (r, e) in table(&npath, &["target", "stamp_step"], &["multiplicity"])?.all::<Noise>()? {
            let t = parse_label(&e.target, &npath, r, "target")?;
            let t = idx(t).ok_or_else(|| cell(&npath, r, "target", "not a neuron"))?;
            let k = *ext_of_target.get(&t).ok_or_else(|| cell(&npath, r, "target", "no noise connection"))?;
            if e.stamp_step == 0 {
                return Err(cell(&npath, r, "stamp_step", "stamps start at 1"));
            }
            noise[k].push((e.stamp_step - 1, e.multiplicity.unwrap_or(1)));
        }
        for n in &mut noise {
            n.sort_unstable();
        }
        let first_readout = ms_to_steps(t0 + length_ms + delay_ms) as u64;
        let interval = ms_to_steps(interval_ms) as u64;
        let window = ms_to_steps(window_ms) as u64;
        let readout = (n_enc..n_enc + n_exc).collect();
        Ok(Case { dir: dir.to_path_buf(), net, gens, noise, n_steps, readout, first_readout, interval, n_patterns, window, tau, n_enc })
    }

    /// NEST's V_m/U_m samples (`vm_first50ms.csv`; none when the file is absent).
    fn vm_samples(&self, vpath: &Path) -> Result<Vec<VmSample>> {
        if !vpath.exists() {
            return Ok(Vec::new());
        }
        let mut out = Vec::new();
        for (r, s) in table(vpath, &["index", "time_ms", "V_m", "U_m"], &[])?.all::<Vm>()? {
            let step = ms_to_steps(s.time_ms) - 1;
            if s.index >= self.net.neurons() || step < 0 {
                return Err(cell(vpath, r, "index", "neuron or time out of range"));
            }
            out.push(VmSample { index: s.index, step: step as u64, v: s.v, u: Some(s.u) });
        }
        Ok(out)
    }

    /// Run the case and compare with the NEST outputs in its directory.
    pub fn check(&self) -> Result<Report> {
        let n = self.net.neurons();
        let vpath = self.dir.join("vm_first50ms.csv");
        // V_m samples are optional: spikes, states and synapses are compared without them.
        let vm_expected = self.vm_samples(&vpath)?;
        let rec = Trace::new(n, vm_expected.iter().map(|e| e.step + 1).max().unwrap_or(0), true);
        let state = LiquidState::new(&self.readout, n, self.first_readout, self.interval, self.n_patterns, self.window, self.tau);
        let mut trains = Replayed::new(self.noise.clone());
        let mut obs = (rec, state);
        let out = simulate(&self.net, self.n_steps, &self.gens, &mut trains, &mut obs)?;
        let (rec, state) = obs;

        let mut rep = Report::new(Wording {
            vm: "V_m/U_m",
            vm_file: "vm_first50ms.csv",
            states: "; window-sum and last-spike",
            neurons: format!(" (enc 0..{}, E from {})", self.n_enc, self.n_enc),
        });
        rep.spikes(fixture::spikes(&self.dir.join("spikes.csv"))?, rec.spikes.clone());
        rep.vm_skipped = !vpath.exists();
        rec.compare(&vm_expected, &mut rep);
        // states
        for (file, ours) in [("states.csv", &state.window_sum), ("states_last.csv", &state.last_spike)] {
            let p = self.dir.join(file);
            if !p.exists() {
                continue;
            }
            let m = matrix(&p)?;
            let cols = self.readout.len();
            for (k, row) in m.iter().enumerate() {
                for (j, &e) in row.iter().enumerate() {
                    rep.state(e, (k < self.n_patterns && j < cols).then(|| ours[k * cols + j]));
                }
            }
        }
        // final synapse states
        let fin = self.net.tsodyks_in_insertion_order(&out.tsodyks);
        for (t, uxy) in fixture::final_synapses(&self.dir.join("connections_final.csv"))?.into_iter().enumerate() {
            rep.synapse(uxy, fin.get(t));
        }
        Ok(rep)
    }
}
