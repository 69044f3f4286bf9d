//! Ridge regression readout, eq. (6) of the paper with a bias column (docs/protocol.md §6):
//!
//! ```text
//! X̃ = [X | 1]                       (n × (p+1)), the bias is regularised too (IGITUGraz)
//! W = (X̃ᵀX̃ + k·I)⁻¹ X̃ᵀY               ((p+1) × outputs)
//! ŷ = X̃ W
//! ```
//!
//! Solved by Cholesky of X̃ᵀX̃ + k·I (the order-fixed Gram of `crate::linalg::gram`, then
//! nalgebra's Cholesky: the same bits on every machine). Documented fallback: when k = 0 (plain
//! least squares, as IGITUGraz's `lstsq`), or when the Cholesky factorisation fails
//! (rank-deficient states with a vanishing k, e.g. silent neurons giving zero columns), the
//! minimum-norm minimiser of ‖X̃W − Y‖² + k‖W‖² is computed as the least-squares solution of the
//! augmented system
//!
//! ```text
//! [ X̃  ]       [ Y ]
//! [ √k·I ] W ≈ [ 0 ]          (the √k·I rows only for k > 0)
//! ```
//!
//! by an SVD of the augmented matrix itself (`crate::linalg::least_squares`), singular values at
//! or below max(rows, p+1)·ε·σ_max counting as zero. Working on X̃ keeps its condition number
//! (the Gram matrix squares it: at cond(X̃) = 1e12 the normal equations have lost every digit,
//! the SVD keeps about four). Weights are checked finite; a non-finite result is an error, never
//! NaN weights.

use ndarray::{Array2, ArrayView2};

use crate::error::{Error, Result};
use crate::linalg::{gram_with_bias, least_squares, mul_add_bias, Cholesky, Square};

/// Ridge hyperparameters (ReservoirPy's `Ridge(ridge=…)`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ridge {
    /// Regularisation k ≥ 0 (default 1e-3). 0 means ordinary least squares (SVD).
    pub ridge: f64,
}

impl Default for Ridge {
    fn default() -> Self {
        Ridge { ridge: 1e-3 }
    }
}

/// How the weights were obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Solver {
    /// Normal equations, Cholesky.
    Cholesky,
    /// Minimum-norm least squares by SVD of the augmented matrix (k = 0 or Cholesky failed).
    Svd,
    /// Recursive least squares over the rows in order (`readout::rls`).
    Rls,
}

/// A fitted ridge readout.
#[derive(Debug, Clone)]
pub struct FittedRidge {
    /// (p + 1) × outputs; the last row is the bias.
    pub weights: Array2<f64>,
    /// Which solver produced them.
    pub solver: Solver,
}

/// Row-major entries of a 2-D view.
fn row_major(x: ArrayView2<f64>) -> Vec<f64> {
    x.iter().copied().collect()
}

impl Ridge {
    /// Validate the hyperparameters.
    pub fn validate(&self) -> Result<()> {
        crate::validate::non_negative("ridge", self.ridge)
    }

    /// Fit on states (n × p) and targets (n × outputs).
    pub fn fit(&self, x: ArrayView2<f64>, y: ArrayView2<f64>) -> Result<FittedRidge> {
        self.validate()?;
        if x.nrows() != y.nrows() || x.nrows() == 0 {
            return Err(Error::param(
                "readout rows",
                format!("{} states, {} targets", x.nrows(), y.nrows()),
                "the same, non-zero number of state and target rows",
            ));
        }
        if x.iter().chain(y.iter()).any(|v| !v.is_finite()) {
            return Err(Error::numerical("ridge fit", "states or targets contain NaN or infinity"));
        }
        let (n, p, q) = (x.nrows(), x.ncols(), y.ncols());
        let (xs, ys) = (row_major(x), row_major(y));
        let (mut a, b) = gram_with_bias(&xs, n, p, &ys, q);
        a.add_diagonal(self.ridge);
        let chol = if self.ridge > 0.0 { cholesky(&a, &b, q) } else { None };
        let (w, solver) = match chol {
            Some(w) => (w, Solver::Cholesky),
            None => (min_norm(&xs, n, p, &ys, q, self.ridge)?, Solver::Svd),
        };
        if w.iter().any(|v| !v.is_finite()) {
            return Err(Error::numerical("ridge fit", "the solution is not finite"));
        }
        let weights = Array2::from_shape_vec((p + 1, q), w).expect("(p+1) × q weights");
        Ok(FittedRidge { weights, solver })
    }
}

/// Solve A W = B (B row-major m × q) by Cholesky; `None` if A is not numerically positive
/// definite or the solution is not finite.
fn cholesky(a: &Square, b: &[f64], q: usize) -> Option<Vec<f64>> {
    let c = Cholesky::factor(a)?;
    let mut w = b.to_vec();
    c.solve_in_place(&mut w, q);
    w.iter().all(|v| v.is_finite()).then_some(w)
}

/// The minimum-norm minimiser of ‖X̃W − Y‖² + k‖W‖² (X n × p, Y n × q, row-major), by least
/// squares on the augmented matrix [X̃; √k·I] (module documentation).
fn min_norm(x: &[f64], n: usize, p: usize, y: &[f64], q: usize, k: f64) -> Result<Vec<f64>> {
    let m = p + 1;
    let extra = if k > 0.0 { m } else { 0 };
    let mut a = Vec::with_capacity((n + extra) * m);
    for row in x.chunks_exact(p.max(1)).take(n) {
        a.extend_from_slice(&row[..p]);
        a.push(1.0);
    }
    if p == 0 {
        a = vec![1.0; n];
    }
    let mut b = y.to_vec();
    for i in 0..extra {
        a.extend((0..m).map(|j| if i == j { k.sqrt() } else { 0.0 }));
        b.extend(std::iter::repeat_n(0.0, q));
    }
    least_squares(&a, n + extra, m, &b, q)
        .ok_or_else(|| Error::numerical("ridge fit (least squares by SVD)", "the SVD iteration did not converge"))
}

impl FittedRidge {
    /// Predict targets from states (n × p).
    pub fn predict(&self, x: ArrayView2<f64>) -> Array2<f64> {
        let (n, p, q) = (x.nrows(), self.weights.nrows() - 1, self.weights.ncols());
        let w = row_major(self.weights.view());
        let mut out = vec![0.0; n * q];
        mul_add_bias(&row_major(x), n, p, &w, q, &mut out);
        Array2::from_shape_vec((n, q), out).expect("n × outputs predictions")
    }

    /// Number of trainable weights (including the bias row).
    pub fn trainable_params(&self) -> usize {
        self.weights.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::{array, s, Array2};

    fn design(n: usize) -> Array2<f64> {
        Array2::from_shape_fn((n, 3), |(i, j)| ((i * (j + 2)) as f64 * 0.37).sin() + j as f64 * 0.1)
    }

    #[test]
    fn recovers_a_known_linear_map_as_ridge_vanishes() {
        let x = design(200);
        let w = array![[1.5, -2.0], [0.25, 3.0], [-0.75, 0.5]];
        let bias = array![0.3, -1.0];
        let y = x.dot(&w) + &bias;
        for k in [0.0, 1e-12] {
            let f = Ridge { ridge: k }.fit(x.view(), y.view()).unwrap();
            for i in 0..3 {
                for j in 0..2 {
                    assert!((f.weights[[i, j]] - w[[i, j]]).abs() < 1e-9, "k={k} {:?}", f.weights);
                }
            }
            assert!((f.weights[[3, 0]] - 0.3).abs() < 1e-9);
            let pred = f.predict(x.view());
            assert!((&pred - &y).iter().all(|e| e.abs() < 1e-9));
        }
    }

    #[test]
    fn zero_columns_give_finite_weights() {
        let mut x = design(50);
        x.column_mut(1).fill(0.0);
        let y = x.slice(s![.., 0..1]).to_owned();
        for k in [0.0, 1e-300, 5.0] {
            let f = Ridge { ridge: k }.fit(x.view(), y.view()).unwrap();
            assert!(f.weights.iter().all(|v| v.is_finite()), "k={k}");
        }
        let silent = Array2::<f64>::zeros((40, 4));
        let f = Ridge { ridge: 0.0 }.fit(silent.view(), y.slice(s![..40, ..])).unwrap();
        assert!(f.weights.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn large_ridge_shrinks_towards_zero_and_negative_is_rejected() {
        let x = design(100);
        let y = x.slice(s![.., 0..1]).to_owned();
        let f = Ridge { ridge: 1e12 }.fit(x.view(), y.view()).unwrap();
        assert!(f.weights.iter().all(|v| v.abs() < 1e-6));
        assert!(Ridge { ridge: -1.0 }.fit(x.view(), y.view()).unwrap_err().to_string().contains("ridge"));
    }
}

#[cfg(test)]
mod solver_agreement {
    use super::*;
    use ndarray::Array2;

    #[test]
    fn cholesky_and_svd_paths_give_the_same_ridge_solution() {
        let x = Array2::from_shape_fn((300, 5), |(i, j)| ((i * (j + 3)) as f64 * 0.11).cos() * (j + 1) as f64);
        let y = Array2::from_shape_fn((300, 2), |(i, j)| ((i + 7 * j) as f64 * 0.05).sin() * 10.0 + 3.0);
        let (xs, ys) = (row_major(x.view()), row_major(y.view()));
        let (mut a, b) = gram_with_bias(&xs, 300, 5, &ys, 2);
        a.add_diagonal(0.7);
        let c = cholesky(&a, &b, 2).unwrap();
        let e = min_norm(&xs, 300, 5, &ys, 2, 0.7).unwrap();
        assert!(c.iter().zip(&e).all(|(u, v)| (u - v).abs() < 1e-8), "{c:?}\n{e:?}");
        // Both satisfy the normal equations (X̃ᵀX̃ + kI) W = X̃ᵀY.
        for w in [&c, &e] {
            for o in 0..2 {
                for i in 0..6 {
                    let r: f64 = (0..6).map(|k| a.get(i, k) * w[k * 2 + o]).sum::<f64>() - b[i * 2 + o];
                    assert!(r.abs() < 1e-8 * b[i * 2 + o].abs().max(1.0), "residual {r}");
                }
            }
        }
    }

    /// A deterministic orthonormal basis: Gram–Schmidt (twice) on pseudo-random columns, the
    /// first column fixed to `first` if given.
    fn orthonormal(n: usize, m: usize, first: Option<&[f64]>, seed: u64) -> Vec<Vec<f64>> {
        let mut state = 0x9e37_79b9_7f4a_7c15u64 ^ seed;
        let mut rnd = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut q: Vec<Vec<f64>> = vec![];
        for j in 0..m {
            let mut v: Vec<f64> = match (j, first) {
                (0, Some(f)) => f.to_vec(),
                _ => (0..n).map(|_| rnd()).collect(),
            };
            for _ in 0..2 {
                for u in &q {
                    let d: f64 = u.iter().zip(&v).map(|(a, b)| a * b).sum();
                    v.iter_mut().zip(u).for_each(|(x, u)| *x -= d * u);
                }
            }
            let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            q.push(v.into_iter().map(|x| x / norm).collect());
        }
        q
    }

    #[test]
    fn an_ill_conditioned_least_squares_fit_keeps_its_digits() {
        // X̃ = [X | 1] with singular values known by construction: the bias column is
        // √n·u₀ (u₀ = ones/√n), and X = Σ_i σ_i u_{i+1} v_iᵀ with u orthonormal (u₀ among them)
        // and v an orthonormal basis of R^p, so X̃'s singular values are √n and the σ_i,
        // log-spaced from √n down to √n·1e-12: cond(X̃) = 1e12.
        let (n, p) = (400, 7);
        let m = p + 1;
        let ones = vec![1.0 / (n as f64).sqrt(); n];
        let u = orthonormal(n, m, Some(&ones), 1);
        let sigma: Vec<f64> = (0..p).map(|i| (n as f64).sqrt() * 10f64.powf(-12.0 * i as f64 / (p - 1) as f64)).collect();
        let v = orthonormal(p, p, None, 2);
        let mut x = Array2::<f64>::zeros((n, p));
        for r in 0..n {
            for c in 0..p {
                x[[r, c]] = (0..p).map(|i| u[i + 1][r] * sigma[i] * v[i][c]).sum();
            }
        }
        let w_true = Array2::from_shape_fn((m, 2), |(i, j)| 1.0 + 0.25 * i as f64 - 0.5 * j as f64);
        let mut xt = Array2::<f64>::ones((n, m));
        xt.slice_mut(ndarray::s![.., ..p]).assign(&x);
        let y = xt.dot(&w_true);
        let f = Ridge { ridge: 0.0 }.fit(x.view(), y.view()).unwrap();
        assert_eq!(f.solver, Solver::Svd);
        let err = (&f.weights - &w_true).iter().fold(0.0f64, |a, e| a.max(e.abs()));
        assert!(err < 1e-3, "SVD least squares: max weight error {err}");
        // The fitted values are right to the last digits of Y.
        let res = (&f.predict(x.view()) - &y).iter().fold(0.0f64, |a, e| a.max(e.abs()));
        assert!(res < 1e-9, "residual {res}");
        // The normal equations (what the fallback solved before: a pseudo-inverse of X̃ᵀX̃,
        // condition 1e24, eigenvalues below (p+1)·ε·λ_max dropped) lose the small directions.
        let (a, b) = gram_with_bias(&row_major(x.view()), n, p, &row_major(y.view()), 2);
        let e = nalgebra::SymmetricEigen::new(nalgebra::DMatrix::from_row_slice(m, m, a.as_slice()));
        let cut = m as f64 * f64::EPSILON * e.eigenvalues.iter().fold(0.0f64, |a, l| a.max(l.abs()));
        let bm = nalgebra::DMatrix::from_row_slice(m, 2, &b);
        let mut w_normal = nalgebra::DMatrix::<f64>::zeros(m, 2);
        for (i, &l) in e.eigenvalues.iter().enumerate() {
            if l > cut {
                let vi = e.eigenvectors.column(i);
                for o in 0..2 {
                    let c = vi.dot(&bm.column(o)) / l;
                    for r in 0..m {
                        w_normal[(r, o)] += c * vi[r];
                    }
                }
            }
        }
        let err_normal = (0..m).flat_map(|i| (0..2).map(move |o| (i, o))).fold(0.0f64, |a, (i, o)| a.max((w_normal[(i, o)] - w_true[[i, o]]).abs()));
        assert!(err_normal > 1e3 * err.max(1e-12), "normal equations {err_normal}, SVD {err}");
    }
}
