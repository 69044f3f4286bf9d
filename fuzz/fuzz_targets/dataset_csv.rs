//! Fuzz the dataset loader: any bytes as a CSV file must give Ok or a clean error, never a panic;
//! an Ok dataset satisfies every documented invariant.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("resbench-fuzz-{}.csv", std::process::id()));
    std::fs::write(&path, data).unwrap();
    if let Ok(ds) = resbench::data::csv::read_dataset(&path, 1) {
        assert!(ds.len() >= 1);
        assert!(ds.t_s.windows(2).into_iter().all(|w| w[1] > w[0]));
        assert!(ds.torques.iter().chain(ds.grf.iter()).all(|v| v.is_finite()));
        assert!(ds.grf.iter().all(|v| *v >= 0.0));
    }
});
