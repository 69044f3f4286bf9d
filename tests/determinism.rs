//! Determinism of the real binary: `resbench reproduce --config configs/quick.toml` twice with
//! RAYON_NUM_THREADS=1 and once with =2 gives byte-identical outputs. Measured times are the only
//! exception (timings.csv, and the time column of efficiency.csv and of REPORT.md's efficiency
//! table), and are compared with those removed.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn run(threads: &str, out: &Path) {
    let _ = std::fs::remove_dir_all(out);
    let o = Command::new(env!("CARGO_BIN_EXE_resbench"))
        .args(["reproduce", "--config", "configs/quick.toml", "--out"])
        .arg(out)
        .env("RAYON_NUM_THREADS", threads)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut m = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.file_name().unwrap() != "timings.csv" {
                let bytes = std::fs::read(&p).unwrap();
                m.insert(p.strip_prefix(dir).unwrap().to_path_buf(), without_times(&p, bytes));
            }
        }
    }
    m
}

/// Drop measured times: the last two columns of efficiency.csv and of REPORT.md's efficiency
/// table (time per sample, training time per trial).
fn without_times(p: &Path, bytes: Vec<u8>) -> Vec<u8> {
    let name = p.file_name().unwrap().to_string_lossy();
    if name != "efficiency.csv" && name != "REPORT.md" {
        return bytes;
    }
    let text = String::from_utf8(bytes).unwrap();
    let mut in_eff = name == "efficiency.csv";
    let mut out = String::new();
    for line in text.lines() {
        if name == "REPORT.md" && line.starts_with("## ") {
            in_eff = line.contains("Efficiency");
        }
        let sep = if name == "efficiency.csv" { ',' } else { '|' };
        // the last two columns: time per sample and training time per trial
        let drop = |l: &'_ str| -> String { l.trim_end_matches(sep).rsplit_once(sep).map_or(l, |(a, _)| a).to_string() };
        let kept = if in_eff { drop(&drop(line)) } else { line.to_string() };
        out.push_str(&kept);
        out.push('\n');
    }
    out.into_bytes()
}

#[test]
fn quick_reproduce_is_byte_identical_across_runs_and_thread_counts() {
    let base = std::env::temp_dir().join(format!("resbench-det-{}", std::process::id()));
    let (a, b, c) = (base.join("t1a"), base.join("t1b"), base.join("t2"));
    run("1", &a);
    run("1", &b);
    run("2", &c);
    let (fa, fb, fc) = (files(&a), files(&b), files(&c));
    assert!(fa.len() >= 15, "{:?}", fa.keys());
    assert_eq!(fa.keys().collect::<Vec<_>>(), fc.keys().collect::<Vec<_>>());
    for (k, v) in &fa {
        assert!(v == &fb[k], "{} differs between two 1-thread runs", k.display());
        assert!(v == &fc[k], "{} differs between 1 and 2 threads", k.display());
    }
    std::fs::remove_dir_all(base).unwrap();
}
