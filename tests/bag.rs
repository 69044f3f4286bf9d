//! Streams that notice time, bag import edge cases and the mapping's errors (docs/deployment.md).
//! The round trip through an independent bag writer and reader is in python/tests/test_bag.py.

use std::path::{Path, PathBuf};
use std::process::Command;

use resbench::bag::mapping::Mapping;
use resbench::bag::writer::{write_robot_bag, RobotBagSpec};
use resbench::bag::{import, ImportOptions, Resample};
use resbench::data::csv;
use resbench::data::timing::OnGap;
use resbench::deploy::{run_stream, run_stream_with, Estimator, Sinks, StreamOptions};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fixture() -> PathBuf {
    root().join("tests/fixtures/synthetic.csv")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("resbench-bag-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn resbench(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_resbench")).args(args).current_dir(root()).output().expect("resbench runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A small ESN estimator trained on the synthetic fixture (50 ms samples).
fn estimator(dir: &Path) -> PathBuf {
    let est = dir.join("e.json");
    let fx = fixture();
    let out = resbench(&["train", "--dataset", fx.to_str().unwrap(), "--model", "esn", "--set", "units=30", "--out", est.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    est
}

/// The fixture's first 80 rows with rows 31–59 left out (a 1.5 s gap after t = 1.5 s) and row 70
/// stamped 0.1 s before row 69 (a step back).
fn irregular(dir: &Path) -> PathBuf {
    let all = std::fs::read_to_string(fixture()).unwrap();
    let lines: Vec<&str> = all.lines().collect();
    let mut out = vec![lines[0].to_string()];
    for (i, l) in lines.iter().enumerate().skip(1).take(80) {
        let r = i - 1;
        if (31..=59).contains(&r) {
            continue;
        }
        if r == 70 {
            let (_, rest) = l.split_once(',').unwrap();
            out.push(format!("{},{rest}", (r as f64 - 3.0) * 0.05));
        } else {
            out.push(l.to_string());
        }
    }
    let p = dir.join("irregular.csv");
    std::fs::write(&p, out.join("\n") + "\n").unwrap();
    p
}

#[test]
fn estimate_reports_a_gap_and_a_step_back_with_times_sizes_and_counts() {
    let dir = scratch("gaps");
    let est = estimator(&dir);
    let input = irregular(&dir);
    let out = resbench(&["estimate", "--estimator", est.to_str().unwrap(), "--input", input.to_str().unwrap()]);
    let err = text(&out.stderr);
    assert!(out.status.success(), "{err}");
    // line 33 holds row 60 (t = 3.0 s) after row 30 (t = 1.5 s): 29 samples missing
    assert!(
        err.contains("line 33: gap: t_s = 3 s is 1.5 s after the previous 1.5 s (1.45 s late; 29 samples missing at the 0.05 s period)"),
        "{err}"
    );
    // line 43 holds row 70 stamped 3.35 s after row 69 at 3.45 s, then row 71 (3.55 s) is a gap of 0.2 s
    assert!(err.contains("line 43: step back: t_s = 3.35 s is 0.1 s before the previous 3.45 s"), "{err}");
    assert!(err.contains("line 44: gap: t_s = 3.55 s is 0.2 s after the previous 3.35 s (0.15 s late; 3 samples missing"), "{err}");
    assert!(err.contains("3 irregular sample times: 2 gaps (32 samples missing), 0 repeats, 1 step back (--on-gap warn)"), "{err}");
    // one row out per row in, whatever the times
    assert_eq!(text(&out.stdout).lines().count(), 1 + 51);

    // --on-gap error stops at the first, naming the line, the time and the size
    let out = resbench(&["estimate", "--estimator", est.to_str().unwrap(), "--input", input.to_str().unwrap(), "--on-gap", "error"]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("irregular.csv: line 33: gap: t_s = 3 s is 1.5 s after the previous 1.5 s") && err.contains("(--on-gap error)"), "{err}");
    assert_eq!(text(&out.stdout).lines().count(), 1 + 31, "the rows before the gap were estimated and flushed");

    // a repeated row
    let all = std::fs::read_to_string(fixture()).unwrap();
    let lines: Vec<&str> = all.lines().take(8).collect();
    let mut rep: Vec<&str> = lines.clone();
    rep.insert(5, lines[4]);
    let rp = dir.join("repeat.csv");
    std::fs::write(&rp, rep.join("\n") + "\n").unwrap();
    let out = resbench(&["estimate", "--estimator", est.to_str().unwrap(), "--input", rp.to_str().unwrap(), "--on-gap", "error"]);
    let err = text(&out.stderr);
    assert!(!out.status.success() && err.contains("line 6: repeat: t_s = 0.15 s again"), "{err}");
}

#[test]
fn reset_restarts_the_reservoir_as_a_fresh_estimator_would() {
    let dir = scratch("reset");
    let est_path = estimator(&dir);
    let est = Estimator::load(&est_path).unwrap();
    let input = irregular(&dir);
    let opts = StreamOptions { source: "irregular".into(), on_gap: OnGap::Reset, ..Default::default() };
    let mut warnings = Vec::new();
    let mut out = Vec::new();
    let s = {
        let mut warn = |w: &str| warnings.push(w.to_string());
        let mut sinks = Sinks { warn: &mut warn, bag: None, origin_ns: 0 };
        run_stream_with(&est, std::io::BufReader::new(std::fs::File::open(&input).unwrap()), &mut out, &opts, &mut sinks).unwrap()
    };
    assert_eq!((s.time.gaps, s.time.step_backs, s.time.resets, s.time.missing), (2, 1, 3, 32));
    assert!(warnings[0].contains("line 33: gap") && warnings[0].contains("the reservoir restarts here"), "{warnings:?}");
    // after the first reset (line 33) and before the next (line 43): rows 60 … 69 as a fresh run
    let all = std::fs::read_to_string(&input).unwrap();
    let lines: Vec<&str> = all.lines().collect();
    let part = format!("{}\n{}\n", lines[0], lines[32..42].join("\n"));
    let mut fresh = Vec::new();
    run_stream(&est, part.as_bytes(), &mut fresh, &StreamOptions::default()).unwrap();
    let got: Vec<String> = text(&out).lines().skip(1 + 31).take(10).map(String::from).collect();
    let want: Vec<String> = text(&fresh).lines().skip(1).map(String::from).collect();
    assert_eq!(got, want);
    // warn mode gives other numbers there (the reservoir carried on)
    let mut warned = Vec::new();
    run_stream(&est, std::io::BufReader::new(std::fs::File::open(&input).unwrap()), &mut warned, &StreamOptions::default()).unwrap();
    assert_ne!(text(&warned).lines().nth(1 + 31).unwrap(), got[0]);
}

#[test]
fn mapping_errors_name_the_key() {
    let dir = scratch("mapping");
    for (toml, want) in [
        ("[torque]\ntopik = \"/js\"\n", "unknown field `topik`"),
        ("[torque.sign]\nFR_h2 = 3\n", "key `torque.sign.FR_h2` = 3: expected 1 or -1"),
        ("[grf.topics]\nFX = \"/f\"\n", "key `grf.topics.FX`: `FX` is not a schema name"),
        ("[grf]\nunit = \"lbf\"\n", "key `grf.unit` = \"lbf\": expected one of N, mN, kN, kgf"),
        ("[grf]\nkind = \"array\"\ntopic = \"/f\"\n", "key `grf.index` is missing"),
    ] {
        let m = dir.join("m.toml");
        std::fs::write(&m, toml).unwrap();
        let out = resbench(&["import", "nothing.mcap", "--out", dir.join("x.csv").to_str().unwrap(), "--map", m.to_str().unwrap()]);
        let err = text(&out.stderr);
        assert!(!out.status.success() && err.contains("m.toml") && err.contains(want), "{toml}: {err}");
    }
    // the TOML error points at the line
    let e = Mapping::from_text(Path::new("m.toml"), "[grf]\nkind = \"wrench\"\ncomponent = \"w\"\n").unwrap_err().to_string();
    assert!(e.contains("line 3") && e.contains("`w`"), "{e}");
}

#[test]
fn a_bag_round_trips_and_an_unreadable_chunk_is_reported_with_its_times() {
    let dir = scratch("roundtrip");
    let ds = csv::read_dataset(&fixture(), 20).unwrap().head(200);
    let spec = RobotBagSpec { jitter_ns: 0, chunk_size: Some(256 * 1024), ..Default::default() };
    let bag = dir.join("r.mcap");
    let n = write_robot_bag(&bag, &ds, &spec).unwrap();
    assert_eq!(n, 4976 + 4 * 9951);
    let opts = ImportOptions { resample: Resample::Last, ..Default::default() };
    let got = import(&bag, &opts, &mut |w| panic!("no warning expected: {w}")).unwrap();
    // without jitter the last message of each window is at the sample time: the very samples
    let k0 = ((got.origin_ns - spec.base_ns) / 50_000_000) as usize;
    assert_eq!(k0, 1);
    assert_eq!(got.len(), 198);
    for r in 0..got.len() {
        for c in 0..12 {
            assert!((got.torques[r][c] - ds.torques[[k0 + r, c]]).abs() <= 1e-12 * (1.0 + ds.torques[[k0 + r, c]].abs()));
        }
        let g = got.grf.as_ref().unwrap();
        assert!((g[r][2] - ds.grf[[k0 + r, 2]]).abs() <= 1e-12 * (1.0 + ds.grf[[k0 + r, 2]].abs()));
    }
    // Corrupt one chunk in the middle of the file: it is reported, its samples are a gap.
    let mut bytes = std::fs::read(&bag).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let mut idx = summary.chunk_indexes.clone();
    idx.sort_by_key(|c| c.chunk_start_offset);
    let c = &idx[idx.len() / 2];
    let mid = (c.chunk_start_offset + c.chunk_length / 2) as usize;
    for b in &mut bytes[mid..mid + 64] {
        *b ^= 0x5a;
    }
    let bad = dir.join("bad.mcap");
    std::fs::write(&bad, &bytes).unwrap();
    let mut warnings = Vec::new();
    let got = import(&bad, &opts, &mut |w| warnings.push(w.to_string())).unwrap();
    assert_eq!(got.unreadable.len(), 1);
    let w = &warnings[0];
    assert!(w.contains("unreadable chunk at byte") && w.contains("are left out") && w.contains("/joint_states"), "{w}");
    assert!(warnings.iter().any(|w| w.contains("gap:")), "{warnings:?}");
    assert!(got.time.gaps >= 1 && got.len() < 198);
    let strict = ImportOptions { on_gap: OnGap::Error, ..opts.clone() };
    let e = import(&bad, &strict, &mut |_| {}).unwrap_err().to_string();
    assert!(e.contains("unreadable chunk") && e.contains("--on-gap error"), "{e}");

    // A recording cut off (no summary, a chunk cut short): read linearly up to the cut, said so.
    let all = std::fs::read(&bag).unwrap();
    let cut = dir.join("cut.mcap");
    std::fs::write(&cut, &all[..all.len() * 6 / 10]).unwrap();
    let mut warnings = Vec::new();
    let got = import(&cut, &opts, &mut |w| warnings.push(w.to_string())).unwrap();
    assert!(got.linear_reason.as_deref().unwrap().contains("recording cut off"), "{:?}", got.linear_reason);
    assert!(warnings[0].contains("unreadable data after the message logged at 170000000") && warnings[0].contains("the rest of the file is left out"), "{warnings:?}");
    assert!(got.len() > 50 && got.len() < 198, "{}", got.len());
}

#[test]
fn an_array_message_with_log_times_and_a_bag_without_forces() {
    // A robot that publishes its foot forces as one Float64MultiArray, and a bag of joints only.
    use mcap::records::MessageHeader;
    use resbench::bag::messages::{encode, schema_text, Float64MultiArray};
    let dir = scratch("array");
    let ds = csv::read_dataset(&fixture(), 20).unwrap().head(60);
    let joints = dir.join("joints.mcap");
    write_robot_bag(&joints, &ds, &RobotBagSpec { force_hz: None, ..Default::default() }).unwrap();
    // estimate --bag works without GRF topics ...
    let est = estimator(&dir);
    let out = resbench(&["estimate", "--estimator", est.to_str().unwrap(), "--bag", joints.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let rows = text(&out.stdout).lines().count() - 1;
    assert!((56..=59).contains(&rows), "{rows} rows from 60 samples (the partial first and last windows left out)");
    // ... import needs them and says which
    let out = resbench(&["import", joints.to_str().unwrap(), "--out", dir.join("x.csv").to_str().unwrap()]);
    assert!(!out.status.success() && text(&out.stderr).contains("topic /foot_force/FR is not in the bag"), "{}", text(&out.stderr));

    // The joints bag plus an array topic, written by hand: data[3 - leg], in kgf.
    let arr = dir.join("array.mcap");
    {
        let mut w = mcap::Writer::new(std::io::BufWriter::new(std::fs::File::create(&arr).unwrap())).unwrap();
        let js_schema = w.add_schema("sensor_msgs/msg/JointState", "ros2msg", schema_text("sensor_msgs/msg/JointState").unwrap().as_bytes()).unwrap();
        let a_schema = w.add_schema("std_msgs/msg/Float64MultiArray", "ros2msg", schema_text("std_msgs/msg/Float64MultiArray").unwrap().as_bytes()).unwrap();
        let jc = w.add_channel(js_schema, "/joint_states", "cdr", &Default::default()).unwrap();
        let ac = w.add_channel(a_schema, "/feet", "cdr", &Default::default()).unwrap();
        let src = std::fs::read(&joints).unwrap();
        let mut msgs: Vec<(u64, u16, Vec<u8>)> = mcap::MessageStream::new(&src).unwrap().map(|m| {
            let m = m.unwrap();
            (m.log_time, jc, m.data.into_owned())
        }).collect();
        for k in 0..ds.len() * 10 {
            let t = 1_700_000_000_000_000_000u64 + k as u64 * 5_000_000;
            let r = (k / 10).min(ds.len() - 1);
            let data = (0..4).map(|i| ds.grf[[r, 3 - i]] / 9.80665).collect();
            msgs.push((t, ac, encode(&Float64MultiArray { data, ..Default::default() })));
        }
        msgs.sort_by_key(|m| m.0);
        for (i, (t, c, d)) in msgs.iter().enumerate() {
            w.write_to_known_channel(&MessageHeader { channel_id: *c, sequence: i as u32, log_time: *t, publish_time: *t }, d).unwrap();
        }
        w.finish().unwrap();
    }
    let m = dir.join("m.toml");
    std::fs::write(&m, "[grf]\nkind = \"array\"\ntopic = \"/feet\"\nunit = \"kgf\"\n[grf.index]\nFR = 3\nHR = 2\nFL = 1\nHL = 0\n").unwrap();
    let out_csv = dir.join("a.csv");
    // header stamps are asked for, but the array has none: the error says what to do
    let out = resbench(&["import", arr.to_str().unwrap(), "--out", out_csv.to_str().unwrap(), "--map", m.to_str().unwrap()]);
    assert!(!out.status.success() && text(&out.stderr).contains("has no header stamp; import with --stamps log"), "{}", text(&out.stderr));
    std::fs::write(&m, std::fs::read_to_string(&m).unwrap().replace("unit = \"kgf\"", "unit = \"kgf\"\nstamps = \"log\"")).unwrap();
    let out = resbench(&["import", arr.to_str().unwrap(), "--out", out_csv.to_str().unwrap(), "--map", m.to_str().unwrap(), "--resample", "last"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let got = csv::read_dataset(&out_csv, 10).unwrap();
    let side = got.sidecar.as_ref().unwrap();
    assert_eq!(side["topics"]["/feet"]["stamps"], "log");
    assert_eq!(side["topics"]["/joint_states"]["stamps"], "header");
    // the last array message of window k (log time ≤ T) is that of sample k: the GRF comes back
    let k0 = ((side["time_origin_ns"].as_i64().unwrap() - 1_700_000_000_000_000_000) / 50_000_000) as usize;
    for r in 0..got.len() {
        for l in 0..4 {
            assert!((got.grf[[r, l]] - ds.grf[[k0 + r, l]]).abs() < 1e-9 * (1.0 + ds.grf[[k0 + r, l]]), "row {r} leg {l}");
        }
    }
}
