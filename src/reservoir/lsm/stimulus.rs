//! The LSM's stimulus protocol: input row k is pattern k; step current generator c switches to
//! X[k, c] at o_k = t0 + k·interval and, with `gap = zero`, back to 0 at o_k + length (with
//! `gap = hold` it holds X[k, c] until the next pattern). The NEST replay (`crate::nest`) drives
//! its generators with the same function, so both run the same stimulus.

use crate::error::{Error, Result};
use crate::snn::step_current::StepCurrent;
use crate::snn::time::ms_to_steps;

/// The generators of the stimulus protocol (docs/models.md §2.2): pattern k switches generator c to X[k][c] at
/// t0 + k·interval and (gap "zero") to 0 at t0 + k·interval + length.
pub fn protocol_generators(x: ndarray::ArrayView2<f64>, n_gen: usize, t0: f64, interval: f64, length: f64, hold: bool) -> Result<Vec<StepCurrent>> {
    let on = ms_to_steps(t0);
    let iv = ms_to_steps(interval);
    let len = ms_to_steps(length);
    if on < 1 || iv < 1 || len < 1 || len > iv || x.ncols() < n_gen {
        return Err(Error::param("protocol", format!("t0 {t0}, interval {interval}, length {length}"), "t0 ≥ 0.1 ms, 0 < length ≤ interval"));
    }
    let zero_gap = !hold && len < iv;
    (0..n_gen)
        .map(|c| {
            let mut s = Vec::with_capacity(2 * x.len());
            let mut v = Vec::with_capacity(2 * x.len());
            for (k, row) in x.rows().into_iter().enumerate() {
                let o = (on + iv * k as i64) as u64;
                s.push(o);
                v.push(row[c]);
                if zero_gap {
                    s.push(o + len as u64);
                    v.push(0.0);
                }
            }
            StepCurrent::from_stamps(s, v)
        })
        .collect()
}
