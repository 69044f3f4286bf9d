//! The ESN's weight matrices in the form the step loop uses, dense or sparse, and their
//! allocation-free `y += A·x` kernels.
//!
//! The sparse form is CSR sliced into chunks of [`LANES`] rows, each chunk padded to its longest
//! row ("SELL-8", sliced ELLPACK): entry k of the 8 rows of a chunk is stored side by side, so the
//! kernel runs 8 rows at once with no data-dependent branch (a plain CSR loop mispredicts the end
//! of every row) and the CPU can gather the 8 x_j in one instruction. Padding entries are
//! (column 0, value 0).
//!
//! Both forms compute every output element the same way: `acc = y[i]`, then
//! `acc = fma(a_ij, x_j, acc)` for the stored j in increasing order. A dense row also "adds" its
//! zeros, a sparse row its padding, and `fma(0, x, acc) = acc` exactly for finite x, so the two
//! forms give bit-identical results. The fused multiply-add is exactly rounded on every path (hardware FMA where the CPU
//! has it, detected at run time; the correctly rounded software `f64::mul_add` otherwise), so the
//! results do not depend on the CPU either.
//!
//! Dense storage is by columns (Aᵀ row-major) so that a block of outputs stays in registers
//! while the columns stream past: y[i..i+B] += A[i..i+B, j]·x_j, no horizontal sums.
//!
//! Storage rule (`Storage::Auto`): sparse when the density nnz / (rows·cols) is at most
//! [`SPARSE_MAX_DENSITY`], dense otherwise. From `benches/esn_step.rs` on this project's
//! machine (Xeon, AVX-512, one thread): a 100 × 100 mat-vec costs ≈ 0.11 ns per dense entry and
//! ≈ 0.22 ns per stored sparse entry at density 0.1 (≈ 1.4 entries stored per non-zero with the
//! padding), so the sparse form wins below a density of about 0.3.

//!
//! Which compiled variant runs is a [`Kernel`] ([`crate::simd::Simd`]): obtained only from CPU
//! detection, so the `unsafe` calls of the AVX2/AVX-512 variants below are sound whatever safe
//! code does. The fields of [`Matrix`] are private: every stored column index is < `cols`
//! (established by [`Matrix::from_dense`], the only constructor), and [`Matrix::mul_add_to`]
//! checks `x.len() == cols` and `y.len() == rows` in every build before any unchecked access.

use ndarray::ArrayView2;

use super::kernels::{dense, sparse, SellRef};
use super::params::Storage;
use crate::simd::Simd;

/// Which compiled variant of the kernels runs (see [`crate::simd`]).
pub type Kernel = Simd;

/// Rows per chunk of the sparse form.
pub const LANES: usize = 8;

/// Largest density at which `Storage::Auto` chooses the sparse form.
pub const SPARSE_MAX_DENSITY: f64 = 0.3;

/// A matrix ready for `y += A·x`.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    nnz: usize,
    form: Form,
}

#[derive(Debug, Clone, PartialEq)]
enum Form {
    /// All entries, stored by columns, each column padded with zero rows to `ld` (a multiple of
    /// [`LANES`]): entry (i, j) at `cols_major[j·ld + i]`.
    Dense { ld: usize, cols_major: Vec<f64> },
    /// Sliced ELLPACK: chunk c (rows 8c .. 8c + 8) has `chunk_len[c]` entries per row, stored
    /// from `chunk_start[c]` as `[k][lane]`; column indices increase along k within a row and
    /// are all < cols.
    Sparse { chunk_start: Vec<usize>, chunk_len: Vec<usize>, indices: Vec<u32>, values: Vec<f64> },
}

impl Matrix {
    /// From a dense matrix; `Auto` applies the module's storage rule.
    pub fn from_dense(a: ArrayView2<f64>, storage: Storage) -> Matrix {
        let (rows, cols) = a.dim();
        let nnz = a.iter().filter(|v| **v != 0.0).count();
        let size = (rows * cols).max(1);
        let sparse = match storage {
            Storage::Dense => false,
            Storage::Sparse => true,
            Storage::Auto => (nnz as f64) <= SPARSE_MAX_DENSITY * size as f64,
        };
        assert!(cols <= u32::MAX as usize, "matrix with {cols} columns: column indices must fit in u32");
        let form = if sparse {
            let per_row: Vec<Vec<(u32, f64)>> = a
                .rows()
                .into_iter()
                .map(|r| r.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(j, v)| (j as u32, *v)).collect())
                .collect();
            let chunks = rows.div_ceil(LANES);
            let (mut chunk_start, mut chunk_len) = (Vec::with_capacity(chunks), Vec::with_capacity(chunks));
            let (mut indices, mut values) = (Vec::new(), Vec::new());
            for c in 0..chunks {
                let lanes = &per_row[c * LANES..((c + 1) * LANES).min(rows)];
                let len = lanes.iter().map(Vec::len).max().unwrap_or(0);
                chunk_start.push(values.len());
                chunk_len.push(len);
                for k in 0..len {
                    for l in 0..LANES {
                        let (j, v) = lanes.get(l).and_then(|r| r.get(k)).copied().unwrap_or((0, 0.0));
                        indices.push(j);
                        values.push(v);
                    }
                }
            }
            Form::Sparse { chunk_start, chunk_len, indices, values }
        } else {
            let ld = rows.div_ceil(LANES) * LANES;
            let mut cols_major = Vec::with_capacity(ld * cols);
            for col in a.columns() {
                cols_major.extend(col.iter().copied());
                cols_major.resize(cols_major.len() + ld - rows, 0.0);
            }
            Form::Dense { ld, cols_major }
        };
        Matrix { rows, cols, nnz, form }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Non-zero entries.
    pub fn nnz(&self) -> usize {
        self.nnz
    }

    /// Multiply-adds one `y += A·x` actually performs (dense: every entry; sparse: the non-zeros
    /// and the padding, counted over the real rows only).
    pub fn work(&self) -> usize {
        match &self.form {
            Form::Dense { ld, .. } => ld * self.cols,
            Form::Sparse { chunk_len, .. } => {
                chunk_len.iter().enumerate().map(|(c, len)| len * (self.rows - c * LANES).min(LANES)).sum()
            }
        }
    }

    /// True for the sparse form.
    pub fn is_sparse(&self) -> bool {
        matches!(self.form, Form::Sparse { .. })
    }

    /// `y += A·x` on the given kernel.
    ///
    /// # Panics
    /// If `x.len() != cols` or `y.len() != rows` (checked in every build: the kernels read `x`
    /// at the stored column indices without bounds checks).
    #[inline]
    pub fn mul_add_to(&self, x: &[f64], y: &mut [f64], kernel: Kernel) {
        assert!(
            x.len() == self.cols && y.len() == self.rows,
            "mul_add_to: x has {} entries and y {}, the matrix is {} × {}",
            x.len(),
            y.len(),
            self.rows,
            self.cols
        );
        match &self.form {
            Form::Dense { ld, cols_major } => dense(kernel, cols_major, *ld, x, y),
            Form::Sparse { chunk_start, chunk_len, indices, values } => {
                sparse(kernel, &SellRef { chunk_start, chunk_len, indices, values }, x, y)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array2;

    fn naive(a: &Array2<f64>, x: &[f64], y0: &[f64]) -> Vec<f64> {
        (0..a.nrows()).map(|i| y0[i] + (0..a.ncols()).map(|j| a[[i, j]] * x[j]).sum::<f64>()).collect()
    }

    /// Dense and sparse agree with a naive triple loop and with each other, bit for bit, on every
    /// kernel this CPU runs, for sizes that exercise every block remainder.
    #[test]
    fn dense_and_sparse_match_naive_and_each_other() {
        let kernels = Kernel::available();
        assert!(kernels.len() >= 2, "at least the scalar and the baseline kernels");
        for &(r, c) in &[(1, 1), (3, 5), (41, 13), (70, 70), (100, 113)] {
            let a = Array2::from_shape_fn((r, c), |(i, j)| {
                if (i * 7 + j * 3) % 4 == 0 { ((i + 2 * j) as f64).sin() } else { 0.0 }
            });
            let x: Vec<f64> = (0..c).map(|j| (j as f64 * 0.37).cos()).collect();
            let y0: Vec<f64> = (0..r).map(|i| i as f64 * 0.01).collect();
            let want = naive(&a, &x, &y0);
            let mut first: Option<Vec<f64>> = None;
            for storage in [Storage::Dense, Storage::Sparse] {
                let m = Matrix::from_dense(a.view(), storage);
                assert_eq!(m.is_sparse(), storage == Storage::Sparse);
                for &k in &kernels {
                    let mut y = y0.clone();
                    m.mul_add_to(&x, &mut y, k);
                    for (g, w) in y.iter().zip(&want) {
                        assert!((g - w).abs() < 1e-12, "{r}x{c} {storage:?} {k:?}: {g} vs {w}");
                    }
                    match &first {
                        None => first = Some(y),
                        Some(f) => assert_eq!(f, &y, "{r}x{c} {storage:?} {k:?} differs bitwise"),
                    }
                }
            }
        }
    }

    #[test]
    #[should_panic(expected = "mul_add_to")]
    fn wrong_lengths_panic_in_every_build() {
        let m = Matrix::from_dense(Array2::<f64>::eye(9).view(), Storage::Sparse);
        let mut y = vec![0.0; 9];
        m.mul_add_to(&[1.0; 8], &mut y, Kernel::best());
    }

    #[test]
    fn auto_rule_and_counts() {
        let mut a = Array2::<f64>::zeros((10, 10));
        for i in 0..10 {
            a[[i, (3 * i) % 10]] = 1.0; // density 0.1
        }
        let m = Matrix::from_dense(a.view(), Storage::Auto);
        assert!(m.is_sparse());
        assert_eq!((m.nnz(), m.work()), (10, 10)); // one per row: no padding
        a.fill(0.5);
        let m = Matrix::from_dense(a.view(), Storage::Auto);
        assert!(!m.is_sparse());
        assert_eq!((m.nnz(), m.work()), (100, 160)); // columns padded to 16 rows
    }
}
