//! CPU time of the process (all threads), for the timings the peer comparison prints
//! (`resbench export-lsm`, `resbench time`): on 64-bit Linux `clock_gettime(CLOCK_PROCESS_CPUTIME_ID)`
//! (nanosecond resolution; `/proc/*/schedstat` is only updated at ticks and context switches,
//! too coarse for millisecond runs), else the wall clock since the first call.

use std::sync::OnceLock;
use std::time::Instant;

#[cfg(all(target_os = "linux", target_pointer_width = "64"))]
mod sys {
    #[repr(C)]
    pub struct Timespec {
        pub tv_sec: i64,
        pub tv_nsec: i64,
    }
    pub const CLOCK_PROCESS_CPUTIME_ID: i32 = 2;
    extern "C" {
        pub fn clock_gettime(clk: i32, ts: *mut Timespec) -> i32;
    }
}

/// Seconds of CPU time used by this process so far (monotonic).
pub fn cpu_seconds() -> f64 {
    #[cfg(all(target_os = "linux", target_pointer_width = "64"))]
    {
        let mut ts = sys::Timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: clock_gettime (libc, linked by std) writes one timespec through a valid pointer.
        if unsafe { sys::clock_gettime(sys::CLOCK_PROCESS_CPUTIME_ID, &mut ts) } == 0 {
            return ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9;
        }
    }
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64()
}

/// CPU seconds the whole process (every thread) uses while `f` runs, with its result: work that
/// other threads do meanwhile is counted too, so measure with nothing else running.
pub fn measure<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let t0 = cpu_seconds();
    let out = f();
    (out, cpu_seconds() - t0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn monotonic_and_counts_work() {
        let a = cpu_seconds();
        let (x, dt) = measure(|| (0..2_000_000u64).fold(0u64, |s, v| std::hint::black_box(s.wrapping_add(v * v))));
        assert!(x > 0);
        assert!(dt > 0.0 && cpu_seconds() >= a);
    }
}
