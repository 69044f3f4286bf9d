//! The products of the ridge readout (`docs/protocol.md` §6): the Gram matrix of the states with
//! a bias column, X̃ᵀX̃ and X̃ᵀY with X̃ = [X | 1], and the prediction X W + b.
//!
//! Every entry is a sum over samples k = 0, 1, …, n−1 in that order, starting from 0, so blocking
//! (4 × 4 entries in registers, columns packed in panels) and vectorisation (across entries)
//! change the speed, never the bits.

use super::Square;

/// Edge of the register block of the Gram accumulation: a 4 × 4 block of entries is summed in 16
/// independent accumulators while the samples stream past.
const B: usize = 4;

/// X̃ᵀX̃ ((p+1) × (p+1)) and X̃ᵀY ((p+1) × q, row-major) for X (n × p, row-major) and
/// Y (n × q, row-major), X̃ = [X | 1].
pub fn gram_with_bias(x: &[f64], n: usize, p: usize, y: &[f64], q: usize) -> (Square, Vec<f64>) {
    assert_eq!(x.len(), n * p, "gram: X has {} entries, expected {n} × {p}", x.len());
    assert_eq!(y.len(), n * q, "gram: Y has {} entries, expected {n} × {q}", y.len());
    let m = p + 1;
    // X̃ packed in panels of B columns (n × B each, zero-padded), so a block reads two panels.
    let panels = m.div_ceil(B);
    let mut packed = vec![0.0; panels * n * B];
    for k in 0..n {
        for c in 0..m {
            let v = if c < p { x[k * p + c] } else { 1.0 };
            packed[(c / B) * n * B + k * B + c % B] = v;
        }
    }
    let mut a = Square::zeros(m);
    for pi in 0..panels {
        let xi = &packed[pi * n * B..(pi + 1) * n * B];
        for pj in pi..panels {
            let xj = &packed[pj * n * B..(pj + 1) * n * B];
            let mut acc = [[0.0f64; B]; B];
            for (ri, rj) in xi.chunks_exact(B).zip(xj.chunks_exact(B)) {
                for r in 0..B {
                    for c in 0..B {
                        acc[r][c] += ri[r] * rj[c];
                    }
                }
            }
            for r in 0..B.min(m - pi * B) {
                for c in 0..B.min(m - pj * B) {
                    let (i, j) = (pi * B + r, pj * B + c);
                    if j >= i {
                        a.a[i * m + j] = acc[r][c];
                    }
                }
            }
        }
    }
    for i in 0..m {
        for j in 0..i {
            a.a[i * m + j] = a.a[j * m + i];
        }
    }
    let mut b = vec![0.0; m * q];
    for k in 0..n {
        let yk = &y[k * q..(k + 1) * q];
        for i in 0..m {
            let xi = if i < p { x[k * p + i] } else { 1.0 };
            for (d, yo) in b[i * q..(i + 1) * q].iter_mut().zip(yk) {
                *d += xi * yo;
            }
        }
    }
    (a, b)
}

/// out (n × q) = X (n × p) · W[..p] + W[p] for weights W ((p+1) × q, last row the bias), all
/// row-major: out[k][o] = (Σ_i x[k][i]·w[i][o], i ascending) + w[p][o].
pub fn mul_add_bias(x: &[f64], n: usize, p: usize, w: &[f64], q: usize, out: &mut [f64]) {
    assert_eq!(x.len(), n * p, "predict: X has {} entries, expected {n} × {p}", x.len());
    assert_eq!(w.len(), (p + 1) * q, "predict: W has {} entries, expected {} × {q}", w.len(), p + 1);
    assert_eq!(out.len(), n * q, "predict: output has {} entries, expected {n} × {q}", out.len());
    for k in 0..n {
        let o = &mut out[k * q..(k + 1) * q];
        o.fill(0.0);
        for i in 0..p {
            let xi = x[k * p + i];
            for (d, wi) in o.iter_mut().zip(&w[i * q..(i + 1) * q]) {
                *d += xi * wi;
            }
        }
        for (d, b) in o.iter_mut().zip(&w[p * q..]) {
            *d += b;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gram_matches_a_hand_computed_example_and_is_symmetric() {
        // X = [[1, 2], [3, 4], [5, 6]], X̃ = [X | 1], Y = [[1], [0], [2]].
        let (a, b) = gram_with_bias(&[1., 2., 3., 4., 5., 6.], 3, 2, &[1., 0., 2.], 1);
        let want = [35., 44., 9., 44., 56., 12., 9., 12., 3.];
        assert_eq!(a.as_slice(), &want);
        assert_eq!(b, vec![11., 14., 3.]);
    }

    #[test]
    fn blocking_does_not_change_the_bits() {
        // 151 columns span many blocks and a ragged edge; each entry must equal the plain
        // ascending sum, bit for bit.
        let (n, p) = (37, 150);
        let x: Vec<f64> = (0..n * p).map(|v| ((v * 7919) % 1013) as f64 / 97.0 - 5.0).collect();
        let (a, _) = gram_with_bias(&x, n, p, &vec![0.0; n], 1);
        for (i, j) in [(0, 0), (3, 140), (70, 71), (149, 149), (150, 12), (64, 127)] {
            let mut s = 0.0;
            for k in 0..n {
                let xi = if i == p { 1.0 } else { x[k * p + i] };
                let xj = if j == p { 1.0 } else { x[k * p + j] };
                s += xi * xj;
            }
            assert_eq!(a.get(i, j).to_bits(), s.to_bits(), "({i}, {j})");
        }
    }

    #[test]
    fn prediction_is_x_times_w_plus_bias() {
        let mut out = vec![0.0; 2];
        mul_add_bias(&[1., 2., 3., 4.], 2, 2, &[0.5, -1.0, 10.0], 1, &mut out);
        assert_eq!(out, vec![0.5 - 2.0 + 10.0, 1.5 - 4.0 + 10.0]);
    }
}
