//! Linear memory capacity (Jaeger 2001, "Short term memory in echo state networks", GMD
//! Report 152).
//!
//! Drive the reservoir with i.i.d. u(t) ~ U[−1, 1]; for each lag k = 0 … K fit the best linear
//! reconstruction of u(t − k) from the state x(t) (with a bias) by least squares over the T
//! samples after the washout, and take the squared correlation of reconstruction and target:
//!
//! ```text
//! MC_k = corr²(ŷ_k(t), u(t − k)) = R²_k           (least squares with an intercept)
//! MC   = Σ_{k=0}^{K} MC_k                         (K = 50 by default)
//! ```
//!
//! **Finite-sample correction.** In-sample R² of a least-squares fit with p free regressors is
//! biased upwards: for a target unrelated to the states E[R²] = p/(T − 1), which summed over 51
//! lags would credit a 100-unit reservoir with ≈ 1.3 of spurious capacity at T = 4000. Each
//! MC_k is therefore the *adjusted* R² (Ezekiel 1930; Wherry 1931),
//!
//! ```text
//! MC_k = 1 − (1 − R²_k) · (T − 1) / (T − r − 1)
//! ```
//!
//! with r the numerical rank of the centred state matrix (rank-deficient states — identical
//! columns, silent neurons — do not count as regressors). It is unbiased for a target the states
//! do not carry (its expectation is 0, so single lags can be slightly negative; they are not
//! clipped, which would bias the sum) and equals 1 for an exact reconstruction.
//!
//! The fit uses the thin SVD of the centred states X = U Σ Vᵀ: with U_r the first r columns,
//! R²_k = ‖U_rᵀ y_k‖² / ‖y_k‖² for the centred target y_k, so one decomposition serves all lags
//! and the states' condition number is not squared (as in the normal equations).

use ndarray::{Array1, Array2, ArrayView2, Axis};

use crate::error::{Error, Result};

/// Largest lag K by default.
pub const MAX_LAG: usize = 50;

/// Memory capacity of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct MemoryCapacity {
    /// MC_k for k = 0 ..= K.
    pub per_lag: Vec<f64>,
    /// Σ_k MC_k.
    pub total: f64,
    /// Numerical rank r of the centred states.
    pub rank: usize,
    /// Samples T used (after the washout).
    pub samples: usize,
}

/// Numerical rank of singular values `s` (descending) of a `rows × cols` matrix: those above
/// σ_max · max(rows, cols) · ε (LAPACK's and NumPy's `matrix_rank` default).
pub fn numerical_rank(s: &[f64], rows: usize, cols: usize) -> usize {
    let top = s.first().copied().unwrap_or(0.0);
    if top <= 0.0 || !top.is_finite() {
        return 0;
    }
    let tol = top * rows.max(cols) as f64 * f64::EPSILON;
    s.iter().filter(|&&v| v > tol).count()
}

/// Memory capacity from the `states` (n × p) of a run on the scalar input `u` (n samples):
/// rows `washout..n` are used, and `washout` must be ≥ `max_lag` so that every u(t − k) exists.
pub fn memory_capacity(states: ArrayView2<f64>, u: &[f64], washout: usize, max_lag: usize) -> Result<MemoryCapacity> {
    let n = states.nrows();
    if u.len() != n {
        return Err(Error::param("memory capacity input", u.len(), &format!("{n} samples, one per state row")));
    }
    if washout < max_lag {
        return Err(Error::param("memory capacity washout", washout, &format!("≥ the largest lag {max_lag}")));
    }
    if states.iter().any(|v| !v.is_finite()) {
        return Err(Error::numerical("memory capacity", "the states contain NaN or infinity"));
    }
    let t = n.saturating_sub(washout);
    let p = states.ncols();
    let x = states.slice(ndarray::s![washout.., ..]);
    let mean = x.mean_axis(Axis(0)).unwrap_or_else(|| Array1::zeros(p));
    let xc: Array2<f64> = &x - &mean.insert_axis(Axis(0));
    let svd = if p == 0 || t == 0 {
        None
    } else {
        let a: Vec<f64> = xc.iter().copied().collect();
        Some(
            crate::linalg::ThinSvd::new(&a, t, p)
                .ok_or_else(|| Error::numerical("memory capacity SVD", "the SVD iteration did not converge"))?,
        )
    };
    let r = numerical_rank(svd.as_ref().map(|d| d.s.as_slice()).unwrap_or(&[]), t, p);
    if t < r + 3 {
        return Err(Error::param("memory capacity samples", t, &format!("more than the state rank {r} + 2")));
    }
    let ur = Array2::from_shape_fn((t, r), |(i, j)| svd.as_ref().map_or(0.0, |d| d.u(j)[i]));
    let mut per_lag = Vec::with_capacity(max_lag + 1);
    for k in 0..=max_lag {
        let y: Array1<f64> = (washout..n).map(|i| u[i - k]).collect();
        let yc = &y - y.mean().unwrap_or(0.0);
        let yy = yc.dot(&yc);
        if yy <= 0.0 {
            return Err(Error::param("memory capacity input", "constant", "a varying input u(t)"));
        }
        let proj = ur.t().dot(&yc);
        let r2 = proj.dot(&proj) / yy;
        per_lag.push(1.0 - (1.0 - r2) * (t as f64 - 1.0) / (t as f64 - r as f64 - 1.0));
    }
    Ok(MemoryCapacity { total: per_lag.iter().sum(), per_lag, rank: r, samples: t })
}
