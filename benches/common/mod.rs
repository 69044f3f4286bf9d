//! Settings shared by every criterion bench (one place): few samples and short windows, since the
//! machines are shared and the runs are long; no HTML plots. Each bench file includes this with
//! `mod common;` and uses `config = common::criterion()`. For a fast look:
//! `OPENBLAS_NUM_THREADS=1 cargo bench -- --quick --noplot`.

#![allow(dead_code)]

use std::time::Duration;

use criterion::Criterion;

/// The shared criterion configuration.
pub fn criterion() -> Criterion {
    resbench::linalg::single_threaded();
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .without_plots()
}
