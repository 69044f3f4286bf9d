//! The step's spike scan: which neurons' flags are set after a neuron pass. A step with a spike
//! has one or a few flags set among all the neurons', so the flags are read eight at a time as
//! one word and only a non-zero word is looked into (its set bytes found with trailing_zeros);
//! a byte-by-byte scan was a quarter of a Poisson-input Maass run. Used by the engine (`snn::engine`)
//! for every neuron model.

/// Append to `out`, ascending, the indices below `n` whose flag in `flags` is non-zero (indices
/// ≥ `n` are padding and are skipped).
#[inline]
pub fn push_fired(flags: &[u8], n: usize, out: &mut Vec<u32>) {
    let flags = &flags[..n.min(flags.len())];
    let (words, rest) = flags.as_chunks::<8>();
    for (b, word) in words.iter().enumerate() {
        let mut w = u64::from_le_bytes(*word);
        while w != 0 {
            let byte = w.trailing_zeros() / 8;
            out.push(8 * b as u32 + byte);
            w &= !(0xffu64 << (8 * byte));
        }
    }
    let base = 8 * words.len();
    for (k, &f) in rest.iter().enumerate() {
        if f != 0 {
            out.push((base + k) as u32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_the_set_flags_below_n_in_order() {
        for len in [0usize, 1, 7, 8, 9, 135, 200] {
            let flags: Vec<u8> = (0..len).map(|k| [0u8, 1, 0, 0, 255, 0, 0, 0, 0, 2, 0][k % 11]).collect();
            for n in [len, len.saturating_sub(3), len + 5] {
                let mut got = vec![];
                push_fired(&flags, n, &mut got);
                let want: Vec<u32> = (0..len.min(n)).filter(|&k| flags[k] != 0).map(|k| k as u32).collect();
                assert_eq!(got, want, "len {len}, n {n}");
            }
        }
    }
}
