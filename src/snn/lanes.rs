//! A vectorised neuron pass ([`super::model::Model::update`]): one lane function (one neuron's
//! step on its state variables and inputs) run over a population in blocks of [`BLOCK`]
//! neurons, so that the compiler turns each block into packed code of the width of the
//! [`crate::simd::Simd`] level it is compiled for (one AVX-512 register of f64 per variable, two
//! AVX2, four SSE2). `iaf_psc_exp` and `iaf_psc_alpha` use it; `izhikevich` keeps a zipped loop
//! (see `izhikevich::step_all`).
//!
//! Each block's variables are copied into local arrays, stepped lane by lane and copied back.
//! A local array overlaps nothing, so the block needs no run-time overlap checks: looping over
//! the population's arrays directly, LLVM checks every pair of arrays for overlap in every step
//! (it cannot see that the arrays of a struct are distinct), which cost ≈ 35 % of the engine's
//! loop for Maass's column at 136 neurons (docs/performance.md "Engine changes, A/B"). Every
//! lane performs the lane function's IEEE operations in its order (Rust neither contracts to FMA
//! nor reassociates), so every width gives the bits of the one-neuron step; the `scalar` level
//! calls the lane function neuron by neuron behind a call the optimiser keeps (no packed
//! arithmetic). The neurons after the last whole block (populations are padded to whole blocks
//! by the engine; tests use any length) form a last, partial block.

/// Neurons per block: 8 f64 = one AVX-512 register (two AVX2, four SSE2).
pub const BLOCK: usize = 8;

/// One block's variables: `S` arrays of [`BLOCK`] lanes.
pub type Block<const S: usize> = [[f64; BLOCK]; S];

/// Step every neuron: `state` its `S` state variables (read and written), `inputs` its `I`
/// inputs and per-neuron constants (read), all with `fired.len()` neurons. `lane(s, x, l)` steps
/// lane `l` of a block (`s[j][l]`, `x[j][l]`) and returns 1 on a spike, which goes to `fired`.
/// Returns whether any neuron fired.
#[inline(always)]
pub fn pass<const SCALAR: bool, const S: usize, const I: usize, F>(mut state: [&mut [f64]; S], inputs: [&[f64]; I], fired: &mut [u8], lane: F) -> bool
where
    F: Fn(&mut Block<S>, &Block<I>, usize) -> u8,
{
    let n = fired.len();
    assert!(state.iter().all(|x| x.len() == n) && inputs.iter().all(|x| x.len() == n), "every array of the pass has one entry per neuron");
    let whole = n - n % BLOCK;
    let mut any = 0u8;
    for b in (0..whole).step_by(BLOCK) {
        any |= block::<SCALAR, S, I, F>(&mut state, &inputs, fired, &lane, b, BLOCK);
    }
    if whole < n {
        any |= block::<SCALAR, S, I, F>(&mut state, &inputs, fired, &lane, whole, n - whole);
    }
    any != 0
}

/// Neurons `b .. b + len` (`len ≤ BLOCK`; inlined with `len = BLOCK`, a constant, the copies
/// are a few vector moves and the lanes one packed block).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // the lane index is the lane function's argument
fn block<const SCALAR: bool, const S: usize, const I: usize, F>(state: &mut [&mut [f64]; S], inputs: &[&[f64]; I], fired: &mut [u8], lane: &F, b: usize, len: usize) -> u8
where
    F: Fn(&mut Block<S>, &Block<I>, usize) -> u8,
{
    let mut st = [[0.0; BLOCK]; S];
    for (dst, src) in st.iter_mut().zip(state.iter()) {
        dst[..len].copy_from_slice(&src[b..b + len]);
    }
    let mut inp = [[0.0; BLOCK]; I];
    for (dst, src) in inp.iter_mut().zip(inputs.iter()) {
        dst[..len].copy_from_slice(&src[b..b + len]);
    }
    let mut fb = [0u8; BLOCK];
    for l in 0..len {
        fb[l] = if SCALAR { outlined(lane, &mut st, &inp, l) } else { lane(&mut st, &inp, l) };
    }
    for (dst, src) in state.iter_mut().zip(st.iter()) {
        dst[b..b + len].copy_from_slice(&src[..len]);
    }
    fired[b..b + len].copy_from_slice(&fb[..len]);
    (u64::from_ne_bytes(fb) != 0) as u8
}

/// `lane` behind a call the optimiser keeps (the `scalar` level).
#[inline(never)]
fn outlined<const S: usize, const I: usize, F: Fn(&mut Block<S>, &Block<I>, usize) -> u8>(lane: &F, s: &mut Block<S>, x: &Block<I>, l: usize) -> u8 {
    lane(s, x, l)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every neuron, in whole blocks and in the tail, gets its own variables back stepped once,
    /// in both modes: a lane that adds its inputs and fires on a threshold.
    #[test]
    fn every_neuron_is_stepped_once_with_its_own_inputs() {
        for n in [0, 3, 8, 19] {
            for scalar in [false, true] {
                let mut a: Vec<f64> = (0..n).map(|k| k as f64).collect();
                let mut b: Vec<f64> = (0..n).map(|k| -(k as f64)).collect();
                let x: Vec<f64> = (0..n).map(|k| 100.0 * k as f64).collect();
                let mut fired = vec![9u8; n];
                let lane = |s: &mut Block<2>, i: &Block<1>, l: usize| {
                    s[0][l] += i[0][l];
                    s[1][l] -= 1.0;
                    (s[0][l] >= 500.0) as u8
                };
                let any = if scalar { pass::<true, 2, 1, _>([&mut a, &mut b], [&x], &mut fired, lane) } else { pass::<false, 2, 1, _>([&mut a, &mut b], [&x], &mut fired, lane) };
                for k in 0..n {
                    assert_eq!(a[k], 101.0 * k as f64, "n {n}, neuron {k}");
                    assert_eq!(b[k], -(k as f64) - 1.0);
                    assert_eq!(fired[k], (101 * k >= 500) as u8);
                }
                assert_eq!(any, (0..n).any(|k| 101 * k >= 500), "n {n}: whether any fired");
            }
        }
    }
}
