//! CPU time of the process (all threads), for the timings the peer comparison prints
//! (`resbench export-lsm`, `resbench export-lif`, `resbench time`): `clock_gettime` with
//! `CLOCK_PROCESS_CPUTIME_ID` through `libc` (nanosecond resolution; `/proc/*/schedstat` is only
//! updated at ticks and context switches, too coarse for millisecond runs).
//!
//! Where that clock is not read (targets other than Linux, Android, the Apple systems, the BSDs
//! and Solaris/illumos) or the call fails, [`cpu_seconds`] and
//! [`measure`] are an error saying so: a wall-clock time is never reported under a CPU-time
//! name (the peer tables' column is "CPU s").

use crate::error::{Error, Result};

/// Seconds of CPU time used by this process so far (monotonic).
#[cfg(any(target_os = "linux", target_os = "android", target_vendor = "apple", target_os = "freebsd", target_os = "dragonfly", target_os = "openbsd", target_os = "netbsd", target_os = "solaris", target_os = "illumos"))]
pub fn cpu_seconds() -> Result<f64> {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `clock_gettime` writes one `timespec` through the pointer, which points to a live,
    // properly aligned `libc::timespec` owned by this frame; it keeps no reference to it.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return Err(Error::numerical("CPU time", format!("clock_gettime(CLOCK_PROCESS_CPUTIME_ID) failed: {}", std::io::Error::last_os_error())));
    }
    Ok(ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9)
}

/// Seconds of CPU time used by this process so far: not measured on this platform (an error).
#[cfg(not(any(target_os = "linux", target_os = "android", target_vendor = "apple", target_os = "freebsd", target_os = "dragonfly", target_os = "openbsd", target_os = "netbsd", target_os = "solaris", target_os = "illumos")))]
pub fn cpu_seconds() -> Result<f64> {
    Err(Error::numerical("CPU time", "this platform has no process CPU clock here (clock_gettime(CLOCK_PROCESS_CPUTIME_ID) is read on Linux, Android, the Apple systems, the BSDs and Solaris/illumos); the CPU-second timings cannot be measured"))
}

/// CPU seconds the whole process (every thread) uses while `f` runs, with its result: work that
/// other threads do meanwhile is counted too, so measure with nothing else running. An error
/// (before `f` runs) where the process CPU clock is not available.
pub fn measure<T>(f: impl FnOnce() -> T) -> Result<(T, f64)> {
    let t0 = cpu_seconds()?;
    let out = f();
    Ok((out, cpu_seconds()? - t0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[cfg(target_os = "linux")]
    fn monotonic_and_counts_work() {
        let a = cpu_seconds().unwrap();
        let (x, dt) = measure(|| (0..2_000_000u64).fold(0u64, |s, v| std::hint::black_box(s.wrapping_add(v * v)))).unwrap();
        assert!(x > 0);
        assert!(dt > 0.0 && cpu_seconds().unwrap() >= a);
    }

    #[test]
    #[cfg(not(any(target_os = "linux", target_os = "android", target_vendor = "apple", target_os = "freebsd", target_os = "dragonfly", target_os = "openbsd", target_os = "netbsd", target_os = "solaris", target_os = "illumos")))]
    fn no_silent_wall_clock() {
        assert!(measure(|| ()).unwrap_err().to_string().contains("CPU"));
    }
}
