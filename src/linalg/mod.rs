//! Dense linear algebra for everything that feeds a result: the ridge readout's normal
//! equations and the ESN's spectral radius (`docs/protocol.md` §6, `docs/models.md` §3).
//!
//! Written out in plain scalar `f64` loops with a fixed order of operations, so the same inputs
//! give the same bits on every x86-64 (or other IEEE-754) machine, whatever its SIMD width or
//! BLAS build. A system BLAS/LAPACK picks kernels per CPU (OpenBLAS has separate Haswell and
//! SkylakeX kernels, with different blocking and FMA use), which moved every committed metric
//! in its last digits from one machine to the next. Rust never contracts `a * b + c` into a
//! fused multiply-add on its own, and LLVM vectorises only across independent elements here
//! (never a reduction), so vectorisation leaves the bits alone.
//!
//! Row-major `&[f64]` slices with an explicit leading dimension keep the routines independent of
//! any array crate; [`Square`] is the small owned matrix they share.

pub mod cholesky;
pub mod eigvals;
pub mod gram;
pub mod svd;
pub mod sym_eigen;

pub use cholesky::Cholesky;
pub use eigvals::{eigenvalues, spectral_radius};
pub use gram::{gram_with_bias, mul_add_bias};
pub use svd::ThinSvd;
pub use sym_eigen::SymEigen;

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
