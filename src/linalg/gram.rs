//! The products of the ridge readout (`docs/protocol.md` §6): the Gram matrix of the states with
//! a bias column, X̃ᵀX̃ and X̃ᵀY with X̃ = [X | 1], and the prediction X W + b.
//!
//! Every entry is a sum over samples k = 0, 1, …, n−1 in that order, starting from 0, so tiling
//! (for cache) and vectorisation (across entries) change the speed, never the bits.

use super::Square;

/// Tile edge of the Gram accumulation (entries of one tile stay in L1/L2 while all samples
/// stream past).
const TILE: usize = 64;

/// X̃ᵀX̃ ((p+1) × (p+1)) and X̃ᵀY ((p+1) × q, row-major) for X (n × p, row-major) and
/// Y (n × q, row-major), X̃ = [X | 1].
pub fn gram_with_bias(x: &[f64], n: usize, p: usize, y: &[f64], q: usize) -> (Square, Vec<f64>) {
    assert_eq!(x.len(), n * p, "gram: X has {} entries, expected {n} × {p}", x.len());
    assert_eq!(y.len(), n * q, "gram: Y has {} entries, expected {n} × {q}", y.len());
    let m = p + 1;
    let mut xa = vec![1.0; n * m];
    for k in 0..n {
        xa[k * m..k * m + p].copy_from_slice(&x[k * p..(k + 1) * p]);
    }
    let mut a = Square::zeros(m);
    for i0 in (0..m).step_by(TILE) {
        let i1 = (i0 + TILE).min(m);
        for j0 in (i0..m).step_by(TILE) {
            let j1 = (j0 + TILE).min(m);
            for k in 0..n {
                let row = &xa[k * m..(k + 1) * m];
                for i in i0..i1 {
                    let js = j0.max(i);
                    if js >= j1 {
                        continue;
                    }
                    let xi = row[i];
                    let dst = &mut a.a[i * m + js..i * m + j1];
                    for (d, xj) in dst.iter_mut().zip(&row[js..j1]) {
                        *d += xi * xj;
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
            let xi = xa[k * m + i];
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
    fn tiles_do_not_change_the_bits() {
        // 150 columns span three tiles; each entry must equal the plain ascending sum.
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
