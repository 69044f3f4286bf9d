//! Deployment end to end: `train` → estimator file → `estimate` (the real binary) reproduces the
//! benchmark's own test predictions bit for bit for every registered model; the file round-trips
//! byte for byte; damaged or incompatible files are refused with a clear message; and `estimate`
//! really streams (each output row arrives before the next input row is written).

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use resbench::data::csv;
use resbench::data::split::Split;
use resbench::deploy::format::{from_text, to_text};
use resbench::deploy::Estimator;
use resbench::experiment::{fit_trial, TrialSpec};
use resbench::readout::Ridge;
use resbench::reservoir::{self, ParamMap, REGISTRY};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fixture() -> PathBuf {
    root().join("tests/fixtures/synthetic.csv")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("resbench-deploy-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn resbench(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_resbench")).args(args).current_dir(root()).output().expect("resbench runs")
}

fn ok(out: &std::process::Output) -> String {
    assert!(out.status.success(), "exit {:?}: {}", out.status.code(), String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout.clone()).unwrap()
}

/// Small but real sizes per kind, so the test stays quick (the LSM keeps its paper defaults).
fn params_for(kind: &str) -> Vec<&'static str> {
    match kind {
        "esn" => vec!["units=60"],
        _ => vec![],
    }
}

#[test]
fn estimate_reproduces_the_run_predictions_bit_for_bit_for_every_model() {
    let dir = scratch("bits");
    let ds = csv::read_dataset(&fixture(), 20).unwrap();
    let fx = fixture().to_string_lossy().into_owned();
    for spec in REGISTRY {
        let sets = params_for(spec.name);
        let file = dir.join(format!("{}.json", spec.name)).to_string_lossy().into_owned();
        let mut args = vec!["train", "--dataset", &fx, "--model", spec.name, "--seed", "3", "--out", &file];
        for s in &sets {
            args.extend(["--set", s]);
        }
        if reservoir::build(spec.name, &reservoir::params::parse_sets(&sets).unwrap(), 3).unwrap().trains() {
            // the estimator file stores readouts over a rebuilt reservoir: refused, with the reason
            let o = resbench(&args);
            let e = String::from_utf8_lossy(&o.stderr).into_owned();
            assert!(!o.status.success() && e.contains("trains its own weights"), "{}: {e}", spec.name);
            continue;
        }
        ok(&resbench(&args));
        let text = ok(&resbench(&["estimate", "--estimator", &file, "--input", &fx]));

        // The benchmark's own trial on the same data, split and seed.
        let params = reservoir::params::parse_sets(&sets).unwrap();
        let model = reservoir::build(spec.name, &params, 3).unwrap();
        let split = Split::chronological(ds.len(), 0.8, 0.0, 10).unwrap();
        let t = TrialSpec { dataset: &ds, split: split.clone(), ridge: Ridge::default(), rls: None, faults: vec![] };
        let fitted = fit_trial(model.as_ref(), &t).unwrap();
        let newtons = fitted.scaler.invert(fitted.outcome.prediction.view());

        let mut lines = text.lines();
        assert!(lines.next().unwrap().starts_with("t_s,grf_FR"));
        let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
        assert_eq!(rows.len(), ds.len(), "{}: one output row per input row", spec.name);
        for r in split.test.clone() {
            for l in 0..4 {
                assert_eq!(
                    rows[r][1 + l].to_bits(),
                    newtons[[r, l]].to_bits(),
                    "{} row {r} leg {l}: estimate {} vs run {}",
                    spec.name,
                    rows[r][1 + l],
                    newtons[[r, l]]
                );
            }
            assert_eq!(rows[r][0], ds.t_s[r]);
        }
        // The estimator's stored test metrics are the run's.
        let est = Estimator::load(Path::new(&file)).unwrap();
        let (a, b) = (est.body.test.grf.mean, fitted.outcome.test.mean);
        for (x, y) in [(a.mse, b.mse), (a.std_pct, b.std_pct), (a.r, b.r)] {
            assert!((x - y).abs() <= 1e-11 * y.abs(), "{}: stored {x} vs run {y}", spec.name);
        }
    }
}

#[test]
fn the_file_round_trips_byte_for_byte_and_online_equals_the_trained_estimator() {
    let dir = scratch("roundtrip");
    let ds = csv::read_dataset(&fixture(), 20).unwrap();
    let params: ParamMap = reservoir::params::parse_sets(&["units=40"]).unwrap();
    let spec = resbench::deploy::TrainSpec {
        dataset: &ds,
        kind: "esn",
        params: &params,
        seed: 9,
        train_frac: 0.8,
        ridge: Ridge::default(),
        rls: None,
    };
    let trained = resbench::deploy::train(&spec).unwrap();
    let a = dir.join("a.json");
    trained.save(&a).unwrap();
    let loaded = Estimator::load(&a).unwrap();
    assert_eq!(loaded.body, trained.body);
    let b = dir.join("b.json");
    loaded.save(&b).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap(), "save ∘ load is the identity");
    // Training again gives the same file (determinism).
    let c = dir.join("c.json");
    resbench::deploy::train(&spec).unwrap().save(&c).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&c).unwrap());
    let (mut x, mut y) = (trained.online(None).unwrap(), loaded.online(None).unwrap());
    for r in 0..ds.len() {
        let row: Vec<f64> = ds.torques.row(r).to_vec();
        assert_eq!(x.step(&row, None).unwrap(), y.step(&row, None).unwrap(), "row {r}");
    }
}

/// Rewrite an estimator file's body through `edit`, with a valid checksum (a file that a
/// different build could have written).
fn rewrite(src: &Path, dst: &Path, edit: impl FnOnce(&mut resbench::deploy::Body)) {
    let (mut body, _) = from_text(src, &std::fs::read_to_string(src).unwrap()).unwrap();
    edit(&mut body);
    std::fs::write(dst, to_text(&body).unwrap()).unwrap();
}

#[test]
fn damaged_and_incompatible_files_are_refused_with_a_clear_message() {
    let dir = scratch("bad");
    let good = dir.join("good.json");
    let fx = fixture().to_string_lossy().into_owned();
    ok(&resbench(&["train", "--dataset", &fx, "--model", "esn", "--set", "units=30", "--out", good.to_str().unwrap()]));
    let text = std::fs::read_to_string(&good).unwrap();
    let load_err = |p: &Path| Estimator::load(p).unwrap_err().to_string();

    let tampered = dir.join("tampered.json");
    let first_weight = text.find("\"weights\": [\n").unwrap() + "\"weights\": [\n".len();
    let at = first_weight + text[first_weight..].find('"').unwrap() + 1;
    let mut t = text.clone().into_bytes();
    t[at + 15] = if t[at + 15] == b'0' { b'1' } else { b'0' }; // flip the last hex digit of a weight
    std::fs::write(&tampered, t).unwrap();
    assert!(load_err(&tampered).contains("checksum mismatch"), "{}", load_err(&tampered));

    let truncated = dir.join("truncated.json");
    std::fs::write(&truncated, &text[..text.len() / 2]).unwrap();
    let e = load_err(&truncated);
    assert!(e.contains("truncated") && e.contains("line"), "{e}");

    let v2 = dir.join("v2.json");
    std::fs::write(&v2, text.replace("\"format_version\": 1", "\"format_version\": 2")).unwrap();
    let e = load_err(&v2);
    assert!(e.contains("format version 2") && e.contains("reads version 1"), "{e}");

    let kind = dir.join("kind.json");
    rewrite(&good, &kind, |b| b.kind = "perceptron".into());
    let e = load_err(&kind);
    assert!(e.contains("perceptron") && e.contains("registered models"), "{e}");

    // Another seed builds another reservoir: the probe refuses it.
    let seed = dir.join("seed.json");
    rewrite(&good, &seed, |b| b.seed += 1);
    let e = load_err(&seed);
    assert!(e.contains("probe") && e.contains("retrain"), "{e}");

    // A torque row with a missing column: the error names the line.
    let rows = std::fs::read_to_string(fixture()).unwrap();
    let mut lines: Vec<String> = rows.lines().take(6).map(String::from).collect();
    let cut = lines[4].rfind(',').unwrap();
    lines[4].truncate(cut);
    let short = dir.join("short.csv");
    std::fs::write(&short, lines.join("\n") + "\n").unwrap();
    let out = resbench(&["estimate", "--estimator", good.to_str().unwrap(), "--input", short.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("line 5") && err.contains("fields"), "{err}");
    // --skip-bad skips it, says so, and writes the other rows.
    let out = resbench(&["estimate", "--estimator", good.to_str().unwrap(), "--input", short.to_str().unwrap(), "--skip-bad"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && err.contains("skipped 1 malformed row") && err.contains("line 5"), "{err}");
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 1 + 4);
}

#[test]
fn estimate_streams_one_row_at_a_time() {
    let dir = scratch("stream");
    let est = dir.join("e.json");
    let fx = fixture().to_string_lossy().into_owned();
    ok(&resbench(&["train", "--dataset", &fx, "--model", "esn", "--set", "units=30", "--out", est.to_str().unwrap()]));
    let mut child = Command::new(env!("CARGO_BIN_EXE_resbench"))
        .args(["estimate", "--estimator", est.to_str().unwrap()])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let text = std::fs::read_to_string(fixture()).unwrap();
    let mut lines = text.lines();
    // Torques only: the GRF columns are optional.
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let keep: Vec<usize> = (0..header.len()).filter(|i| !header[*i].starts_with("grf_")).collect();
    let pick = |l: &str| -> String {
        let f: Vec<&str> = l.split(',').collect();
        keep.iter().map(|i| f[*i]).collect::<Vec<_>>().join(",")
    };
    writeln!(stdin, "{}", pick(&header.join(","))).unwrap();
    stdin.flush().unwrap();
    let mut out = String::new();
    stdout.read_line(&mut out).unwrap();
    assert!(out.starts_with("t_s,grf_FR"), "{out}");
    for (k, l) in lines.take(5).enumerate() {
        let row = pick(l);
        if k == 2 {
            // a partial line waits for the rest
            let (a, b) = row.split_at(row.len() / 2);
            write!(stdin, "{a}").unwrap();
            stdin.flush().unwrap();
            std::thread::sleep(std::time::Duration::from_millis(100));
            writeln!(stdin, "{b}").unwrap();
        } else {
            writeln!(stdin, "{row}").unwrap();
        }
        stdin.flush().unwrap();
        // The output row arrives while stdin stays open (no batch at EOF).
        out.clear();
        stdout.read_line(&mut out).unwrap();
        let f: Vec<&str> = out.trim().split(',').collect();
        assert_eq!(f.len(), 9, "{out}");
        assert_eq!(f[0].parse::<f64>().unwrap(), l.split(',').next().unwrap().parse::<f64>().unwrap());
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    drop(stdin);
    assert!(child.wait().unwrap().success());
}

/// The committed estimators were trained by another build (tests/bad_inputs/make_estimators.py):
/// loading them here must pass the probe and give this build's `run` predictions, bit for bit.
#[test]
fn committed_estimators_from_another_build_give_the_same_bits() {
    let ds = csv::read_dataset(&fixture(), 20).unwrap();
    for (file, kind, sets, seed) in [("good_identity.json", "identity", vec![], 1), ("good_esn.json", "esn", vec!["units=30"], 5)] {
        let est = Estimator::load(&root().join("tests/bad_inputs/estimators").join(file)).unwrap();
        let model = reservoir::build(kind, &reservoir::params::parse_sets(&sets).unwrap(), seed).unwrap();
        let split = Split::chronological(ds.len(), 0.8, 0.0, 10).unwrap();
        let t = TrialSpec { dataset: &ds, split, ridge: Ridge::default(), rls: None, faults: vec![] };
        let fitted = fit_trial(model.as_ref(), &t).unwrap();
        let newtons = fitted.scaler.invert(fitted.outcome.prediction.view());
        let mut online = est.online(None).unwrap();
        for r in 0..ds.len() {
            let e = online.step(&ds.torques.row(r).to_vec(), None).unwrap();
            for l in 0..4 {
                assert_eq!(e.grf_n[l].to_bits(), newtons[[r, l]].to_bits(), "{file} row {r} leg {l}");
            }
        }
    }
}

/// `--adapt`: on a stream whose GRFs are those of training, RLS updates keep the estimate at
/// least as good as the fixed readout, and every update is counted.
#[test]
fn adapt_updates_the_readout_from_measured_grfs() {
    let est = Estimator::load(&root().join("tests/bad_inputs/estimators/good_esn.json")).unwrap();
    let ds = csv::read_dataset(&fixture(), 20).unwrap();
    let err = |adapt: Option<resbench::readout::Rls>| {
        let mut o = est.online(adapt).unwrap();
        let mut sq = 0.0;
        for r in 0..ds.len() {
            let g = ds.grf.row(r).to_vec();
            let e = o.step(&ds.torques.row(r).to_vec(), Some(&g)).unwrap();
            if r >= 480 {
                sq += (0..4).map(|l| (e.grf_n[l] - g[l]).powi(2)).sum::<f64>();
            }
        }
        (sq, o.updates())
    };
    let (fixed, n0) = err(None);
    let (adapted, n1) = err(Some(resbench::readout::Rls { lambda: 0.999, delta: 1e3 }));
    assert_eq!(n0, 0);
    assert_eq!(n1, (ds.len() - est.body.washout) as u64);
    assert!(adapted.is_finite() && adapted < fixed, "adapted {adapted} vs fixed {fixed}");
}
