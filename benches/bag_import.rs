//! Bag import throughput (docs/deployment.md §1): a 10-minute ROS 2 bag at robot rates —
//! JointState at 500 Hz (±1 ms stamp jitter) and a WrenchStamped per foot at 1 kHz, 2,700,005
//! messages, zstd chunks — written once with the crate's own MCAP writer
//! (`bag::writer::write_robot_bag`, the synthetic dataset interpolated), then read, decoded and
//! resampled onto 50 ms windows by `bag::import`, the whole of `resbench import` but the CSV.
//!
//! Run: `cargo bench --bench bag_import -- --noplot`; `thrpt` is in messages/s.

mod common;

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use resbench::bag::writer::{write_robot_bag, RobotBagSpec};
use resbench::bag::{import, ImportOptions, Resample};
use resbench::data::synthetic::synthetic_dataset;

fn bag_import(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("resbench-bench-bag-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ten_minutes.mcap");
    let ds = synthetic_dataset(12_001, 1); // 600 s at 50 ms
    let messages = write_robot_bag(&path, &ds, &RobotBagSpec::default()).unwrap();
    let mut g = c.benchmark_group("bag_import_10min");
    g.throughput(Throughput::Elements(messages));
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    for method in [Resample::Mean, Resample::Last] {
        let opts = ImportOptions { resample: method, clamp_grf: true, ..Default::default() };
        g.bench_function(method.name(), |b| b.iter(|| black_box(import(&path, &opts, &mut |_| {}).unwrap().len())));
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group! { name = benches; config = common::criterion(); targets = bag_import }
criterion_main!(benches);
