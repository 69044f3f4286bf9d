//! Thin singular value decomposition A = U Σ Vᵀ of a tall m × n matrix by one-sided Jacobi
//! (Hestenes 1958; Demmel & Veselić, SIAM J. Matrix Anal. Appl. 13(4), 1992): rotate pairs of
//! columns (i < j, row order) until every pair is orthogonal to working precision,
//! |a_iᵀa_j| ≤ ε ‖a_i‖ ‖a_j‖; then σ_i = ‖a_i‖ and u_i = a_i / σ_i. It works on A itself, so the
//! condition number is not squared (as it would be through AᵀA), and its order of operations is
//! fixed, so every machine gets the same bits. Used by the reservoir diagnostics (memory
//! capacity, kernel quality), where U and the singular values are what is needed (V is not kept).

/// Sweeps before giving up (one-sided Jacobi converges quadratically; ≈ 6–12 are typical).
pub const MAX_SWEEPS: usize = 60;

/// Singular values (descending) and left singular vectors of a matrix.
#[derive(Debug, Clone)]
pub struct ThinSvd {
    rows: usize,
    /// Singular values, descending.
    pub s: Vec<f64>,
    /// Column-major: column i (rows entries) is u_i; zero for σ_i = 0.
    u: Vec<f64>,
}

impl ThinSvd {
    /// Decompose the m × n row-major matrix `a`. `None` if it holds NaN/∞ or the sweeps did not
    /// converge.
    pub fn new(a: &[f64], rows: usize, cols: usize) -> Option<ThinSvd> {
        assert_eq!(a.len(), rows * cols, "ThinSvd: {} entries for a {rows} × {cols} matrix", a.len());
        if a.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let mut c: Vec<Vec<f64>> = (0..cols).map(|j| (0..rows).map(|i| a[i * cols + j]).collect()).collect();
        let mut converged = cols < 2;
        for _ in 0..MAX_SWEEPS {
            if converged {
                break;
            }
            converged = true;
            for i in 0..cols {
                for j in i + 1..cols {
                    let (lo, hi) = c.split_at_mut(j);
                    let (ai, aj) = (&mut lo[i], &mut hi[0]);
                    let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                    for (x, y) in ai.iter().zip(aj.iter()) {
                        alpha += x * x;
                        beta += y * y;
                        gamma += x * y;
                    }
                    if gamma == 0.0 || gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt() {
                        continue;
                    }
                    converged = false;
                    let zeta = (beta - alpha) / (2.0 * gamma);
                    let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                    let cs = 1.0 / (1.0 + t * t).sqrt();
                    let sn = cs * t;
                    for (x, y) in ai.iter_mut().zip(aj.iter_mut()) {
                        let (xv, yv) = (*x, *y);
                        *x = cs * xv - sn * yv;
                        *y = sn * xv + cs * yv;
                    }
                }
            }
        }
        if !converged {
            return None;
        }
        let norms: Vec<f64> = c.iter().map(|v| v.iter().map(|x| x * x).sum::<f64>().sqrt()).collect();
        let mut order: Vec<usize> = (0..cols).collect();
        order.sort_by(|&p, &q| norms[q].total_cmp(&norms[p]).then(p.cmp(&q)));
        let mut u = vec![0.0; rows * cols];
        let mut s = Vec::with_capacity(cols);
        for (k, &j) in order.iter().enumerate() {
            let sigma = norms[j];
            s.push(sigma);
            if sigma > 0.0 {
                for (d, x) in u[k * rows..(k + 1) * rows].iter_mut().zip(&c[j]) {
                    *d = x / sigma;
                }
            }
        }
        Some(ThinSvd { rows, s, u })
    }

    /// Left singular vector u_k (of the k-th largest singular value).
    pub fn u(&self, k: usize) -> &[f64] {
        &self.u[k * self.rows..(k + 1) * self.rows]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn singular_values_of_known_matrices() {
        // diag(3, 1) padded with a zero row: σ = 3, 1; u₁ = e₁.
        let d = ThinSvd::new(&[0., 1., 3., 0., 0., 0.], 3, 2).unwrap();
        assert_eq!(d.s, vec![3.0, 1.0]);
        assert_eq!(d.u(0), &[0.0, 1.0, 0.0]);
        // [[1, 1], [1, 1]] / rank one: σ = 2, 0.
        let r = ThinSvd::new(&[1., 1., 1., 1.], 2, 2).unwrap();
        assert!((r.s[0] - 2.0).abs() < 1e-15 && r.s[1].abs() < 1e-15, "{:?}", r.s);
        assert!(ThinSvd::new(&[f64::NAN], 1, 1).is_none());
    }

    #[test]
    fn reconstructs_a_random_tall_matrix() {
        // Σ σ_i² = ‖A‖_F², the u_i are orthonormal, and UᵀA has orthogonal rows of norm σ_i.
        let (m, n) = (50, 8);
        let a: Vec<f64> = (0..m * n).map(|k| (((k * 7919) % 211) as f64 - 105.0) / 50.0).collect();
        let svd = ThinSvd::new(&a, m, n).unwrap();
        let fro: f64 = a.iter().map(|x| x * x).sum();
        let sum: f64 = svd.s.iter().map(|s| s * s).sum();
        assert!((fro - sum).abs() < 1e-10 * fro);
        assert!(svd.s.windows(2).all(|w| w[0] >= w[1]));
        for p in 0..n {
            for q in 0..n {
                let d: f64 = svd.u(p).iter().zip(svd.u(q)).map(|(x, y)| x * y).sum();
                assert!((d - if p == q { 1.0 } else { 0.0 }).abs() < 1e-12, "u{p}·u{q} = {d}");
            }
            // ‖u_pᵀ A‖ = σ_p.
            let row: Vec<f64> = (0..n).map(|j| (0..m).map(|i| svd.u(p)[i] * a[i * n + j]).sum()).collect();
            let norm = row.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((norm - svd.s[p]).abs() < 1e-10 * svd.s[0], "σ{p}");
        }
    }
}
