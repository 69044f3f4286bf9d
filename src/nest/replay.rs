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

use crate::csv_io::{self, Trim};
use crate::error::{Error, Result};
use crate::reservoir::lsm::stimulus::protocol_generators;
use crate::snn::izhikevich::{IzhParams, UInit};
use crate::snn::liquid_state::LiquidState;
use crate::snn::network::{CurrentConn, ExtConn, Network, NetworkBuilder};
use crate::snn::poisson::Replayed;
use crate::snn::sim::{simulate, Observer};
use crate::snn::static_synapse::Static;
use crate::snn::step_current::StepCurrent;
use crate::snn::time::{delay_steps, ms_to_steps};
use crate::snn::tsodyks::Tsodyks;

pub use super::report::{Report, STATE_TOL};
use super::report::Wording;

/// Population index of a label (`enc3`, `E0`, `I2`, `gen4`, `noise7`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Label {
    Gen(u32),
    Enc(u32),
    E(u32),
    I(u32),
    Noise(u32),
}

fn parse_label(s: &str, file: &Path, row: usize) -> Result<Label> {
    let num = |p: &str| s[p.len()..].parse::<u32>().ok();
    let l = if s.starts_with("gen") { num("gen").map(Label::Gen) }
        else if s.starts_with("enc") { num("enc").map(Label::Enc) }
        else if s.starts_with("noise") { num("noise").map(Label::Noise) }
        else if s.starts_with('E') { num("E").map(Label::E) }
        else if s.starts_with('I') { num("I").map(Label::I) }
        else { None };
    l.ok_or_else(|| cell(file, row, "pre/post", format!("unknown label `{s}`")))
}

fn cell(file: &Path, row: usize, column: &str, msg: String) -> Error {
    Error::Cell { file: file.to_path_buf(), row, column: column.to_string(), msg }
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::io(path, e))
}

/// Rows of a CSV (optionally skipping a header) as trimmed fields, through `crate::csv_io`.
fn rows(path: &Path, header: bool) -> Result<Vec<(usize, Vec<String>)>> {
    Ok(csv_io::records(path, Trim::All)?.into_iter().skip(header as usize).collect())
}

fn num<T: std::str::FromStr>(file: &Path, row: usize, col: &str, v: &str) -> Result<T> {
    v.parse::<T>().map_err(|_| cell(file, row, col, format!("`{v}` is not a number")))
}

fn matrix(path: &Path) -> Result<Vec<Vec<f64>>> {
    rows(path, false)?
        .into_iter()
        .map(|(r, c)| c.iter().map(|v| num::<f64>(path, r, "value", v)).collect())
        .collect()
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

fn meta_f64(meta: &serde_json::Value, path: &[&str], file: &Path) -> Result<f64> {
    let mut v = meta;
    for p in path {
        v = &v[*p];
    }
    v.as_f64().ok_or_else(|| Error::data(file, format!("missing number `{}`", path.join("."))))
}

impl Case {
    /// Load a directory in the fixture's format.
    pub fn load(dir: &Path) -> Result<Case> {
        let mpath = dir.join("meta.json");
        let meta: serde_json::Value = serde_json::from_str(&read(&mpath)?)
            .map_err(|e| Error::data(&mpath, format!("not JSON: {e}")))?;
        let f = |p: &[&str]| meta_f64(&meta, p, &mpath);
        let izh = IzhParams { a: f(&["izhikevich", "a"])?, b: f(&["izhikevich", "b"])?, c: f(&["izhikevich", "c"])?, d: f(&["izhikevich", "d"])?, ..IzhParams::default() };
        let u_init = match meta["args"]["u_init"].as_str().unwrap_or("nest3") {
            "nest2" => UInit::Nest2,
            _ => UInit::Nest3,
        };
        let n_patterns = f(&["n_patterns"])? as usize;
        let n_steps = f(&["n_steps"])? as u64;
        let t0 = f(&["t0_ms"])?;
        let interval_ms = f(&["args", "stim_interval"])?;
        let length_ms = f(&["args", "stim_length"])?;
        let delay_ms = f(&["args", "readout_delay"])?;
        let tau = f(&["args", "tau"])?;
        let window_ms = f(&["readout_window_ms"])?;
        let hold = meta["args"]["gap"].as_str() == Some("hold");

        // connections
        let cpath = dir.join("connections.csv");
        let conns = rows(&cpath, true)?;
        let (mut n_enc, mut n_exc, mut n_inh, mut n_gen) = (0usize, 0usize, 0usize, 0usize);
        let mut parsed = Vec::with_capacity(conns.len());
        for (r, c) in &conns {
            if c.len() < 5 {
                return Err(cell(&cpath, *r, "row", "fewer than 5 columns".into()));
            }
            let pre = parse_label(&c[0], &cpath, *r)?;
            let post = parse_label(&c[1], &cpath, *r)?;
            for l in [pre, post] {
                match l {
                    Label::Enc(i) => n_enc = n_enc.max(i as usize + 1),
                    Label::E(i) => n_exc = n_exc.max(i as usize + 1),
                    Label::I(i) => n_inh = n_inh.max(i as usize + 1),
                    Label::Gen(i) => n_gen = n_gen.max(i as usize + 1),
                    Label::Noise(_) => {}
                }
            }
            parsed.push((*r, pre, post, c.clone()));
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
            let w: f64 = num(&cpath, *r, "weight", &c[2 + 1])?;
            let d = delay_steps(num(&cpath, *r, "delay_ms", &c[4])?);
            if d < 1 {
                return Err(cell(&cpath, *r, "delay_ms", "delay below one step".into()));
            }
            let d = d as u32;
            let target = idx(*post).ok_or_else(|| cell(&cpath, *r, "post", "target must be a neuron".into()))?;
            match (pre, c[2].as_str()) {
                (Label::Gen(g), _) => b.add_current(CurrentConn { gen: *g, target, delay: d, w })?,
                (Label::Noise(_), _) => {
                    let k = b.add_external(ExtConn { target, delay: d, w })?;
                    ext_of_target.insert(target, k);
                }
                (p, "static_synapse") => b.add_static(idx(*p).unwrap_or(0), Static { target, delay: d, w })?,
                (p, "tsodyks_synapse") => {
                    let g = |i: usize, n: &str| num::<f64>(&cpath, *r, n, c.get(i).map(String::as_str).unwrap_or(""));
                    let s = Tsodyks {
                        target, delay: d, w,
                        big_u: g(5, "U")?, u: g(6, "u")?, x: g(7, "x")?, y: g(8, "y")?,
                        tau_psc: g(9, "tau_psc")?, tau_fac: g(10, "tau_fac")?, tau_rec: g(11, "tau_rec")?,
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
        for (r, c) in rows(&npath, true)? {
            let t = parse_label(&c[0], &npath, r)?;
            let t = idx(t).ok_or_else(|| cell(&npath, r, "target", "not a neuron".into()))?;
            let k = *ext_of_target.get(&t).ok_or_else(|| cell(&npath, r, "target", "no noise connection".into()))?;
            let stamp: u64 = num(&npath, r, "stamp_step", &c[1])?;
            let mult: u32 = num(&npath, r, "multiplicity", c.get(3).map(String::as_str).unwrap_or("1"))?;
            if stamp == 0 {
                return Err(cell(&npath, r, "stamp_step", "stamps start at 1".into()));
            }
            noise[k].push((stamp - 1, mult));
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

    /// Run the case and compare with the NEST outputs in its directory.
    pub fn check(&self) -> Result<Report> {
        let n = self.net.neurons();
        let mut rec = Rec { spikes: Vec::new(), vm_until: 0, vm: Vec::new(), n };
        let vpath = self.dir.join("vm_first50ms.csv");
        let mut vm_expected = Vec::new();
        // V_m samples are optional: spikes, states and synapses are compared without them.
        let vm_rows = if vpath.exists() { rows(&vpath, true)? } else { Vec::new() };
        for (r, c) in vm_rows {
            let i: usize = num(&vpath, r, "index", &c[0])?;
            let t: f64 = num(&vpath, r, "time_ms", &c[1])?;
            let step = ms_to_steps(t) - 1;
            if i >= n || step < 0 {
                return Err(cell(&vpath, r, "index", "neuron or time out of range".into()));
            }
            vm_expected.push((i, step as u64, num::<f64>(&vpath, r, "V_m", &c[2])?, num::<f64>(&vpath, r, "U_m", &c[3])?));
        }
        rec.vm_until = vm_expected.iter().map(|e| e.1 + 1).max().unwrap_or(0);
        let mut state = LiquidState::new(&self.readout, n, self.first_readout, self.interval, self.n_patterns, self.window, self.tau);
        let mut trains = Replayed::new(self.noise.clone());
        let mut obs = (rec, state);
        let out = simulate(&self.net, self.n_steps, &self.gens, &mut trains, &mut obs)?;
        (rec, state) = obs;

        let mut rep = Report::new(Wording {
            vm: "V_m/U_m",
            vm_file: "vm_first50ms.csv",
            states: "; window-sum and last-spike",
            neurons: format!(" (enc 0..{}, E from {})", self.n_enc, self.n_enc),
        });
        // spikes
        let spath = self.dir.join("spikes.csv");
        let mut expected: Vec<(u64, usize)> = Vec::new();
        for (r, c) in rows(&spath, true)? {
            expected.push((num(&spath, r, "step", &c[1])?, num(&spath, r, "index", &c[0])?));
        }
        rep.spikes(expected, rec.spikes.clone());
        // V_m / U_m
        let vm: HashMap<(usize, u64), (f64, f64)> = rec.vm.iter().map(|&(i, s, v, u)| ((i, s), (v, u))).collect();
        rep.vm_samples = vm_expected.len();
        rep.vm_skipped = !vpath.exists();
        for (i, s, v, u) in &vm_expected {
            if vm.get(&(*i, *s)).is_some_and(|(gv, gu)| gv.to_bits() == v.to_bits() && gu.to_bits() == u.to_bits()) {
                rep.vm_matched += 1;
            }
        }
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
        let fpath = self.dir.join("connections_final.csv");
        let fin = self.net.tsodyks_in_insertion_order(&out.tsodyks);
        let mut t = 0usize;
        for (r, c) in rows(&fpath, true)? {
            if c.get(2).map(String::as_str) != Some("tsodyks_synapse") {
                continue;
            }
            let g = |i: usize, n: &str| num::<f64>(&fpath, r, n, c.get(i).map(String::as_str).unwrap_or(""));
            rep.synapse((g(6, "u")?, g(7, "x")?, g(8, "y")?), fin.get(t));
            t += 1;
        }
        Ok(rep)
    }
}

struct Rec {
    spikes: Vec<(u64, usize)>,
    vm_until: u64,
    vm: Vec<(usize, u64, f64, f64)>,
    n: usize,
}

impl Observer for Rec {
    const WANTS_STEP: bool = true;
    fn spike(&mut self, neuron: usize, stamp: u64) {
        self.spikes.push((stamp, neuron));
    }
    fn step_end(&mut self, m: u64, v: &[f64], u: &[f64]) {
        if m < self.vm_until {
            for i in 0..self.n {
                self.vm.push((i, m, v[i], u[i]));
            }
        }
    }
}

