//! Fuzz the experiment-config parser: any text must give Ok or a clean error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = resbench::experiment::Config::parse(text, std::path::Path::new("fuzz.toml"));
    }
});
