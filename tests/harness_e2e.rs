//! End-to-end: configs/quick.toml on the fixture, through the harness API, with the registered
//! models (lsm, esn, identity, tdl, nvar, gru); the figure model (an LSM) records its own spike trace.

use std::path::{Path, PathBuf};

use resbench::experiment::{Harness, Kinds};
use resbench::report;

fn kinds() -> Kinds {
    Kinds::registry()
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("resbench-e2e-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// configs/quick.toml with its dataset paths made absolute, so that nothing depends on the
/// process's working directory.
fn quick_text() -> String {
    let text = std::fs::read_to_string(root().join("configs/quick.toml")).unwrap();
    text.replace("path = \"tests/", &format!("path = \"{}/tests/", root().display()))
}

fn harness(out: &Path) -> Harness {
    Harness::from_text(&quick_text(), &root().join("configs/quick.toml"), out, kinds()).unwrap()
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
    assert_eq!(rows.len(), 6 * 3 * 2 * 5, "6 models × 3 terrains × 2 parts × 5 legs");
    assert!(col(&h, &rows, "seeds").iter().all(|&s| s == 3.0));
    for (c, lo, hi) in [("mse_mean", 0.0, 1.0), ("mse_sd", 0.0, 1.0), ("std_pct_mean", 0.0, 100.0), ("r_mean", -1.0, 1.0), ("r_sd", 0.0, 2.0)] {
        assert!(col(&h, &rows, c).iter().all(|v| v.is_finite() && *v >= lo && *v <= hi), "{c}");
    }
    let (h, rows) = csv(&a.join("table2.csv"));
    assert_eq!(h.join(","), "model,terrain,scenario,part,leg,seeds,mse_mean,mse_sd,std_pct_mean,std_pct_sd,r_mean,r_sd");
    // per model: clean train+test, 4 leg faults, 1 joint fault, 1 window → 8 groups × 5 legs
    assert_eq!(rows.len(), 6 * 8 * 5);
    assert!(col(&h, &rows, "mse_mean").iter().all(|v| v.is_finite() && *v >= 0.0));
    let (h, rows) = csv(&a.join("grid.csv"));
    assert_eq!(h.join(","), "model,x_param,x,y_param,y,seeds,val_mse_mean,val_mse_sd,silent_frac");
    assert_eq!(rows.len(), 3 * 2);
    assert!(col(&h, &rows, "val_mse_mean").iter().all(|v| v.is_finite() && *v >= 0.0));
    let (h, rows) = csv(&a.join("efficiency.csv"));
    assert_eq!(
        h.join(","),
        "model,kind,params,ridge,neurons,state_dim,trainable_params,fixed_params,synaptic_events_per_sample,\
         neuron_updates_per_sample,multiply_adds_per_sample,ops_per_sample,energy_per_estimate_nj,time_per_sample_us,train_time_s"
    );
    // energy per estimate from the counts and the published per-operation energies (Loihi:
    // 23.6 pJ per synaptic op, 52 pJ per neuron update; 32-bit float multiply-add 3.7 + 0.9 pJ),
    // readout included (one multiply-add per readout weight, 4 legs × (state_dim + 1))
    let e = col(&h, &rows, "energy_per_estimate_nj");
    let (syn, upd, mac) = (col(&h, &rows, "synaptic_events_per_sample"), col(&h, &rows, "neuron_updates_per_sample"), col(&h, &rows, "multiply_adds_per_sample"));
    let sd = col(&h, &rows, "state_dim");
    for i in 0..rows.len() {
        let want = (syn[i] * 23.6 + upd[i] * 52.0 + (mac[i] + 4.0 * (sd[i] + 1.0)) * 4.6) / 1000.0;
        assert!((e[i] - want).abs() <= 1e-9 * want.max(1.0), "row {i}: {} nJ, expected {want}", e[i]);
        assert!(e[i] > 0.0);
    }
    assert_eq!(rows.len(), 6);
    // trainable = (state_dim + 1) × 4 legs for every fixed reservoir; the GRU adds its own
    // 3H(D + H) + 6H recurrent and (H + 1)·4 head weights (H = 8, D = 12)
    let (sd, tr) = (col(&h, &rows, "state_dim"), col(&h, &rows, "trainable_params"));
    let kind = |i: usize| rows[i][h.iter().position(|c| c == "kind").unwrap()].clone();
    for i in 0..rows.len() {
        let gru = if kind(i) == "gru" { 3.0 * 8.0 * 20.0 + 48.0 + 36.0 } else { 0.0 };
        assert_eq!((sd[i] + 1.0) * 4.0 + gru, tr[i], "{}: state_dim {}, trainable {}", kind(i), sd[i], tr[i]);
    }
    assert!(col(&h, &rows, "time_per_sample_us").iter().all(|v| v.is_finite() && *v >= 0.0));
    assert!(col(&h, &rows, "train_time_s").iter().all(|v| v.is_finite() && *v >= 0.0));
    let md = std::fs::read_to_string(a.join("REPORT.md")).unwrap();
    for f in &FILES[4..11] {
        assert!(md.contains(&format!("]({f})")), "REPORT.md links {f}");
    }
    // Table I of REPORT.md: the paper's flat row, then each selected model's row with our
    // four-leg mean test MSE from table1.csv
    let (h, rows) = csv(&a.join("table1.csv"));
    let lines: Vec<&str> = md.lines().collect();
    let paper = lines.iter().position(|l| l.starts_with("| flat | **paper** | 0.008 | 0.008 | 6.81 | 6.75 |")).expect("the paper's flat row");
    let mse = col(&h, &rows, "mse_mean");
    for model in ["lsm_small", "esn", "identity", "tdl", "nvar", "gru"] {
        let cell = |c: &str| h.iter().position(|x| x == c).unwrap();
        let i = rows
            .iter()
            .position(|r| r[cell("model")] == model && r[cell("terrain")] == "flat" && r[cell("part")] == "test" && r[cell("leg")] == "mean")
            .unwrap_or_else(|| panic!("table1.csv has no flat test mean of {model}"));
        let ours = lines[paper + 1..].iter().take(6).find(|l| l.starts_with(&format!("| flat | {model} |"))).unwrap_or_else(|| panic!("no {model} row beside the paper's"));
        let test_mse: f64 = ours.split('|').nth(4).and_then(|c| c.split('±').next()).and_then(|v| v.trim().parse().ok()).unwrap();
        assert!((test_mse - mse[i]).abs() <= 0.5e-4 + 1e-12, "{model}: REPORT.md {test_mse}, table1.csv {}", mse[i]);
    }
    // Table III: flat → downhill is the same file, so every model and seed has exactly Table I's
    // flat test metrics (the transfer sequence is flat's training part + the same file's test part)
    let rows = resbench::results::store::read(&a.join("results.csv")).unwrap();
    let transfer: Vec<_> = rows.iter().filter(|r| r.terrain == "flat>downhill").collect();
    assert_eq!(transfer.len(), 6 * 3, "6 models × 3 seeds");
    for t in &transfer {
        let same = rows
            .iter()
            .find(|r| r.terrain == "flat" && r.model == t.model && r.params == t.params && r.seed == t.seed && r.ridge == t.ridge && r.scenario == "clean" && r.n_val == 0)
            .expect("the Table I row of the same model and seed");
        assert_eq!((t.n_train, t.n_test), (same.n_train, same.n_test));
        assert_eq!(format!("{:?}", t.test), format!("{:?}", same.test), "{}: transfer on identical samples = Table I", t.key);
    }
    let (h, t3) = csv(&a.join("table3.csv"));
    assert_eq!(h.join(","), "model,train,test,seeds,mse_mean,mse_sd,r_mean,r_sd");
    assert_eq!(t3.len(), 6 * 2, "6 models × (flat → flat, flat → downhill)");
    assert!(md.contains("## Table III") && md.contains("| flat → downhill |"), "REPORT.md has Table III");

    // every trial of the trained model wrote its training curve (at most its 5 epochs, finite),
    // and no fixed reservoir did
    let curves = resbench::results::store::read_curves(&a.join(resbench::results::TRAINING)).unwrap();
    let gru_keys: std::collections::BTreeSet<&str> = rows.iter().filter(|r| r.kind == "gru").map(|r| r.key.as_str()).collect();
    let curve_keys: std::collections::BTreeSet<&str> = curves.iter().map(|(k, _)| k.as_str()).collect();
    assert!(!gru_keys.is_empty());
    assert_eq!(curve_keys, gru_keys, "training.csv has a curve for exactly the trained model's trials");
    for key in &gru_keys {
        let c: Vec<_> = curves.iter().filter(|(k, _)| k == key).map(|(_, e)| *e).collect();
        assert!((1..=5).contains(&c.len()) && c.iter().enumerate().all(|(i, e)| e.epoch == i + 1 && e.train_mse.is_finite() && e.val_mse.is_finite()), "{key}: {c:?}");
    }

    assert!(a.join("fig_training.svg").exists() && md.contains("](fig_training.svg)"), "the training curve is drawn and linked");

    // trace of the window figure marks exactly the configured test samples 20..80 faulty
    let tr = resbench::results::Trace::read(&a.join("traces/lsm_small_flat_window_FR_20_80.csv")).unwrap();
    let test = tr.indices(resbench::results::Part::Test);
    let faulty: Vec<usize> = test.iter().copied().filter(|&i| tr.faulty[i]).collect();
    assert_eq!(faulty, (test[0] + 20..test[0] + 80).collect::<Vec<_>>());

    // the GRU runs on the frontier at both budgets unsearched (`sized`), its ridge chosen
    let (h, fr) = csv(&a.join("frontier.csv"));
    let c = |n: &str| h.iter().position(|x| x == n).unwrap();
    let sized: Vec<(&str, &str)> = fr.iter().filter(|r| r[c("role")] == "sized").map(|r| (r[c("model")].as_str(), r[c("budget")].as_str())).collect();
    assert_eq!(sized, [("gru", "8"), ("gru", "18")], "one sized point per budget");
    for r in fr.iter().filter(|r| r[c("role")] == "sized") {
        assert!(r[c("params")].contains(&format!("hidden={}", r[c("budget")])), "the budget is the GRU's size: {}", r[c("params")]);
    }
    assert!(md.contains("`gru` (run at every budget, not searched)"), "REPORT.md says the GRU is not searched");

    // the report answers first: findings, rankings (Welch + Holm) and the heatmap before Table I
    let at = |s: &str| md.find(s).unwrap_or_else(|| panic!("REPORT.md lacks {s}"));
    assert!(at("## Answers") < at("## Rankings") && at("## Rankings") < at("## Heatmap") && at("## Heatmap") < at("## Table I"));
    let answers = &md[at("## Answers")..at("## Rankings")];
    assert!((1..=8).contains(&answers.lines().filter(|l| l.starts_with("- ")).count()), "{answers}");
    assert!(md.contains("](fig_heatmap.svg)") && a.join("fig_heatmap.svg").exists());
    let (h, cmp) = csv(&a.join("comparisons.csv"));
    assert_eq!(h.join(","), "group,dataset,model_a,model_b,seeds_a,seeds_b,mse_a,mse_b,ratio_b_over_a,t,df,p,p_holm,separated,test");
    assert_eq!(cmp.len(), 3 * 6 * 5 / 2, "every pair of the 6 models on each of the 3 datasets");
    let c = |n: &str| h.iter().position(|x| x == n).unwrap();
    for r in &cmp {
        let (p, ph): (f64, f64) = (r[c("p")].parse().unwrap(), r[c("p_holm")].parse().unwrap());
        assert!((0.0..=1.0).contains(&p) && ph >= p - 1e-15 && ph <= 1.0, "Holm never lowers p: {r:?}");
        // a is the better-ranked model of the pair
        assert!(r[c("mse_a")].parse::<f64>().unwrap() <= r[c("mse_b")].parse::<f64>().unwrap(), "{r:?}");
        // two models without random weights give one number each: p is 0 or 1
        let det = |m: &str| ["identity", "tdl", "nvar"].contains(&m);
        if det(&r[c("model_a")]) && det(&r[c("model_b")]) {
            assert!(p == 0.0 || p == 1.0, "{r:?}");
        }
    }

    // `reproduce --prune`: with `identity` taken out of the config, exactly its rows go and the
    // others keep their order (a run of the smaller config from scratch writes that file)
    let d = fresh("d");
    std::fs::create_dir_all(&d).unwrap();
    for f in ["results.csv", "timings.csv", "training.csv"] {
        std::fs::copy(a.join(f), d.join(f)).unwrap();
    }
    let text = quick_text().replace("[[models]]\nname = \"identity\"\nkind = \"identity\"\n", "");
    assert!(!text.contains("name = \"identity\""), "quick.toml's identity entry changed");
    let h = Harness::from_text(&text, &root().join("configs/quick.toml"), &d, kinds()).unwrap();
    let p = resbench::experiment::merge::prune(&h, &resbench::experiment::stages::Pipeline::Reproduce).unwrap();
    let whole = std::fs::read_to_string(a.join("results.csv")).unwrap();
    let want: Vec<&str> = whole.lines().filter(|l| !l.starts_with("identity|")).collect();
    assert!(want.len() < whole.lines().count());
    assert_eq!((p.kept, p.dropped), (want.len() - 1, whole.lines().count() - want.len()));
    assert_eq!(std::fs::read_to_string(d.join("results.csv")).unwrap(), format!("{}\n", want.join("\n")));
    let timings = std::fs::read_to_string(d.join("timings.csv")).unwrap();
    assert_eq!(timings.lines().count(), want.len(), "one timing per kept row");
    let _ = std::fs::remove_dir_all(&d);

    // a second run skips every trial
    let again = reproduce(&a, 2);
    for s in [again.structure, again.ridge, again.final_, again.transfer] {
        assert_eq!((s.ran, s.skipped), (0, s.planned));
    }

    // same config and seeds, 2 threads, fresh directory → identical files
    let b = fresh("b");
    reproduce(&b, 2);
    let same = |f: &str| std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap();
    assert!(same("results.csv"), "results.csv differs between 1 and 2 threads");
    for f in [
        "table1.csv", "table2.csv", "grid.csv", "fig4_grid.svg", "fig6_rates.svg", "fig7_state.svg", "fig8_flat.svg",
        "fig10_fault.svg", "fig11_fault_window.svg",
    ] {
        assert!(same(f), "{f} differs between 1 and 2 threads");
    }
    for t in std::fs::read_dir(a.join("traces")).unwrap() {
        let n = t.unwrap().file_name();
        assert!(same(&format!("traces/{}", n.to_string_lossy())), "{n:?} differs");
    }

    // crash safety: a run killed part-way (half the rows, then a torn row) resumes and ends with
    // the same results as the uninterrupted run; every earlier row is kept as it was
    let c = fresh("c");
    std::fs::create_dir_all(&c).unwrap();
    let whole = std::fs::read_to_string(a.join("results.csv")).unwrap();
    let lines: Vec<&str> = whole.lines().collect();
    let keep = lines.len() / 2;
    let torn = format!("{}\n{}", lines[..keep].join("\n"), &lines[keep][..lines[keep].len() / 3]);
    std::fs::write(c.join("results.csv"), &torn).unwrap();
    let resumed = reproduce(&c, 2);
    let ran = resumed.structure.ran + resumed.ridge.ran + resumed.final_.ran + resumed.transfer.ran + resumed.frontier.search.ran + resumed.frontier.test.ran;
    assert_eq!(ran, lines.len() - keep, "only the lost trials are recomputed");
    let after = std::fs::read_to_string(c.join("results.csv")).unwrap();
    assert!(after.starts_with(&format!("{}\n", lines[..keep].join("\n"))), "earlier rows kept");
    let sorted = |t: &str| {
        let mut v: Vec<String> = t.lines().map(String::from).collect();
        v.sort();
        v
    };
    assert_eq!(sorted(&after), sorted(&whole), "the resumed run has every trial, with the same numbers");
    let _ = std::fs::remove_dir_all(&c);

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
    let text = edit(quick_text());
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
