//! The ESN's weight matrices in the form the step loop uses, dense or CSR, and their
//! allocation-free `y += A·x` kernels.
//!
//! Both forms compute every output element the same way: `acc = y[i]`, then
//! `acc = fma(a_ij, x_j, acc)` for the stored j in increasing order. A dense row also "adds" its
//! zeros, and `fma(0, x, acc) = acc` exactly for finite x, so the two forms give bit-identical
//! results. The fused multiply-add is exactly rounded on every path (hardware FMA where the CPU
//! has it, detected at run time; the correctly rounded software `f64::mul_add` otherwise), so the
//! results do not depend on the CPU either.
//!
//! Dense storage is by columns (Aᵀ row-major) so that a block of outputs stays in registers
//! while the columns stream past: y[i..i+B] += A[i..i+B, j]·x_j, no horizontal sums.
//!
//! Storage rule (`Storage::Auto`): CSR when the density nnz / (rows·cols) is at most
//! [`CSR_MAX_DENSITY`], dense otherwise. Measured by `benches/esn_step.rs` on this project's
//! machine (AVX-512): at density 0.1, CSR and dense cost about the same per step at 100 units
//! and CSR wins from 200 units on; a CSR multiply-add costs about as much as 3–10 dense ones.

use ndarray::ArrayView2;

use super::params::Storage;

/// Largest density at which `Storage::Auto` chooses CSR.
pub const CSR_MAX_DENSITY: f64 = 0.15;

/// A matrix ready for `y += A·x`.
#[derive(Debug, Clone, PartialEq)]
pub enum Matrix {
    /// All entries, stored by columns: entry (i, j) at `cols_major[j·rows + i]`.
    Dense { rows: usize, cols: usize, cols_major: Vec<f64>, nnz: usize },
    /// Compressed sparse rows, column indices increasing within a row.
    Csr { rows: usize, cols: usize, indptr: Vec<usize>, indices: Vec<u32>, values: Vec<f64> },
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
            Storage::Auto => (nnz as f64) <= CSR_MAX_DENSITY * size as f64,
        };
        if sparse {
            let mut indptr = Vec::with_capacity(rows + 1);
            let mut indices = Vec::with_capacity(nnz);
            let mut values = Vec::with_capacity(nnz);
            indptr.push(0);
            for row in a.rows() {
                for (j, &v) in row.iter().enumerate() {
                    if v != 0.0 {
                        indices.push(j as u32);
                        values.push(v);
                    }
                }
                indptr.push(values.len());
            }
            Matrix::Csr { rows, cols, indptr, indices, values }
        } else {
            let mut cols_major = Vec::with_capacity(rows * cols);
            for col in a.columns() {
                cols_major.extend(col.iter().copied());
            }
            Matrix::Dense { rows, cols, cols_major, nnz }
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        match self {
            Matrix::Dense { rows, .. } | Matrix::Csr { rows, .. } => *rows,
        }
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        match self {
            Matrix::Dense { cols, .. } | Matrix::Csr { cols, .. } => *cols,
        }
    }

    /// Non-zero entries.
    pub fn nnz(&self) -> usize {
        match self {
            Matrix::Dense { nnz, .. } => *nnz,
            Matrix::Csr { values, .. } => values.len(),
        }
    }

    /// Multiply-adds one `y += A·x` actually performs (dense: every entry; CSR: the non-zeros).
    pub fn work(&self) -> usize {
        match self {
            Matrix::Dense { rows, cols, .. } => rows * cols,
            Matrix::Csr { values, .. } => values.len(),
        }
    }

    /// True for the CSR form.
    pub fn is_sparse(&self) -> bool {
        matches!(self, Matrix::Csr { .. })
    }

    /// `y += A·x`. Lengths must match (`x.len() == cols`, `y.len() == rows`); checked by the
    /// caller once per run, asserted here in debug builds.
    #[inline]
    pub fn mul_add_to(&self, x: &[f64], y: &mut [f64], kernel: Kernel) {
        debug_assert_eq!(x.len(), self.cols());
        debug_assert_eq!(y.len(), self.rows());
        match self {
            Matrix::Dense { rows, cols_major, .. } => kernel.dense(cols_major, *rows, x, y),
            Matrix::Csr { indptr, indices, values, .. } => kernel.csr(indptr, indices, values, x, y),
        }
    }
}

/// Which compiled variant of the kernels runs (chosen once per model, from the CPU).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// Portable code with software `f64::mul_add`.
    Portable,
    /// x86-64 with AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// x86-64 with AVX-512F (and FMA).
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl Kernel {
    /// The fastest variant this CPU runs.
    pub fn detect() -> Kernel {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") && std::arch::is_x86_feature_detected!("fma") {
                return Kernel::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
                return Kernel::Avx2;
            }
        }
        Kernel::Portable
    }

    #[inline]
    fn dense(self, a: &[f64], rows: usize, x: &[f64], y: &mut [f64]) {
        match self {
            Kernel::Portable => dense_generic(a, rows, x, y),
            // SAFETY: these variants are only constructed by `detect` after checking the features.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => unsafe { dense_avx2(a, rows, x, y) },
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => unsafe { dense_avx512(a, rows, x, y) },
        }
    }

    #[inline]
    fn csr(self, indptr: &[usize], indices: &[u32], values: &[f64], x: &[f64], y: &mut [f64]) {
        match self {
            Kernel::Portable => csr_generic(indptr, indices, values, x, y),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => unsafe { csr_avx2(indptr, indices, values, x, y) },
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => unsafe { csr_avx512(indptr, indices, values, x, y) },
        }
    }
}

/// Rows handled per register block of the dense kernel.
const BLOCK: usize = 32;
/// Rows per block for the remainder.
const SMALL: usize = 8;

#[inline(always)]
fn dense_block<const B: usize>(a: &[f64], rows: usize, i0: usize, x: &[f64], y: &mut [f64]) {
    let mut acc = [0.0f64; B];
    acc.copy_from_slice(&y[i0..i0 + B]);
    for (j, &xj) in x.iter().enumerate() {
        let col = &a[j * rows + i0..j * rows + i0 + B];
        for k in 0..B {
            acc[k] = col[k].mul_add(xj, acc[k]);
        }
    }
    y[i0..i0 + B].copy_from_slice(&acc);
}

#[inline(always)]
fn dense_body(a: &[f64], rows: usize, x: &[f64], y: &mut [f64]) {
    assert!(a.len() >= rows * x.len() && y.len() >= rows);
    let mut i0 = 0;
    while i0 + BLOCK <= rows {
        dense_block::<BLOCK>(a, rows, i0, x, y);
        i0 += BLOCK;
    }
    while i0 + SMALL <= rows {
        dense_block::<SMALL>(a, rows, i0, x, y);
        i0 += SMALL;
    }
    while i0 < rows {
        dense_block::<1>(a, rows, i0, x, y);
        i0 += 1;
    }
}

#[inline(always)]
fn csr_body(indptr: &[usize], indices: &[u32], values: &[f64], x: &[f64], y: &mut [f64]) {
    for (i, yi) in y.iter_mut().enumerate() {
        let (s, e) = (indptr[i], indptr[i + 1]);
        let mut acc = *yi;
        for (&j, &v) in indices[s..e].iter().zip(&values[s..e]) {
            acc = v.mul_add(x[j as usize], acc);
        }
        *yi = acc;
    }
}

fn dense_generic(a: &[f64], rows: usize, x: &[f64], y: &mut [f64]) {
    dense_body(a, rows, x, y)
}

fn csr_generic(indptr: &[usize], indices: &[u32], values: &[f64], x: &[f64], y: &mut [f64]) {
    csr_body(indptr, indices, values, x, y)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn dense_avx2(a: &[f64], rows: usize, x: &[f64], y: &mut [f64]) {
    dense_body(a, rows, x, y)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn dense_avx512(a: &[f64], rows: usize, x: &[f64], y: &mut [f64]) {
    dense_body(a, rows, x, y)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn csr_avx2(indptr: &[usize], indices: &[u32], values: &[f64], x: &[f64], y: &mut [f64]) {
    csr_body(indptr, indices, values, x, y)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn csr_avx512(indptr: &[usize], indices: &[u32], values: &[f64], x: &[f64], y: &mut [f64]) {
    csr_body(indptr, indices, values, x, y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array2;

    fn naive(a: &Array2<f64>, x: &[f64], y0: &[f64]) -> Vec<f64> {
        (0..a.nrows()).map(|i| y0[i] + (0..a.ncols()).map(|j| a[[i, j]] * x[j]).sum::<f64>()).collect()
    }

    /// Dense and CSR agree with a naive triple loop and with each other, bit for bit, on every
    /// kernel this CPU runs, for sizes that exercise every block remainder.
    #[test]
    fn dense_and_csr_match_naive_and_each_other() {
        let mut kernels = vec![Kernel::Portable];
        if Kernel::detect() != Kernel::Portable {
            kernels.push(Kernel::detect());
        }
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
    fn auto_rule_and_counts() {
        let mut a = Array2::<f64>::zeros((10, 10));
        for i in 0..10 {
            a[[i, (3 * i) % 10]] = 1.0; // density 0.1
        }
        let m = Matrix::from_dense(a.view(), Storage::Auto);
        assert!(m.is_sparse());
        assert_eq!((m.nnz(), m.work()), (10, 10));
        a.fill(0.5);
        let m = Matrix::from_dense(a.view(), Storage::Auto);
        assert!(!m.is_sparse());
        assert_eq!((m.nnz(), m.work()), (100, 100));
    }
}
