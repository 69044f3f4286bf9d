//! The sensing ladder's committed datasets (docs/robot.md §8): consecutive rungs differ in
//! exactly the effect named, every rung's run regenerates from its sidecar (a prefix, to keep
//! the test short), and in the paper's conditions the torque channel is the torque the joint
//! applied, checked against an independent statics computation. Physics sanity of every
//! committed dataset (ladder included) is `tests/sim_physics.rs`.
//! Run with `cargo test --release --test ladder`.

use std::path::{Path, PathBuf};

use resbench::data::csv;
use resbench::sim::ladder::{self, differing_fields, RUNGS};
use resbench::sim::{generate_with_diagnostics, SimConfig, Terrain};

fn datasets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets")
}

/// Every committed dataset that is a ladder rung: (rung index, run = seed, csv path, sidecar).
fn committed_rungs() -> Vec<(usize, u64, PathBuf, serde_json::Value)> {
    let mut out = vec![];
    let mut files: Vec<PathBuf> = std::fs::read_dir(datasets()).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "json")).collect();
    files.sort();
    for side in files {
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&side).unwrap()).unwrap();
        if let Some(k) = v.get("ladder").and_then(|l| l.get("rung")).and_then(|r| r.as_u64()) {
            let seed = v["seed"].as_u64().unwrap();
            out.push((k as usize, seed, side.with_extension("csv"), v));
        }
    }
    out
}

fn config_part(v: &serde_json::Value) -> serde_json::Value {
    serde_json::json!({ "params": v["params"], "conditions": v["conditions"], "terrain": v["terrain"], "sampling": v["sampling"] })
}

fn recorded(v: &serde_json::Value) -> SimConfig {
    serde_json::from_value(serde_json::json!({
        "params": v["params"], "conditions": v["conditions"], "terrain": v["terrain"],
        "samples": v["samples"], "seed": v["seed"], "sampling": v["sampling"],
    }))
    .unwrap()
}

#[test]
fn consecutive_rungs_differ_in_exactly_the_effect_they_name() {
    let rungs = committed_rungs();
    for k in 0..RUNGS.len() {
        for run in [1, 2] {
            let n = rungs.iter().filter(|(j, s, ..)| *j == k && *s == run).count();
            assert_eq!(n, 1, "rung {k} ({}) run {run}: {n} committed datasets", RUNGS[k].name);
        }
    }
    let run1 = |k: usize| &rungs.iter().find(|(j, s, ..)| *j == k && *s == 1).unwrap().3;
    for k in 1..RUNGS.len() {
        let (a, b) = (run1(k - 1), run1(k));
        let d = differing_fields(&config_part(a), &config_part(b));
        assert_eq!(d, ladder::sorted(RUNGS[k].fields), "rung {k} ({}) against rung {}: the sidecars differ in {d:?}", RUNGS[k].name, k - 1);
        assert_eq!(b["ladder"]["name"], RUNGS[k].name);
        assert_eq!(b["ladder"]["adds"], RUNGS[k].adds);
    }
    // the two runs of a rung are the same configuration but for the run's start and seed
    for (k, run, path, v) in rungs.iter().filter(|(_, s, ..)| *s == 2) {
        let d = differing_fields(&config_part(run1(*k)), &config_part(v));
        let seeded = ladder::draws_from_seed(&recorded(v));
        let expected: Vec<&str> = if seeded { vec![] } else { vec!["params.stand_s"] };
        assert_eq!(d, expected, "{}: run {run} against run 1", path.display());
    }
}

#[test]
fn every_rung_regenerates_from_its_sidecar() {
    // The first 60 samples of every committed rung and run, regenerated from the sidecar's
    // configuration (with fewer samples: nothing drawn before a sample depends on the run's
    // length on flat ground; rough ground is sized by the run's length, so the rough rung is
    // regenerated whole by `reproduce --regenerate-datasets`, not here).
    let n = 60;
    for (k, run, path, v) in committed_rungs() {
        let mut cfg = recorded(&v);
        if matches!(cfg.terrain, Terrain::Rough { .. }) {
            continue;
        }
        assert_eq!(cfg, SimConfig { samples: cfg.samples, ..ladder::config(k, cfg.samples, run) }, "{}: sidecar is not rung {k}", path.display());
        cfg.samples = n;
        let fresh = csv::to_csv_bytes(&generate_with_diagnostics(&cfg, |_| {}).unwrap().0).unwrap();
        let committed = std::fs::read(&path).unwrap();
        let lines = |b: &[u8]| b.split(|c| *c == b'\n').take(n + 1).map(|l| l.to_vec()).collect::<Vec<_>>();
        assert_eq!(lines(&fresh), lines(&committed), "{}: the first {n} samples do not regenerate", path.display());
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

#[test]
fn in_the_papers_conditions_the_torque_reading_is_the_applied_joint_torque() {
    // Standing still (no gait), the paper's joints hold the robot: the dataset's torque channel
    // (the joint motors' impulse / dt, averaged over the last 50 ms) must equal the window mean
    // of the joint impulses read back from rapier, and the statics of the distal links under the
    // measured foot forces (an independent computation from masses, positions and contacts).
    let mut cfg = ladder::config(0, 20, 1);
    cfg.params.target_speed_m_s = 0.0;
    cfg.params.swing_height_m = 0.0;
    let (ds, d) = generate_with_diagnostics(&cfg, |_| {}).unwrap();
    let g = d.gravity;
    let last = ds.torques.row(ds.len() - 1);
    let total: f64 = ds.grf.row(ds.len() - 1).sum();
    assert!((total / (d.mass_kg * g) - 1.0).abs() < 0.03, "ΣGRF {total} vs m·g");
    for (l, s) in d.snapshot.iter().enumerate() {
        for j in 0..3 {
            let got = last[3 * l + j];
            assert!((got - s.torque[j]).abs() < 1e-9, "leg {l} joint {j}: recorded {got} vs the joint impulse's mean {}", s.torque[j]);
            let p = s.joint_point[j];
            let sub = |a: [f64; 3]| [a[0] - p[0], a[1] - p[1], a[2] - p[2]];
            let mut mo = cross(sub(s.contact_point), s.foot_force);
            for i in j..3 {
                let w = cross(sub(s.link_com[i]), [0.0, 0.0, -s.link_mass[i] * g]);
                mo = [mo[0] + w[0], mo[1] + w[1], mo[2] + w[2]];
            }
            let a = s.joint_axis[j];
            let expected = -(a[0] * mo[0] + a[1] * mo[1] + a[2] * mo[2]);
            let tol = 0.02 + 0.03 * expected.abs();
            assert!((got - expected).abs() < tol, "leg {l} joint {j}: recorded torque {got} N·m vs statics {expected} N·m");
        }
    }
}

// ── Table IV through the harness ───────────────────────────────────────────

fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("resbench-ladder-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A small config on the committed data: the paper's flat set for selection, two rungs.
fn ladder_config(second_rung: &str, second_run1: &str) -> String {
    let d = datasets();
    format!(
        r#"
[protocol]
seeds = 2
selection_seeds = 1
ridges = [1e-3]

[[datasets]]
name = "flat"
path = "{d}/lilibot_flat.csv"

[[models]]
name = "esn"
kind = "esn"
params = {{ units = 20 }}

[[models]]
name = "identity"
kind = "identity"

[[ladder]]
rung = "paper"
run1 = "{d}/lilibot_flat.csv"
run2 = "{d}/lilibot_flat_run2.csv"

[[ladder]]
rung = "{second_rung}"
run1 = "{d}/{second_run1}"
run2 = "{d}/ladder_01_servo_run2.csv"
"#,
        d = d.display()
    )
}

#[test]
fn table_four_runs_every_model_on_every_rung_and_its_unseen_run() {
    use resbench::experiment::{Harness, Kinds};
    let out = fresh("e2e");
    let text = ladder_config("servo", "ladder_01_servo_run1.csv");
    let h = Harness::from_text(&text, Path::new("ladder.toml"), &out, Kinds::registry()).unwrap();
    let s = h.reproduce().unwrap();
    // 2 models × 2 rungs × (run 1, run 1 → run 2) × 2 seeds, and the reference on the 4 terrains;
    // the paper rung's run 1 is Table I's `flat`: its 4 test trials were run by the test stage
    assert_eq!(s.ladder.planned, 2 * 2 * 2 * 2 + 4, "{:?}", s.ladder);
    assert_eq!(s.ladder.skipped, 2 * 2 + 1, "{:?}", s.ladder);
    resbench::diagnostics::ladder::write(&h.config, h.kinds(), &s.selected, &h.ladder_runs(), &out).unwrap();
    resbench::report::write_all(&out).unwrap();
    let t4 = std::fs::read_to_string(out.join("table4.csv")).unwrap();
    let rows: Vec<&str> = t4.lines().skip(1).collect();
    assert_eq!(rows.len(), 2 * 3, "{t4}");
    for r in &rows {
        let c: Vec<&str> = r.split(',').collect();
        assert!(c[1] == "paper" || c[1] == "servo", "{r}");
        let seeds: usize = c[3].parse().unwrap();
        assert!(seeds == 2 || (c[2] == "gait_phase_only" && seeds == 1), "{r}");
        let (test, unseen): (f64, f64) = (c[4].parse().unwrap(), c[10].parse().unwrap());
        assert!(test > 0.0 && test < 1.0 && unseen > 0.0 && unseen < 1.0, "{r}");
    }
    let md = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(md.contains("Table IV") && md.contains("most at `"), "REPORT.md lacks Table IV's findings");
    assert!(std::fs::read_to_string(out.join("fig_ladder.svg")).unwrap().contains("paper: 0.008"), "the paper's value is marked");
    let diag = std::fs::read_to_string(out.join(resbench::diagnostics::ladder::FILE)).unwrap();
    assert_eq!(diag.lines().count(), 1 + 2 * 2, "{diag}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_run_whose_sidecar_names_another_rung_is_refused() {
    use resbench::experiment::{Harness, Kinds};
    let out = fresh("mismatch");
    let text = ladder_config("backlash", "ladder_01_servo_run1.csv");
    let e = Harness::from_text(&text, Path::new("ladder.toml"), &out, Kinds::registry()).err().expect("must fail").to_string();
    assert!(e.contains("ladder_01_servo_run1.csv") && e.contains("rung `servo`") && e.contains("backlash"), "{e}");
}
