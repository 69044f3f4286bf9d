//! NEST exactness of the `lif` liquid (docs/nest-semantics.md §3): export a built liquid and one
//! run's inputs as a directory for `scripts/peers/nest_lif.py` (NEST 3.10 `iaf_psc_exp` +
//! `tsodyks_synapse` + `step_current_generator`), and replay such a directory on
//! `crate::reservoir::lif`'s engine, comparing with NEST's outputs.
//!
//! Directory (`tests/fixtures/nest-lif-n200/README.md`):
//!
//! * written by [`export`]: `meta.json` (`"kind": "lif"`, protocol, neuron constants, the full
//!   parameter set), `neurons.csv` (index, type E/I, V_m(0), t_ref_ms), `connections.csv`
//!   (pre, post, weight pA, delay_ms, U, u, x, y, tau_psc, tau_fac, tau_rec; CSR order =
//!   creation order), `currents.csv` (gen, target, weight, delay_ms), `input.csv` (n × 12 pA);
//!   with Poisson input (meta `"input": "poisson"`) also `input_spikes.csv` (gen, stamp: the
//!   spike times stamp·h of each channel's `spike_generator`), and `currents.csv` then lists the
//!   generators' static synapses (weight pA per spike);
//! * written by NEST: `spikes.csv` (index, step = stamp), `vm.csv` (index, step m, V_m after
//!   step m, for the first `vm_ms`), `states.csv` (filtered state, n × N, 17 digits; optional,
//!   left out of the committed fixture since it follows from the spikes),
//!   `connections_final.csv` (u, x, y after the run, same rows), `nest_timing.json`.
//!
//! The replay builds the liquid from these files alone (not from the seed), so it checks both
//! the export and the engine: every spike (index and stamp), V_m bit for bit, states within
//! [`STATE_TOL`] (numpy sums pairwise), final u, x, y bit for bit.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use ndarray::{Array2, ArrayView2};
use serde::Deserialize;

use crate::atomic_file;
use crate::error::{Error, Result};
use crate::reservoir::lif::build::{self, Column, LifNet, Membrane};
use crate::reservoir::lif::spikes::SpikeInput;
use crate::simd::Simd;
use crate::snn::engine::Engine;
use crate::snn::iaf_psc_exp::Consts;
use crate::snn::model::Model;
use crate::snn::network::Network;
use crate::reservoir::lif::{generators, Lif, LifNeuron, LifParams};
use crate::reservoir::check_inputs;
use crate::snn::current_input::CurrentInput;
use crate::snn::liquid_state::LiquidState;
use crate::snn::network::CurrentConn;
use crate::snn::time::{delay_steps, last_slice_start, ms_to_steps, H};
use crate::snn::tsodyks::Tsodyks;

use super::fixture::{self, cell, matrix, repr as f, table, Meta};
pub use super::report::{Report, STATE_TOL};
use super::report::Wording;
use super::trace::{Trace, VmSample};

/// V_m is recorded for this long (ms) from the start (meta.json `vm_ms`).
pub const VM_MS: f64 = 10.0;

/// Write `lif` with `inputs` (n × channels, pA) to `dir`; returns (steps, synapses).
pub fn export(lif: &Lif, inputs: ArrayView2<f64>, dir: &Path) -> Result<(u64, usize)> {
    check_inputs(lif, inputs)?;
    let p = lif.params();
    let net = lif.network();
    let n = inputs.nrows();
    let (on, iv, first) = lif.grid();
    let n_steps = lif.steps_for(n);
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut s = String::from("index,type,V_m,t_ref_ms\n");
    for i in 0..net.n {
        let _ = writeln!(s, "{i},{},{},{}", if net.inh[i] { "I" } else { "E" }, f(net.v_init[i]), f(net.consts[i].ref_steps as f64 * H));
    }
    atomic_file::write(&dir.join("neurons.csv"), s.as_bytes())?;
    let mut c = String::from("pre,post,weight,delay_ms,U,u,x,y,tau_psc,tau_fac,tau_rec\n");
    for j in 0..net.n {
        for t in &net.synapses()[net.out(j)] {
            let _ = writeln!(c, "{j},{},{},{},{},{},{},{},{},{},{}", t.target, f(t.w), f(t.delay as f64 * H), f(t.big_u), f(t.u), f(t.x), f(t.y), f(t.tau_psc), f(t.tau_fac), f(t.tau_rec));
        }
    }
    atomic_file::write(&dir.join("connections.csv"), c.as_bytes())?;
    let mut cu = String::from("gen,target,weight,delay_ms\n");
    for cc in &net.currents {
        let _ = writeln!(cu, "{},{},{},{}", cc.gen, cc.target, f(cc.w), f(cc.delay as f64 * H));
    }
    atomic_file::write(&dir.join("currents.csv"), cu.as_bytes())?;
    let mut inp = String::new();
    for row in inputs.rows() {
        let cells: Vec<String> = row.iter().map(|v| f(*v)).collect();
        let _ = writeln!(inp, "{}", cells.join(","));
    }
    atomic_file::write(&dir.join("input.csv"), inp.as_bytes())?;
    if net.spike_input {
        let sp = lif.input_spikes(inputs);
        let mut t = String::from("gen,stamp\n");
        for (g, q) in sp.pending.iter().enumerate() {
            for &m in q {
                let _ = writeln!(t, "{g},{}", m + 1);
            }
        }
        atomic_file::write(&dir.join("input_spikes.csv"), t.as_bytes())?;
    }
    let meta = serde_json::json!({
        "kind": "lif",
        "input": if net.spike_input { "poisson" } else { "current" },
        "exported_by": format!("resbench {} export-lif", env!("CARGO_PKG_VERSION")),
        "seed": lif.seed(),
        "resolution": H,
        "n_patterns": n,
        "n_steps": n_steps,
        "t_sim_ms": n_steps as f64 * H,
        "onset_step": on,
        "interval_steps": iv,
        "first_readout_step": first,
        "state_tau_ms": p.state_tau_ms,
        "state_window_steps": ms_to_steps(p.state_window_ms),
        "vm_ms": VM_MS,
        "neuron": {
            "model": neuron_name(p.neuron), "E_L": 0.0, "tau_m": p.tau_m_ms, "C_m": p.c_m_pf(),
            "tau_syn_ex": p.tau_syn_exc_ms, "tau_syn_in": p.tau_syn_inh_ms,
            "V_th": p.theta_mv, "V_reset": p.v_reset_mv, "I_e": 1000.0 * p.i_b_na,
        },
        "params": p,
    });
    let text = serde_json::to_string_pretty(&meta).map_err(|e| Error::data(dir, e.to_string()))?;
    atomic_file::write(&dir.join("meta.json"), text.as_bytes())?;
    Ok((n_steps, net.synapses().len()))
}

/// Whether `dir` holds a `lif` directory (its meta.json says `"kind": "lif"`).
pub fn is_lif_dir(dir: &Path) -> bool {
    Meta::load(dir).is_ok_and(|m| m.text("kind") == Some("lif"))
}

/// A row of `neurons.csv`: index, type (E or I), V_m(0), t_ref_ms.
#[derive(Deserialize)]
struct Neuron {
    index: usize,
    ty: String,
    v_m: f64,
    t_ref_ms: f64,
}

/// Columns of `connections.csv` (every synapse is a tsodyks_synapse), in [`Conn`]'s order.
const CONN: [&str; 11] = ["pre", "post", "weight", "delay_ms", "U", "u", "x", "y", "tau_psc", "tau_fac", "tau_rec"];

/// A row of `connections.csv`.
#[derive(Deserialize)]
struct Conn {
    pre: usize,
    post: u32,
    weight: f64,
    delay_ms: f64,
    big_u: f64,
    u: f64,
    x: f64,
    y: f64,
    tau_psc: f64,
    tau_fac: f64,
    tau_rec: f64,
}

/// A row of `currents.csv`: generator, target, weight, delay_ms.
#[derive(Deserialize)]
struct Current {
    gen: u32,
    target: u32,
    weight: f64,
    delay_ms: f64,
}

/// A loaded directory.
#[derive(Debug, Clone)]
pub struct LifCase {
    dir: PathBuf,
    /// The liquid rebuilt from the files.
    pub net: LifNet,
    /// Inputs (n × channels).
    pub inputs: Array2<f64>,
    /// Input spikes (Poisson input; empty otherwise).
    pub spikes: SpikeInput,
    /// Steps to simulate.
    pub n_steps: u64,
    onset: u64,
    interval: u64,
    first: u64,
    tau: f64,
    window: u64,
    vm_ms: f64,
}

impl LifCase {
    /// Load `dir` (errors name the file, row and column).
    pub fn load(dir: &Path) -> Result<LifCase> {
        let meta = Meta::load(dir)?;
        let num = |k: &str| meta.num(k);
        let params: LifParams = meta.parse("params")?;
        let neuron = match meta.text("neuron.model") {
            Some("iaf_psc_exp") => LifNeuron::IafPscExp,
            Some("iaf_psc_alpha") => LifNeuron::IafPscAlpha,
            Some(o) => return Err(meta.error(format!("`neuron.model` is `{o}`, expected `iaf_psc_exp` or `iaf_psc_alpha`"))),
            None => return Err(meta.error("`neuron.model` is missing, expected `iaf_psc_exp` or `iaf_psc_alpha`")),
        };
        let membrane = Membrane { neuron, tau_m: num("neuron.tau_m")?, c_m: num("neuron.C_m")?, tau_ex: num("neuron.tau_syn_ex")?, tau_in: num("neuron.tau_syn_in")? };
        let (e_l, theta, reset, i_e) = (num("neuron.E_L")?, num("neuron.V_th")?, num("neuron.V_reset")?, num("neuron.I_e")?);
        let np = dir.join("neurons.csv");
        let (mut inh, mut v_init, mut consts) = (vec![], vec![], vec![]);
        for (r, c) in table(&np, &["index", "type", "V_m", "t_ref_ms"], &[])?.all::<Neuron>()? {
            if c.index != inh.len() {
                return Err(cell(&np, r, "index", format!("{}, expected {}", c.index, inh.len())));
            }
            inh.push(match c.ty.as_str() { "E" => false, "I" => true, ty => return Err(cell(&np, r, "type", format!("`{ty}`, expected E or I"))) });
            v_init.push(c.v_m - e_l);
            consts.push(Consts { theta: theta - e_l, reset: reset - e_l, ref_steps: ms_to_steps(c.t_ref_ms) as u32, i_e });
        }
        let n = inh.len();
        let cp = dir.join("connections.csv");
        let rows = table(&cp, &CONN, &[])?.all::<Conn>()?;
        let mut syn = Vec::with_capacity(rows.len());
        let mut pre_last = 0usize;
        for (r, c) in rows {
            let (pre, post) = (c.pre, c.post);
            if pre < pre_last || pre >= n || post as usize >= n {
                return Err(cell(&cp, r, "pre", format!("{pre} → {post}: rows grouped by ascending pre, indices < {n}")));
            }
            pre_last = pre;
            syn.push((pre as u32, Tsodyks {
                target: post,
                delay: delay_steps(c.delay_ms).max(1) as u32,
                w: c.weight,
                big_u: c.big_u,
                tau_psc: c.tau_psc,
                tau_fac: c.tau_fac,
                tau_rec: c.tau_rec,
                u: c.u,
                x: c.x,
                y: c.y,
                t_last: 0.0,
            }));
        }
        let up = dir.join("currents.csv");
        let currents: Vec<CurrentConn> = table(&up, &["gen", "target", "weight", "delay_ms"], &[])?
            .all::<Current>()?
            .into_iter()
            .map(|(_, c)| CurrentConn { gen: c.gen, target: c.target, delay: delay_steps(c.delay_ms).max(1) as u32, w: c.weight })
            .collect();
        let x = matrix(&dir.join("input.csv"))?;
        let n_pat = x.len();
        let n_in = x.first().map_or(0, Vec::len);
        let inputs = Array2::from_shape_vec((n_pat, n_in), x.into_iter().flatten().collect()).map_err(|e| Error::data(dir.join("input.csv"), e.to_string()))?;
        let pos = (0..n).map(|i| crate::reservoir::lif::build::position(&params, i)).collect();
        let spike_input = match meta.text("input") {
            None | Some("current") => false,
            Some("poisson") => true,
            Some(o) => return Err(meta.error(format!("`input` is `{o}`, expected `current` or `poisson`"))),
        };
        let spikes = if spike_input { input_spikes(&dir.join("input_spikes.csv"), n_in)? } else { SpikeInput::none() };
        let net = LifNet::assemble(Column { inh, pos, membrane, consts, v_init, syn, currents, spike_input, n_in }).map_err(|e| Error::data(&cp, format!("the column of connections.csv and currents.csv: {e}")))?;
        Ok(LifCase {
            dir: dir.to_path_buf(),
            net,
            inputs,
            spikes,
            n_steps: num("n_steps")? as u64,
            onset: num("onset_step")? as u64,
            interval: num("interval_steps")? as u64,
            first: num("first_readout_step")? as u64,
            tau: num("state_tau_ms")?,
            window: num("state_window_steps")? as u64,
            vm_ms: num("vm_ms")?,
        })
    }

    /// Run and compare with NEST's outputs in the directory.
    pub fn check(&self) -> Result<Report> {
        build::on_network!(&self.net.net, net => self.check_on(net))
    }

    /// [`LifCase::check`] on the case's network `net`.
    fn check_on<M: Model>(&self, net: &Network<M>) -> Result<Report> {
        let last_slice = last_slice_start(self.n_steps, self.net.min_delay());
        let gens = if self.net.spike_input { vec![] } else { generators(self.inputs.view(), self.net.n_in, self.onset, self.interval)? };
        let mut spikes = self.spikes.clone();
        let mut engine = Engine::new(net, CurrentInput::new(net.currents(), &gens), &mut spikes, Simd::chosen()?, last_slice);
        let all: Vec<usize> = (0..self.net.n).collect();
        let n_pat = self.inputs.nrows();
        let state = LiquidState::new(&all, self.net.n, self.first, self.interval, n_pat, self.window, self.tau);
        let mut obs = (state, Trace::new(self.net.n, ms_to_steps(self.vm_ms) as u64, false));
        engine.advance(self.n_steps, &mut spikes, &mut obs)?;
        let (state, rec) = obs;
        let mut rep = Report::new(Wording { vm: "V_m", vm_file: "vm.csv", ..Wording::default() });
        rep.spikes(fixture::spikes(&self.dir.join("spikes.csv"))?, rec.spikes.clone());
        rec.compare(&vm_samples(&self.dir.join("vm.csv"), self.net.n)?, &mut rep);
        // states (optional: they follow from the spikes)
        let sp = self.dir.join("states.csv");
        if sp.exists() {
            let ws = &state.window_sum;
            for (k, row) in matrix(&sp)?.iter().enumerate() {
                for (i, &v) in row.iter().enumerate() {
                    rep.state(v, ws.get(k * self.net.n + i).copied());
                }
            }
        } else {
            rep.states_skipped = true;
        }
        let fin = engine.synapses();
        for (k, uxy) in fixture::final_synapses(&self.dir.join("connections_final.csv"))?.into_iter().enumerate() {
            rep.synapse(uxy, fin.get(k));
        }
        Ok(rep)
    }
}

/// NEST's name of the neuron model.
fn neuron_name(n: LifNeuron) -> &'static str {
    match n {
        LifNeuron::IafPscExp => "iaf_psc_exp",
        LifNeuron::IafPscAlpha => "iaf_psc_alpha",
    }
}

/// The input spike times of `input_spikes.csv` (gen, stamp) as the engine's spike trains (one per
/// generator, through its synapses in `currents.csv`).
fn input_spikes(path: &Path, n_in: usize) -> Result<SpikeInput> {
    let mut by_gen: Vec<Vec<u64>> = vec![Vec::new(); n_in];
    for (r, (g, s)) in table(path, &["gen", "stamp"], &[])?.all::<(usize, u64)>()? {
        let q = by_gen.get_mut(g).ok_or_else(|| cell(path, r, "gen", format!("{g}, expected an input channel < {n_in}")))?;
        if s == 0 || q.last().is_some_and(|&l| s <= l + 1) {
            return Err(cell(path, r, "stamp", format!("{s}: stamps of one generator are ≥ 1 and strictly increasing")));
        }
        q.push(s - 1);
    }
    let mut spikes = SpikeInput::new(n_in, 0);
    for (g, q) in by_gen.iter().enumerate() {
        for &m in q {
            spikes.push(g, m);
        }
    }
    Ok(spikes)
}

/// NEST's V_m samples, `vm.csv` (index, step m, V_m after step m).
fn vm_samples(path: &Path, n: usize) -> Result<Vec<VmSample>> {
    let mut out = Vec::new();
    for (r, (index, step, v)) in table(path, &["index", "step", "V_m"], &[])?.all::<(usize, u64, f64)>()? {
        if index >= n {
            return Err(cell(path, r, "index", format!("{index}, expected a neuron < {n}")));
        }
        out.push(VmSample { index, step, v, u: None });
    }
    Ok(out)
}
