//! Eigenvalues of a general real matrix, for the ESN's spectral radius ρ(W) = max |λ|
//! (`docs/models.md` §3): a thin wrapper of `nalgebra::Schur` (Householder reduction to
//! Hessenberg form, then Francis double-shift QR steps; generic code with no run-time CPU
//! dispatch, and no matrix–matrix product, so no `matrixmultiply` kernel), the eigenvalues read
//! off the real Schur form's 1 × 1 and 2 × 2 diagonal blocks.

use nalgebra::DMatrix;

use super::Square;
use crate::error::{Error, Result};

/// QR iterations allowed per row before giving up.
const ITERATIONS_PER_ROW: usize = 1000;

/// Every eigenvalue (re, im) of a square matrix, complex pairs adjacent.
pub fn eigenvalues(a: &Square) -> Result<Vec<(f64, f64)>> {
    if a.as_slice().iter().any(|v| !v.is_finite()) {
        return Err(Error::numerical("eigenvalues", "the matrix contains NaN or infinity"));
    }
    let n = a.n();
    if n == 0 {
        return Ok(vec![]);
    }
    let m = DMatrix::from_row_slice(n, n, a.as_slice());
    let schur = nalgebra::Schur::try_new(m, f64::EPSILON, ITERATIONS_PER_ROW * n)
        .ok_or_else(|| Error::numerical("eigenvalues (Schur)", format!("no convergence in {} iterations", ITERATIONS_PER_ROW * n)))?;
    Ok(schur.complex_eigenvalues().iter().map(|z| (z.re, z.im)).collect())
}

/// ρ(A) = max |λ| over the eigenvalues of A.
pub fn spectral_radius(a: &Square) -> Result<f64> {
    Ok(eigenvalues(a)?.iter().fold(0.0f64, |m, &(re, im)| m.max(re.hypot(im))))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sq(n: usize, mut f: impl FnMut(usize, usize) -> f64) -> Square {
        Square::from_row_major(n, (0..n * n).map(|k| f(k / n, k % n)).collect())
    }

    fn sorted(mut e: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
        e.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        e
    }

    #[test]
    fn known_spectra() {
        // Rotation by 90° scaled by 2: ±2i.
        let e = sorted(eigenvalues(&sq(2, |i, j| [[0., -2.], [2., 0.]][i][j])).unwrap());
        assert!(e[0].0.abs() < 1e-15 && (e[0].1 + 2.0).abs() < 1e-15 && (e[1].1 - 2.0).abs() < 1e-15, "{e:?}");
        // Triangular: the diagonal.
        let t = [[0.5, 9.0, 1.0], [0.0, -0.7, 3.0], [0.0, 0.0, 0.2]];
        let e = sorted(eigenvalues(&sq(3, |i, j| t[i][j])).unwrap());
        for (got, want) in e.iter().zip([-0.7, 0.2, 0.5]) {
            assert!((got.0 - want).abs() < 1e-14 && got.1 == 0.0, "{e:?}");
        }
        // Companion matrix of (λ−1)(λ−2)(λ−3)(λ²+1) = λ⁵ − 6λ⁴ + 12λ³ − 12λ² + 11λ − 6.
        let c = [6.0, -12.0, 12.0, -11.0, 6.0];
        let comp = sq(5, |i, j| if i == 0 { c[j] } else if j + 1 == i { 1.0 } else { 0.0 });
        let e = sorted(eigenvalues(&comp).unwrap());
        let want = [(0.0, -1.0), (0.0, 1.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0)];
        for (g, w) in e.iter().zip(want) {
            assert!((g.0 - w.0).abs() < 1e-9 && (g.1 - w.1).abs() < 1e-9, "{e:?}");
        }
        assert_eq!(spectral_radius(&Square::zeros(4)).unwrap(), 0.0);
        assert!(spectral_radius(&sq(2, |_, _| f64::NAN)).is_err());
    }

    #[test]
    fn trace_and_determinant_of_random_matrices() {
        // Σλ = tr A and Πλ = det A (det by Gaussian elimination with partial pivoting).
        let mut rnd = xorshift(1);
        for n in [1, 2, 3, 7, 20, 60] {
            let a = sq(n, |_, _| rnd());
            let e = eigenvalues(&a).unwrap();
            assert_eq!(e.len(), n);
            let tr: f64 = (0..n).map(|i| a.get(i, i)).sum();
            let (sr, si) = e.iter().fold((0.0, 0.0), |s, z| (s.0 + z.0, s.1 + z.1));
            assert!((sr - tr).abs() < 1e-10 * n as f64 && si.abs() < 1e-10, "n {n}: Σλ = {sr}+{si}i, tr = {tr}");
            let (pr, pi) = e.iter().fold((1.0, 0.0), |p: (f64, f64), z| (p.0 * z.0 - p.1 * z.1, p.0 * z.1 + p.1 * z.0));
            let det = determinant(&a);
            assert!((pr - det).abs() < 1e-8 * det.abs().max(1.0) && pi.abs() < 1e-8 * det.abs().max(1.0), "n {n}: Πλ = {pr}+{pi}i, det = {det}");
        }
    }

    #[test]
    fn spectral_radius_agrees_with_gelfand_on_a_sparse_random_matrix() {
        // ρ = lim ‖A^k‖^(1/k), here k = 2^12 by repeated squaring with renormalisation:
        // m ← m² / ‖m²‖, log c ← 2 log c + ln ‖m²‖, so log ‖A^k‖ = log c.
        let mut rnd = xorshift(7);
        let n = 40;
        let a = sq(n, |_, _| {
            let (keep, v) = (rnd(), rnd());
            if keep.abs() < 0.2 { v } else { 0.0 }
        });
        let rho = spectral_radius(&a).unwrap();
        let mut m = a.clone();
        let mut log = 0.0;
        for _ in 0..12 {
            let mut p = Square::zeros(n);
            for i in 0..n {
                for k in 0..n {
                    for j in 0..n {
                        *p.at(i, j) += m.get(i, k) * m.get(k, j);
                    }
                }
            }
            let f = p.as_slice().iter().map(|v| v * v).sum::<f64>().sqrt();
            log = 2.0 * log + f.ln();
            m = Square::from_row_major(n, p.as_slice().iter().map(|v| v / f).collect());
        }
        let gelfand = (log / 4096.0).exp();
        assert!(rho > 0.1 && (gelfand / rho - 1.0).abs() < 5e-3, "Gelfand {gelfand}, QR {rho}");
    }

    fn xorshift(seed: u64) -> impl FnMut() -> f64 {
        let mut state = 0x2545_f491_4f6c_dd1du64 ^ seed;
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    fn determinant(a: &Square) -> f64 {
        let n = a.n();
        let mut m = a.clone();
        let mut det = 1.0;
        for c in 0..n {
            let p = (c..n).max_by(|&i, &j| m.get(i, c).abs().total_cmp(&m.get(j, c).abs())).unwrap();
            if m.get(p, c) == 0.0 {
                return 0.0;
            }
            if p != c {
                for j in 0..n {
                    let (x, y) = (m.get(c, j), m.get(p, j));
                    *m.at(c, j) = y;
                    *m.at(p, j) = x;
                }
                det = -det;
            }
            det *= m.get(c, c);
            for i in c + 1..n {
                let f = m.get(i, c) / m.get(c, c);
                for j in c..n {
                    let v = m.get(c, j);
                    *m.at(i, j) -= f * v;
                }
            }
        }
        det
    }
}
