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

use ndarray::ArrayView2;

use super::params::Storage;

/// Rows per chunk of the sparse form.
pub const LANES: usize = 8;

/// Largest density at which `Storage::Auto` chooses the sparse form.
pub const SPARSE_MAX_DENSITY: f64 = 0.3;

/// A matrix ready for `y += A·x`.
#[derive(Debug, Clone, PartialEq)]
pub enum Matrix {
    /// All entries, stored by columns, each column padded with zero rows to `ld` (a multiple of
    /// [`LANES`]): entry (i, j) at `cols_major[j·ld + i]`.
    Dense { rows: usize, cols: usize, ld: usize, cols_major: Vec<f64>, nnz: usize },
    /// Sliced ELLPACK: chunk c (rows 8c .. 8c + 8) has `chunk_len[c]` entries per row, stored
    /// from `chunk_start[c]` as `[k][lane]`; column indices increase along k within a row.
    Sparse {
        rows: usize,
        cols: usize,
        chunk_start: Vec<usize>,
        chunk_len: Vec<usize>,
        indices: Vec<u32>,
        values: Vec<f64>,
        nnz: usize,
    },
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
        if sparse {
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
            Matrix::Sparse { rows, cols, chunk_start, chunk_len, indices, values, nnz }
        } else {
            let ld = rows.div_ceil(LANES) * LANES;
            let mut cols_major = Vec::with_capacity(ld * cols);
            for col in a.columns() {
                cols_major.extend(col.iter().copied());
                cols_major.resize(cols_major.len() + ld - rows, 0.0);
            }
            Matrix::Dense { rows, cols, ld, cols_major, nnz }
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        match self {
            Matrix::Dense { rows, .. } | Matrix::Sparse { rows, .. } => *rows,
        }
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        match self {
            Matrix::Dense { cols, .. } | Matrix::Sparse { cols, .. } => *cols,
        }
    }

    /// Non-zero entries.
    pub fn nnz(&self) -> usize {
        match self {
            Matrix::Dense { nnz, .. } | Matrix::Sparse { nnz, .. } => *nnz,
        }
    }

    /// Multiply-adds one `y += A·x` actually performs (dense: every entry; sparse: the non-zeros
    /// and the padding, counted over the real rows only).
    pub fn work(&self) -> usize {
        match self {
            Matrix::Dense { ld, cols, .. } => ld * cols,
            Matrix::Sparse { rows, chunk_len, .. } => {
                chunk_len.iter().enumerate().map(|(c, len)| len * (rows - c * LANES).min(LANES)).sum()
            }
        }
    }

    /// True for the sparse form.
    pub fn is_sparse(&self) -> bool {
        matches!(self, Matrix::Sparse { .. })
    }

    /// `y += A·x`. Lengths must match (`x.len() == cols`, `y.len() == rows`); checked by the
    /// caller once per run, asserted here in debug builds.
    #[inline]
    pub fn mul_add_to(&self, x: &[f64], y: &mut [f64], kernel: Kernel) {
        debug_assert_eq!(x.len(), self.cols());
        debug_assert_eq!(y.len(), self.rows());
        match self {
            Matrix::Dense { ld, cols_major, .. } => kernel.dense(cols_major, *ld, x, y),
            Matrix::Sparse { chunk_start, chunk_len, indices, values, .. } => {
                kernel.sparse(&SellRef { chunk_start, chunk_len, indices, values }, x, y)
            }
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
    fn dense(self, a: &[f64], ld: usize, x: &[f64], y: &mut [f64]) {
        match self {
            Kernel::Portable => dense_generic(a, ld, x, y),
            // SAFETY: these variants are only constructed by `detect` after checking the features.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => unsafe { dense_avx2(a, ld, x, y) },
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => unsafe { dense_avx512(a, ld, x, y) },
        }
    }

    #[inline]
    fn sparse(self, m: &SellRef, x: &[f64], y: &mut [f64]) {
        match self {
            Kernel::Portable => sparse_generic(m, x, y),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => unsafe { sparse_avx2(m, x, y) },
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => unsafe { sparse_avx512(m, x, y) },
        }
    }
}

/// Rows per register block of the dense kernel: 8 AVX-512 accumulators, enough independent
/// FMA chains to cover the FMA latency on two ports.
const BLOCK: usize = 64;

/// Rows i0 .. i0 + B of y += A·x (the rows beyond y.len() are padding: computed, not stored).
#[inline(always)]
fn dense_block<const B: usize>(a: &[f64], ld: usize, i0: usize, x: &[f64], y: &mut [f64]) {
    let real = (y.len() - i0).min(B);
    let mut acc = [0.0f64; B];
    acc[..real].copy_from_slice(&y[i0..i0 + real]);
    for (j, &xj) in x.iter().enumerate() {
        let col: &[f64; B] = a[j * ld + i0..j * ld + i0 + B].try_into().expect("block inside the column");
        for k in 0..B {
            acc[k] = col[k].mul_add(xj, acc[k]);
        }
    }
    y[i0..i0 + real].copy_from_slice(&acc[..real]);
}

/// y += A·x with A stored by columns of length `ld` (≥ y.len(), a multiple of 8).
#[inline(always)]
fn dense_body(a: &[f64], ld: usize, x: &[f64], y: &mut [f64]) {
    assert!(a.len() >= ld * x.len() && ld >= y.len() && ld % LANES == 0);
    let mut i0 = 0;
    while i0 + BLOCK <= ld {
        dense_block::<BLOCK>(a, ld, i0, x, y);
        i0 += BLOCK;
    }
    match (ld - i0) / LANES {
        0 => {}
        1 => dense_block::<8>(a, ld, i0, x, y),
        2 => dense_block::<16>(a, ld, i0, x, y),
        3 => dense_block::<24>(a, ld, i0, x, y),
        4 => dense_block::<32>(a, ld, i0, x, y),
        5 => dense_block::<40>(a, ld, i0, x, y),
        6 => dense_block::<48>(a, ld, i0, x, y),
        _ => dense_block::<56>(a, ld, i0, x, y),
    }
}

/// Borrowed sparse form, for the kernels.
struct SellRef<'a> {
    chunk_start: &'a [usize],
    chunk_len: &'a [usize],
    indices: &'a [u32],
    values: &'a [f64],
}

#[inline(always)]
fn sparse_body(m: &SellRef, x: &[f64], y: &mut [f64]) {
    let rows = y.len();
    // Every stored column index is < cols = x.len() (built so by `from_dense`; padding is 0).
    assert!(!x.is_empty() || m.values.is_empty());
    for (c, (&start, &len)) in m.chunk_start.iter().zip(m.chunk_len).enumerate() {
        let r0 = c * LANES;
        let lanes = (rows - r0).min(LANES);
        let mut acc = [0.0f64; LANES];
        acc[..lanes].copy_from_slice(&y[r0..r0 + lanes]);
        let ix = &m.indices[start..start + len * LANES];
        let vs = &m.values[start..start + len * LANES];
        for (ix, vs) in ix.chunks_exact(LANES).zip(vs.chunks_exact(LANES)) {
            for l in 0..LANES {
                let j = ix[l] as usize;
                debug_assert!(j < x.len());
                // SAFETY: j < x.len(), see above.
                let xj = unsafe { *x.get_unchecked(j) };
                acc[l] = vs[l].mul_add(xj, acc[l]);
            }
        }
        y[r0..r0 + lanes].copy_from_slice(&acc[..lanes]);
    }
}

fn dense_generic(a: &[f64], rows: usize, x: &[f64], y: &mut [f64]) {
    dense_body(a, rows, x, y)
}

fn sparse_generic(m: &SellRef, x: &[f64], y: &mut [f64]) {
    sparse_body(m, x, y)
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
unsafe fn sparse_avx2(m: &SellRef, x: &[f64], y: &mut [f64]) {
    sparse_body(m, x, y)
}

/// The sparse kernel written with AVX-512 intrinsics (LLVM does not vectorize the gather):
/// one 8-lane gather of x and one fused multiply-add per stored entry of a chunk. Same
/// arithmetic, lane by lane, as [`sparse_body`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn sparse_avx512(m: &SellRef, x: &[f64], y: &mut [f64]) {
    use std::arch::x86_64::*;
    let rows = y.len();
    assert!(m.indices.len() == m.values.len() && (!x.is_empty() || m.values.is_empty()));
    for (c, (&start, &len)) in m.chunk_start.iter().zip(m.chunk_len).enumerate() {
        let r0 = c * LANES;
        let lanes = (rows - r0).min(LANES);
        let mask: __mmask8 = if lanes == LANES { 0xff } else { ((1u16 << lanes) - 1) as u8 };
        assert!(start + len * LANES <= m.values.len());
        // SAFETY: the chunk's entries lie inside `indices`/`values` (asserted), every index is
        // < x.len() (built so by `from_dense`), and the masked load/store touch rows r0..r0+lanes
        // of y only.
        unsafe {
            let mut acc = _mm512_maskz_loadu_pd(mask, y.as_ptr().add(r0));
            let (mut ip, mut vp) = (m.indices.as_ptr().add(start), m.values.as_ptr().add(start));
            for _ in 0..len {
                let idx = _mm256_loadu_si256(ip as *const __m256i);
                let xv = _mm512_i32gather_pd::<8>(idx, x.as_ptr());
                acc = _mm512_fmadd_pd(_mm512_loadu_pd(vp), xv, acc);
                ip = ip.add(LANES);
                vp = vp.add(LANES);
            }
            _mm512_mask_storeu_pd(y.as_mut_ptr().add(r0), mask, acc);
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
        assert_eq!((m.nnz(), m.work()), (10, 10)); // one per row: no padding
        a.fill(0.5);
        let m = Matrix::from_dense(a.view(), Storage::Auto);
        assert!(!m.is_sparse());
        assert_eq!((m.nnz(), m.work()), (100, 160)); // columns padded to 16 rows
    }
}
