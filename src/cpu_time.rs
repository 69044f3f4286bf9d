//! CPU time of the calling thread, for the timings the peer comparison prints
//! (`resbench export-lsm`, `resbench time`): on Linux the first field of
//! `/proc/thread-self/schedstat` (nanoseconds on the CPU, scheduler accounting), else the
//! wall clock since the first call (the timed code is single-threaded, so the two agree up to
//! preemption).

use std::sync::OnceLock;
use std::time::Instant;

/// Seconds of CPU time used by this thread so far (monotonic).
pub fn thread_cpu_seconds() -> f64 {
    if let Ok(s) = std::fs::read_to_string("/proc/thread-self/schedstat") {
        if let Some(ns) = s.split_whitespace().next().and_then(|v| v.parse::<u64>().ok()) {
            return ns as f64 * 1e-9;
        }
    }
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64()
}

/// CPU seconds `f` takes on this thread, with its result.
pub fn measure<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let t0 = thread_cpu_seconds();
    let out = f();
    (out, thread_cpu_seconds() - t0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn monotonic_and_counts_work() {
        let a = thread_cpu_seconds();
        let (x, dt) = measure(|| (0..2_000_000u64).fold(0u64, |s, v| s.wrapping_add(v * v)));
        assert!(x > 0);
        assert!(dt >= 0.0 && thread_cpu_seconds() >= a);
    }
}
