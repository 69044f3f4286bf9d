//! Linear-algebra settings shared by every layer that calls LAPACK/BLAS (the ESN's spectral radius,
//! the ridge readout). OpenBLAS threading: Debian's threaded OpenBLAS, called from inside rayon worker threads,
//! overflows their stacks in `dgetrf_parallel` (crates.md "Pitfalls"). Parallelism comes from
//! rayon over trials, so OpenBLAS is set to one thread, once, before the first solve.

use std::sync::Once;

extern "C" {
    fn openblas_set_num_threads(num_threads: std::os::raw::c_int);
}

static SINGLE_THREAD: Once = Once::new();

/// Make OpenBLAS single-threaded (idempotent, thread-safe).
pub fn single_threaded() {
    SINGLE_THREAD.call_once(|| unsafe { openblas_set_num_threads(1) });
}
