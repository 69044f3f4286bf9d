//! Thin singular value decomposition A = U Σ Vᵀ of a tall m × n matrix by one-sided Jacobi
//! (Hestenes 1958; Demmel & Veselić, SIAM J. Matrix Anal. Appl. 13(4), 1992): rotate pairs of
//! columns (i < j, row order) until every pair is orthogonal to working precision,
//! |a_iᵀa_j| ≤ ε ‖a_i‖ ‖a_j‖; then σ_i = ‖a_i‖ and u_i = a_i / σ_i, and V is the product of the
//! rotations. It works on A itself, so the condition number is not squared (as it would be
//! through AᵀA), and its order of operations is fixed, so every machine gets the same bits.
//! Used by the reservoir diagnostics (memory capacity, kernel quality: U and the singular
//! values) and by the ridge readout's least-squares fallback ([`least_squares`]).
//!
//! Why this one is written here and not taken from nalgebra, whose Cholesky and Schur form the
//! rest of `linalg` wraps: nalgebra's SVD (0.35) returns wrong singular values when the
//! singular vectors are requested, for rank-deficient and some full-rank matrices alike
//! (nalgebra issue #1172, open; #983, #1211): twelve copies of one column, the identity
//! model's states in the memory diagnostics, came out with σ₁ = 28.45 for the exact 22.92
//! (`a_rank_one_matrix_has_its_column_space_in_u0` below), and the memory capacity of the
//! identity baseline from 1.00 to 0.27.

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

/// One-sided Jacobi on the columns of the m × n row-major `a`: the rotated columns (mutually
/// orthogonal) and, if `with_v`, the n × n product of the rotations (column-major: `v[j]` is
/// column j). `None` if `a` holds NaN/∞ or the sweeps did not converge.
fn jacobi(a: &[f64], rows: usize, cols: usize, with_v: bool) -> Option<(Vec<Vec<f64>>, Vec<Vec<f64>>)> {
    assert_eq!(a.len(), rows * cols, "SVD: {} entries for a {rows} × {cols} matrix", a.len());
    if a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut c: Vec<Vec<f64>> = (0..cols).map(|j| (0..rows).map(|i| a[i * cols + j]).collect()).collect();
    let mut v: Vec<Vec<f64>> = if with_v { (0..cols).map(|j| (0..cols).map(|i| if i == j { 1.0 } else { 0.0 }).collect()).collect() } else { vec![] };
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
                rotate(ai, aj, cs, sn);
                if with_v {
                    let (lo, hi) = v.split_at_mut(j);
                    rotate(&mut lo[i], &mut hi[0], cs, sn);
                }
            }
        }
    }
    converged.then_some((c, v))
}

/// (x, y) ← (c·x − s·y, s·x + c·y), elementwise.
fn rotate(x: &mut [f64], y: &mut [f64], cs: f64, sn: f64) {
    for (x, y) in x.iter_mut().zip(y.iter_mut()) {
        let (xv, yv) = (*x, *y);
        *x = cs * xv - sn * yv;
        *y = sn * xv + cs * yv;
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

impl ThinSvd {
    /// Decompose the m × n row-major matrix `a`. `None` if it holds NaN/∞ or the sweeps did not
    /// converge.
    pub fn new(a: &[f64], rows: usize, cols: usize) -> Option<ThinSvd> {
        let (c, _) = jacobi(a, rows, cols, false)?;
        let norms: Vec<f64> = c.iter().map(|v| norm(v)).collect();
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

/// The minimum-norm least-squares solution X ((cols × q), row-major) of A X ≈ B, A (rows × cols)
/// and B (rows × q) row-major: X = V Σ⁺ Uᵀ B = Σ_j v_j (a_jᵀ B) / σ_j² over the rotated columns
/// a_j = σ_j u_j, singular values at or below max(rows, cols) · ε · σ_max counting as zero
/// (NumPy's `lstsq` cut-off). `None` if A or B holds NaN/∞ or the sweeps did not converge.
pub fn least_squares(a: &[f64], rows: usize, cols: usize, b: &[f64], q: usize) -> Option<Vec<f64>> {
    assert_eq!(b.len(), rows * q, "least squares: B has {} entries, expected {rows} × {q}", b.len());
    if b.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let (c, v) = jacobi(a, rows, cols, true)?;
    let sigma: Vec<f64> = c.iter().map(|x| norm(x)).collect();
    let cut = rows.max(cols) as f64 * f64::EPSILON * sigma.iter().fold(0.0f64, |m, s| m.max(*s));
    let mut x = vec![0.0; cols * q];
    for j in 0..cols {
        if !(sigma[j] > cut) {
            continue;
        }
        for o in 0..q {
            let mut d = 0.0;
            for (i, cij) in c[j].iter().enumerate() {
                d += cij * b[i * q + o];
            }
            let f = d / (sigma[j] * sigma[j]);
            for (r, vr) in v[j].iter().enumerate() {
                x[r * q + o] += f * vr;
            }
        }
    }
    Some(x)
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
    #[test]
    fn a_rank_one_matrix_has_its_column_space_in_u0() {
        // Twelve copies of one centred column (the identity model's states in the memory
        // diagnostics): σ₀ = √12·‖c‖, the rest 0, and u₀ = ±c/‖c‖.
        let (m, n) = (200, 12);
        let c: Vec<f64> = (0..m).map(|i| ((i * 37 % 101) as f64 / 50.0 - 1.0) * 0.8).collect();
        let mean = c.iter().sum::<f64>() / m as f64;
        let c: Vec<f64> = c.iter().map(|v| v - mean).collect();
        let a: Vec<f64> = (0..m * n).map(|k| c[k / n]).collect();
        let nc = norm(&c);
        let svd = ThinSvd::new(&a, m, n).unwrap();
        assert!((svd.s[0] - (n as f64).sqrt() * nc).abs() < 1e-12 * svd.s[0], "{:?}", svd.s);
        assert!(svd.s[1..].iter().all(|s| *s < 1e-12 * svd.s[0]), "{:?}", svd.s);
        let d: f64 = svd.u(0).iter().zip(&c).map(|(u, c)| u * c).sum::<f64>() / nc;
        assert!((d.abs() - 1.0).abs() < 1e-12, "u₀·c/‖c‖ = {d}");
    }

    #[test]
    fn least_squares_gives_the_minimum_norm_solution() {
        // A = [[1, 1], [1, 1]] (rank 1), b = [2, 2]: solutions x1 + x2 = 2, minimum norm [1, 1].
        let x = least_squares(&[1., 1., 1., 1.], 2, 2, &[2., 2.], 1).unwrap();
        assert!((x[0] - 1.0).abs() < 1e-14 && (x[1] - 1.0).abs() < 1e-14, "{x:?}");
        // An overdetermined consistent system, two right-hand sides: the exact solutions.
        let a = [1., 0., 0., 1., 1., 1.];
        let x = least_squares(&a, 3, 2, &[2., 0., -1., 1., 1., 1.], 2).unwrap();
        for (got, want) in x.iter().zip([2., 0., -1., 1.]) {
            assert!((got - want).abs() < 1e-14, "{x:?}");
        }
        assert!(least_squares(&[f64::INFINITY], 1, 1, &[1.], 1).is_none());
    }
}
