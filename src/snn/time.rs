//! The time grid (docs/nest-semantics.md §1.1): 1000 tics per ms, 100 tics per step, so h = 0.1 ms.
//! Step m advances from m·h to (m+1)·h; whatever is emitted in step m carries the stamp m+1.

/// Tics per step (NEST default).
pub const TICS_PER_STEP: i64 = 100;
/// Milliseconds per tic.
pub const MS_PER_TIC: f64 = 0.001;
/// The resolution h in ms, computed as NEST does: `0.001 * 100`, which is the double 0.1.
pub const H: f64 = 0.1;

/// Time in ms of a stamp (or step boundary), exactly as NEST computes it: `0.001 * (100·stamp)`.
#[inline]
pub fn stamp_ms(stamp: u64) -> f64 {
    MS_PER_TIC * ((TICS_PER_STEP * stamp as i64) as f64)
}

/// A delay in ms as an integer number of steps: `floor(d/h + 0.5)` (round to nearest, ties up).
#[inline]
pub fn delay_steps(delay_ms: f64) -> i64 {
    (delay_ms / H + 0.5).floor() as i64
}

/// The first step whose stamp is at or after `t_ms` for a grid time `t_ms` (= round(t/h)).
#[inline]
pub fn ms_to_steps(t_ms: f64) -> i64 {
    (t_ms / H).round() as i64
}

/// The first step of the last `min_delay` slice of a run of `n_steps` steps: spikes emitted in
/// this step or later are recorded but never delivered (docs/nest-semantics.md §1.1, "Slices and
/// `min_delay`"). NEST delivers a slice's spikes at its end, and the run ends before the last
/// slice's would be, so their synapse code (tsodyks updates) never runs. Every engine, input-share
/// count and replay takes the rule from here. A `min_delay` below one step counts as one.
#[inline]
pub fn last_slice_start(n_steps: u64, min_delay: u64) -> u64 {
    let md = min_delay.max(1);
    ((n_steps.max(1) - 1) / md) * md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_constants_and_rounding() {
        assert_eq!(0.001f64 * 100.0, H);
        assert_eq!(delay_steps(1.0), 10);
        assert_eq!(delay_steps(15.100000000000001), 151);
        assert_eq!(delay_steps(0.25), 3); // 2.5 rounds up
        assert_eq!(delay_steps(0.24), 2);
        assert_eq!(stamp_ms(151), 15.1); // 0.001·15100
        assert_eq!(151.0 * H, 15.100000000000001); // how GetConnections prints d·h
        assert_eq!(stamp_ms(10), 1.0);
    }

    #[test]
    fn the_last_slice_starts_at_the_last_multiple_of_min_delay_before_the_end() {
        // 120,010 steps in slices of 10: the last slice is steps 120,000..120,010.
        assert_eq!(last_slice_start(120_010, 10), 120_000);
        assert_eq!(last_slice_start(120_011, 10), 120_010);
        assert_eq!(last_slice_start(20, 10), 10);
        assert_eq!(last_slice_start(5, 10), 0);
        assert_eq!(last_slice_start(0, 10), 0);
        assert_eq!(last_slice_start(7, 0), 6);
        assert_eq!(last_slice_start(7, 1), 6);
    }
}
