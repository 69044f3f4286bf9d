//! End-to-end: configs/quick.toml on the fixture, through the harness API. Kinds of the config
//! that are not registered yet (lsm, esn, tdl while their branches are unmerged) are supplied by
//! small test-only stand-ins through `Kinds::add`, the same path a user's custom reservoir takes;
//! once registered, the real models run here.

use std::path::{Path, PathBuf};

use ndarray::{Array1, Array2, ArrayView2};
use rand::RngExt;
use resbench::data::encoding::Encoding;
use resbench::experiment::{Harness, Kinds};
use resbench::report;
use resbench::reservoir::{self, Ops, ParamMap, Reservoir, Run};
use resbench::seed::{rng, Purpose};
use resbench::{Error, Result};

/// Leaky tanh network: x ← (1−lr)·x + lr·tanh(W_in u + W x).
struct Leaky {
    name: &'static str,
    w_in: Array2<f64>,
    w: Array2<f64>,
    lr: f64,
}

impl Reservoir for Leaky {
    fn name(&self) -> &str {
        self.name
    }
    fn input_dim(&self) -> usize {
        12
    }
    fn state_dim(&self) -> usize {
        self.w.nrows()
    }
    fn neurons(&self) -> usize {
        self.w.nrows()
    }
    fn fixed_params(&self) -> usize {
        self.w.len() + self.w_in.len()
    }
    fn encoding(&self) -> Encoding {
        Encoding::UNIT
    }
    fn washout(&self) -> usize {
        5
    }
    fn run(&self, u: ArrayView2<f64>) -> Result<Run> {
        reservoir::check_inputs(self, u)?;
        let n = self.w.nrows();
        let mut x = Array1::<f64>::zeros(n);
        let mut states = Array2::zeros((u.nrows(), n));
        for (t, row) in u.rows().into_iter().enumerate() {
            let pre = self.w_in.dot(&row) + self.w.dot(&x);
            x = &x * (1.0 - self.lr) + pre.mapv(f64::tanh) * self.lr;
            states.row_mut(t).assign(&x);
        }
        let macs = (u.nrows() * n * (n + 12)) as u64;
        Ok(Run { states, ops: Ops { multiply_adds: macs, ..Ops::default() } })
    }
}

fn get(p: &ParamMap, allowed: &[&str], key: &str, default: f64) -> Result<f64> {
    if let Some(k) = p.keys().find(|k| !allowed.contains(&k.as_str())) {
        return Err(Error::param(k, "?", &format!("one of {allowed:?}")));
    }
    Ok(p.get(key).and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64))).unwrap_or(default))
}

fn leaky(name: &'static str, units: usize, sr: f64, lr: f64, scale: f64, seed: u64) -> Result<Box<dyn Reservoir>> {
    if units == 0 {
        return Err(Error::param("units", 0, "≥ 1"));
    }
    let mut r = rng(seed, Purpose::Weights);
    let w_in = Array2::from_shape_fn((units, 12), |_| scale * (r.random::<f64>() * 2.0 - 1.0));
    let w = Array2::from_shape_fn((units, units), |_| sr * (r.random::<f64>() * 2.0 - 1.0) / (units as f64).sqrt() * 1.7);
    Ok(Box::new(Leaky { name, w_in, w, lr }))
}

/// Tapped delay line stand-in: [u(t), u(t−1), …, u(t−L)], u(t<0) = u(0).
struct Tdl(usize);

impl Reservoir for Tdl {
    fn name(&self) -> &str {
        "tdl"
    }
    fn input_dim(&self) -> usize {
        12
    }
    fn state_dim(&self) -> usize {
        12 * (self.0 + 1)
    }
    fn neurons(&self) -> usize {
        0
    }
    fn fixed_params(&self) -> usize {
        0
    }
    fn encoding(&self) -> Encoding {
        Encoding::UNIT
    }
    fn run(&self, u: ArrayView2<f64>) -> Result<Run> {
        reservoir::check_inputs(self, u)?;
        let states = Array2::from_shape_fn((u.nrows(), self.state_dim()), |(t, c)| u[[t.saturating_sub(c / 12), c % 12]]);
        Ok(Run { states, ops: Ops::default() })
    }
}

fn kinds() -> Kinds {
    let mut k = Kinds::registry();
    if reservoir::find("lsm").is_err() {
        k.add("lsm", |p, s| {
            let e = get(p, &["n_exc", "n_inh"], "n_exc", 14.0)? as usize;
            let i = get(p, &["n_exc", "n_inh"], "n_inh", 4.0)? as usize;
            leaky("lsm", e + i, 0.9, 0.5, 1.0, s)
        })
        .unwrap();
    }
    if reservoir::find("esn").is_err() {
        k.add("esn", |p, s| {
            let a = ["units", "sr", "lr", "input_scaling"];
            leaky("esn", get(p, &a, "units", 100.0)? as usize, get(p, &a, "sr", 0.9)?, get(p, &a, "lr", 1.0)?, get(p, &a, "input_scaling", 1.0)?, s)
        })
        .unwrap();
    }
    if reservoir::find("tdl").is_err() {
        k.add("tdl", |p, _| Ok(Box::new(Tdl(get(p, &["lags"], "lags", 5.0)? as usize)) as Box<dyn Reservoir>)).unwrap();
    }
    k
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("resbench-e2e-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn harness(out: &Path) -> Harness {
    std::env::set_current_dir(root()).unwrap();
    Harness::new(&root().join("configs/quick.toml"), out, kinds()).unwrap()
}

fn reproduce(out: &Path, threads: usize) -> resbench::experiment::Summary {
    let h = harness(out);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let s = pool.install(|| h.reproduce()).unwrap();
    report::write_all(out).unwrap();
    s
}

fn csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut l = text.lines();
    let h = l.next().unwrap().split(',').map(String::from).collect();
    (h, l.map(|r| r.split(',').map(String::from).collect()).collect())
}

fn col(h: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let i = h.iter().position(|c| c == name).unwrap_or_else(|| panic!("column {name} in {h:?}"));
    rows.iter().map(|r| r[i].parse::<f64>().unwrap_or_else(|_| panic!("{name} = `{}`", r[i]))).collect()
}

const FILES: [&str; 12] = [
    "table1.csv", "table2.csv", "grid.csv", "efficiency.csv", "fig4_grid.svg", "fig6_rates.svg", "fig7_state.svg",
    "fig8_flat.svg", "fig9_slopes.svg", "fig10_fault.svg", "fig11_fault_window.svg", "REPORT.md",
];

#[test]
fn quick_reproduction_end_to_end() {
    let a = fresh("a");
    let first = reproduce(&a, 1);
    assert!(first.final_.ran > 0 && first.structure.ran > 0);

    // every file, headers as documented, values finite and in range
    for f in FILES {
        assert!(a.join(f).exists(), "{f} missing");
    }
    let (h, rows) = csv(&a.join("table1.csv"));
    assert_eq!(h.join(","), "model,terrain,part,leg,seeds,mse_mean,mse_sd,std_pct_mean,std_pct_sd,r_mean,r_sd");
    assert_eq!(rows.len(), 4 * 3 * 2 * 5, "4 models × 3 terrains × 2 parts × 5 legs");
    assert!(col(&h, &rows, "seeds").iter().all(|&s| s == 3.0));
    for (c, lo, hi) in [("mse_mean", 0.0, 1.0), ("mse_sd", 0.0, 1.0), ("std_pct_mean", 0.0, 100.0), ("r_mean", -1.0, 1.0), ("r_sd", 0.0, 2.0)] {
        assert!(col(&h, &rows, c).iter().all(|v| v.is_finite() && *v >= lo && *v <= hi), "{c}");
    }
    let (h, rows) = csv(&a.join("table2.csv"));
    assert_eq!(h.join(","), "model,terrain,scenario,part,leg,seeds,mse_mean,mse_sd,std_pct_mean,std_pct_sd,r_mean,r_sd");
    // per model: clean train+test, 4 leg faults, 1 joint fault, 1 window → 8 groups × 5 legs
    assert_eq!(rows.len(), 4 * 8 * 5);
    assert!(col(&h, &rows, "mse_mean").iter().all(|v| v.is_finite() && *v >= 0.0));
    let (h, rows) = csv(&a.join("grid.csv"));
    assert_eq!(h.join(","), "model,x_param,x,y_param,y,seeds,val_mse_mean,val_mse_sd,silent_frac");
    assert_eq!(rows.len(), 3 * 2);
    assert!(col(&h, &rows, "val_mse_mean").iter().all(|v| v.is_finite() && *v >= 0.0));
    let (h, rows) = csv(&a.join("efficiency.csv"));
    assert_eq!(
        h.join(","),
        "model,kind,params,ridge,neurons,state_dim,trainable_params,fixed_params,synaptic_events_per_sample,\
         neuron_updates_per_sample,multiply_adds_per_sample,ops_per_sample,time_per_sample_us"
    );
    assert_eq!(rows.len(), 4);
    // trainable = (state_dim + 1) × 4 legs, for every model
    let (sd, tr) = (col(&h, &rows, "state_dim"), col(&h, &rows, "trainable_params"));
    assert!(sd.iter().zip(&tr).all(|(s, t)| (s + 1.0) * 4.0 == *t), "{sd:?} {tr:?}");
    assert!(col(&h, &rows, "time_per_sample_us").iter().all(|v| v.is_finite() && *v >= 0.0));
    let md = std::fs::read_to_string(a.join("REPORT.md")).unwrap();
    for f in &FILES[4..11] {
        assert!(md.contains(&format!("]({f})")), "REPORT.md links {f}");
    }
    assert!(md.contains("0.015") && md.contains("6.81"), "paper values beside ours");
    // trace of the window figure marks exactly the configured test samples 20..80 faulty
    let tr = report::traces::Trace::read(&a.join("traces/lsm_small_flat_window_FR_20_80.csv")).unwrap();
    let test = tr.indices("test");
    let faulty: Vec<usize> = test.iter().copied().filter(|&i| tr.faulty[i]).collect();
    assert_eq!(faulty, (test[0] + 20..test[0] + 80).collect::<Vec<_>>());

    // a second run skips every trial
    let again = reproduce(&a, 2);
    for s in [again.structure, again.ridge, again.final_] {
        assert_eq!((s.ran, s.skipped), (0, s.planned));
    }

    // same config and seeds, 2 threads, fresh directory → identical files
    let b = fresh("b");
    reproduce(&b, 2);
    let same = |f: &str| std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap();
    assert!(same("results.csv"), "results.csv differs between 1 and 2 threads");
    for f in ["table1.csv", "table2.csv", "grid.csv", "fig4_grid.svg", "fig8_flat.svg", "fig10_fault.svg", "fig11_fault_window.svg"] {
        assert!(same(f), "{f} differs between 1 and 2 threads");
    }
    for t in std::fs::read_dir(a.join("traces")).unwrap() {
        let n = t.unwrap().file_name();
        assert!(same(&format!("traces/{}", n.to_string_lossy())), "{n:?} differs");
    }

    // `report` redraws from the files alone
    std::fs::remove_file(b.join("table1.csv")).unwrap();
    std::fs::remove_file(b.join("fig8_flat.svg")).unwrap();
    report::write_all(&b).unwrap();
    assert!(same("table1.csv") && same("fig8_flat.svg"));
    if std::env::var_os("RESBENCH_KEEP").is_none() {
        let _ = std::fs::remove_dir_all(&a);
        let _ = std::fs::remove_dir_all(&b);
    }
}

fn config_error(edit: impl Fn(String) -> String) -> String {
    std::env::set_current_dir(root()).unwrap();
    let text = edit(std::fs::read_to_string(root().join("configs/quick.toml")).unwrap());
    match Harness::from_text(&text, Path::new("configs/quick.toml"), &fresh("cfg"), kinds()) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn config_errors_name_the_file_and_key() {
    let e = config_error(|t| t.replace("seeds = 3", "seeds = 3\nsedes = 4"));
    assert!(e.contains("quick.toml") && e.contains("sedes"), "{e}");
    let e = config_error(|t| t.replace("val_frac = 0.2", "val_frac = 1.2"));
    assert!(e.contains("protocol.val_frac"), "{e}");
    let e = config_error(|t| t.replace("start = 20, end = 80", "start = 20, end = 500"));
    assert!(e.contains("scenarios.window.end"), "{e}");
    let e = config_error(|t| t.replace("kind = \"identity\"", "kind = \"nope\""));
    assert!(e.contains("models.kind") && e.contains("nope"), "{e}");
    let e = config_error(|t| t.replace("params = { lags = 3 }", "params = { lagz = 3 }"));
    assert!(e.contains("lagz") && e.contains("tdl"), "{e}");
}
