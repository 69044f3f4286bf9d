//! Eigen-decomposition A = V Λ Vᵀ of a symmetric matrix by the cyclic Jacobi method (Golub &
//! Van Loan, Algorithm 8.5.3): sweep over the off-diagonal pairs (p, q), p < q, in row order,
//! each rotation zeroing a_pq with t = sign(θ) / (|θ| + √(θ² + 1)), θ = (a_qq − a_pp) / (2 a_pq),
//! c = 1 / √(t² + 1), s = t c; stop when the off-diagonal Frobenius norm is below
//! ε · ‖A‖_F. Slow (≈ 10 n³ flops) but simple, accurate and order-fixed; the ridge readout uses it
//! only for its minimum-norm fallback (`docs/protocol.md` §6).

use super::Square;

/// Sweeps before giving up (Jacobi converges quadratically; ≈ 6–10 sweeps are typical).
pub const MAX_SWEEPS: usize = 60;

/// Eigenvalues and orthonormal eigenvectors of a symmetric matrix.
#[derive(Debug, Clone)]
pub struct SymEigen {
    /// Eigenvalues, in the order of the columns of `vectors`.
    pub values: Vec<f64>,
    /// Column i is the eigenvector of `values[i]`.
    pub vectors: Square,
}

impl SymEigen {
    /// Decompose A (symmetric). `None` if it contains NaN/∞ or the sweeps did not converge.
    pub fn new(a: &Square) -> Option<SymEigen> {
        let n = a.n();
        if a.as_slice().iter().any(|v| !v.is_finite()) {
            return None;
        }
        let mut a = a.clone();
        let mut v = Square::zeros(n);
        v.add_diagonal(1.0);
        let norm = a.as_slice().iter().map(|x| x * x).sum::<f64>().sqrt();
        for _ in 0..MAX_SWEEPS {
            let mut off = 0.0;
            for p in 0..n {
                for q in p + 1..n {
                    off += 2.0 * a.get(p, q) * a.get(p, q);
                }
            }
            if off.sqrt() <= f64::EPSILON * norm || off == 0.0 {
                let values = (0..n).map(|i| a.get(i, i)).collect();
                return Some(SymEigen { values, vectors: v });
            }
            for p in 0..n {
                for q in p + 1..n {
                    let apq = a.get(p, q);
                    if apq == 0.0 {
                        continue;
                    }
                    let theta = (a.get(q, q) - a.get(p, p)) / (2.0 * apq);
                    let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                    let c = 1.0 / (t * t + 1.0).sqrt();
                    let s = t * c;
                    rotate(&mut a, &mut v, p, q, c, s);
                }
            }
        }
        None
    }

    /// x = A⁺ b (the minimum-norm least-squares solution of A x = b): eigenvalues at or below
    /// `tol` · max|λ| count as zero.
    pub fn pseudo_solve(&self, b: &[f64], tol: f64) -> Vec<f64> {
        let n = self.values.len();
        assert_eq!(b.len(), n, "pseudo_solve: right-hand side of length {}, expected {n}", b.len());
        let cut = tol * self.values.iter().fold(0.0f64, |m, l| m.max(l.abs()));
        let mut x = vec![0.0; n];
        for (i, &l) in self.values.iter().enumerate() {
            if !(l > cut) {
                continue;
            }
            let mut c = 0.0;
            for (k, bk) in b.iter().enumerate() {
                c += self.vectors.get(k, i) * bk;
            }
            let c = c / l;
            for (k, xk) in x.iter_mut().enumerate() {
                *xk += c * self.vectors.get(k, i);
            }
        }
        x
    }
}

/// A ← Jᵀ A J, V ← V J for the rotation J in the (p, q) plane; a_pq, a_qp set to exactly 0.
fn rotate(a: &mut Square, v: &mut Square, p: usize, q: usize, c: f64, s: f64) {
    let n = a.n();
    for k in 0..n {
        let (akp, akq) = (a.get(k, p), a.get(k, q));
        *a.at(k, p) = c * akp - s * akq;
        *a.at(k, q) = s * akp + c * akq;
    }
    for k in 0..n {
        let (apk, aqk) = (a.get(p, k), a.get(q, k));
        *a.at(p, k) = c * apk - s * aqk;
        *a.at(q, k) = s * apk + c * aqk;
    }
    *a.at(p, q) = 0.0;
    *a.at(q, p) = 0.0;
    for k in 0..n {
        let (vkp, vkq) = (v.get(k, p), v.get(k, q));
        *v.at(k, p) = c * vkp - s * vkq;
        *v.at(k, q) = s * vkp + c * vkq;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_known_spectrum_and_orthonormal_vectors() {
        // [[2, 1], [1, 2]] has eigenvalues 1 and 3.
        let e = SymEigen::new(&Square::from_row_major(2, vec![2., 1., 1., 2.])).unwrap();
        let mut l = e.values.clone();
        l.sort_by(f64::total_cmp);
        assert!((l[0] - 1.0).abs() < 1e-15 && (l[1] - 3.0).abs() < 1e-15, "{l:?}");
        // A random symmetric 30 × 30: A V = V Λ and Vᵀ V = I.
        let n = 30;
        let mut a = Square::zeros(n);
        for i in 0..n {
            for j in 0..=i {
                let x = (((i * 31 + j * 17) % 23) as f64 - 11.0) / 7.0;
                *a.at(i, j) = x;
                *a.at(j, i) = x;
            }
        }
        let e = SymEigen::new(&a).unwrap();
        for i in 0..n {
            for j in 0..n {
                let av: f64 = (0..n).map(|k| a.get(i, k) * e.vectors.get(k, j)).sum();
                assert!((av - e.values[j] * e.vectors.get(i, j)).abs() < 1e-12);
                let vv: f64 = (0..n).map(|k| e.vectors.get(k, i) * e.vectors.get(k, j)).sum();
                assert!((vv - if i == j { 1.0 } else { 0.0 }).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn pseudo_solve_gives_the_minimum_norm_solution_of_a_singular_system() {
        // A = [[1, 1], [1, 1]] (rank 1), b = [2, 2]: solutions x1 + x2 = 2, minimum norm [1, 1].
        let e = SymEigen::new(&Square::from_row_major(2, vec![1., 1., 1., 1.])).unwrap();
        let x = e.pseudo_solve(&[2., 2.], 1e-12);
        assert!((x[0] - 1.0).abs() < 1e-14 && (x[1] - 1.0).abs() < 1e-14, "{x:?}");
        assert!(SymEigen::new(&Square::from_row_major(1, vec![f64::INFINITY])).is_none());
    }
}
