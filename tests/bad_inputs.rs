//! The bad-input corpus (tests/bad_inputs/cases.toml): every malformed dataset, config or NEST
//! replay directory makes the real binary exit non-zero, without a panic, with a message naming
//! the file and the row/field.
//! The well-formed variants under tests/bad_inputs/good/ must load and run.

use std::path::{Path, PathBuf};
use std::process::Command;

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs")
}

fn resbench(args: &[String]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_resbench"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the resbench binary runs")
}

#[derive(serde::Deserialize)]
struct Cases {
    case: Vec<Case>,
}

#[derive(serde::Deserialize)]
struct Case {
    file: String,
    /// Command line; `{file}` is replaced by the case's path. Default: a `run` with `identity`.
    #[serde(default)]
    args: Option<Vec<String>>,
    expect: Vec<String>,
}

#[test]
fn every_bad_input_fails_cleanly_and_names_where() {
    let text = std::fs::read_to_string(corpus().join("cases.toml")).unwrap();
    let cases: Cases = toml::from_str(&text).unwrap();
    assert!(cases.case.len() >= 30, "the corpus should have at least 30 cases");
    let mut failures = Vec::new();
    for c in &cases.case {
        let path = corpus().join(&c.file).to_string_lossy().into_owned();
        let args: Vec<String> = c
            .args
            .clone()
            .unwrap_or_else(|| ["run", "--dataset", "{file}", "--model", "identity"].map(String::from).to_vec())
            .into_iter()
            .map(|a| a.replace("{file}", &path))
            .collect();
        let out = resbench(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        let missing: Vec<&String> = c.expect.iter().filter(|e| !stderr.contains(e.as_str())).collect();
        if out.status.success() || stderr.contains("panicked") || !missing.is_empty() {
            failures.push(format!(
                "{}: exit {:?}, missing {:?} in stderr:\n{}",
                c.file,
                out.status.code(),
                missing,
                stderr.trim()
            ));
        }
    }
    assert!(failures.is_empty(), "{} case(s) failed:\n{}", failures.len(), failures.join("\n\n"));
}

#[test]
fn well_formed_variants_load_and_run() {
    let mut n = 0;
    for entry in std::fs::read_dir(corpus().join("good")).unwrap() {
        let path = entry.unwrap().path();
        let out = resbench(&["run", "--dataset", &path.to_string_lossy(), "--model", "identity"].map(String::from));
        assert!(
            out.status.success(),
            "{} should load: {}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        n += 1;
    }
    assert!(n >= 4);
}

/// The NEST replay directories the bad cases are made from (tests/bad_inputs/make_nest.py)
/// replay cleanly: each case's error comes from its one defect.
#[test]
fn the_nest_base_directories_replay_with_all_match() {
    for dir in ["nest/lsm_base", "nest/lif_base"] {
        let out = resbench(&["replay".to_string(), corpus().join(dir).to_string_lossy().into_owned()]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success() && stdout.contains("ALL MATCH"), "{dir}: {stdout}{}", String::from_utf8_lossy(&out.stderr));
    }
}

/// Output into a pipe whose reader has gone (`resbench list | true`) ends the program quietly
/// with status 0, and output into a full device fails with an error naming stdout; neither
/// panics (`println!` would, in both).
#[test]
fn closed_or_full_stdout_is_not_a_panic() {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader); // the reader is gone before the first line is written
    let out = Command::new(env!("CARGO_BIN_EXE_resbench")).arg("list").stdout(writer).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && stderr.is_empty(), "closed pipe: exit {:?}, stderr {stderr}", out.status.code());

    if let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let out = Command::new(env!("CARGO_BIN_EXE_resbench")).arg("list").stdout(full).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "full device: {stderr}");
        assert!(stderr.contains("error: writing to stdout") && !stderr.contains("panicked"), "{stderr}");
    }
}
