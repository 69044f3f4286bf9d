//! Dense linear algebra for everything that feeds a result: the ridge readout's normal
//! equations and the ESN's spectral radius (`docs/protocol.md` §6, `docs/models.md` §3), and the
//! diagnostics' SVDs.
//!
//! Cholesky ([`Cholesky`]) and the eigenvalues ([`eigenvalues`], through the real Schur form)
//! are `nalgebra`'s, behind thin wrappers that take and give row-major slices. nalgebra's
//! decompositions are generic Rust with no run-time CPU dispatch, so the same inputs give the
//! same bits on every x86-64 (or other IEEE-754) machine; what it does dispatch at run time is
//! its matrix–matrix product (`matrixmultiply` picks AVX/FMA kernels per CPU), which these
//! wrappers never call. A system BLAS/LAPACK picks kernels per CPU too (OpenBLAS has separate
//! Haswell and SkylakeX kernels, with different blocking and FMA use), which moved every
//! committed metric in its last digits from one machine to the next.
//!
//! Written here, and why:
//! - the Gram matrix X̃ᵀX̃ of the ridge readout and its prediction ([`gram`]): a plain loop whose
//!   every entry is a sum over the samples in ascending order, blocked for speed, because the
//!   products behind nalgebra's and ndarray's `dot` (`matrixmultiply`) are exactly the
//!   CPU-dependent kernels above. Rust never contracts `a * b + c` into a fused multiply-add on
//!   its own, and LLVM vectorises only across independent elements there (never a reduction),
//!   so vectorisation leaves the bits alone;
//! - the SVD ([`ThinSvd`], [`least_squares`]: one-sided Jacobi), because nalgebra's SVD returns
//!   wrong singular values when the singular vectors are requested (see [`svd`]).
//!
//! [`Square`] is the small owned row-major matrix the ridge readout and the ESN hand over.

pub mod cholesky;
pub mod eigen;
pub mod gram;
pub mod svd;

pub use cholesky::Cholesky;
pub use eigen::{eigenvalues, spectral_radius};
pub use gram::{gram_with_bias, mul_add_bias};
pub use svd::{least_squares, ThinSvd};

/// An owned, row-major, square matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Square {
    n: usize,
    a: Vec<f64>,
}

impl Square {
    /// The n × n zero matrix.
    pub fn zeros(n: usize) -> Square {
        Square { n, a: vec![0.0; n * n] }
    }

    /// From row-major entries (`a.len()` must be n²).
    pub fn from_row_major(n: usize, a: Vec<f64>) -> Square {
        assert_eq!(a.len(), n * n, "Square::from_row_major: {} entries for a {n} × {n} matrix", a.len());
        Square { n, a }
    }

    /// Order n.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Entry (i, j).
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.n + j]
    }

    /// Mutable entry (i, j).
    #[inline]
    pub fn at(&mut self, i: usize, j: usize) -> &mut f64 {
        &mut self.a[i * self.n + j]
    }

    /// Row i.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.a[i * self.n..(i + 1) * self.n]
    }

    /// Row-major entries.
    pub fn as_slice(&self) -> &[f64] {
        &self.a
    }

    /// Add `d` to every diagonal entry.
    pub fn add_diagonal(&mut self, d: f64) {
        for i in 0..self.n {
            *self.at(i, i) += d;
        }
    }
}
