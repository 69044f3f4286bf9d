//! The compiled variants of the ESN's `y += A·x` kernels (dense and SELL-8 sparse, see
//! [`super::matrix`] for the storage and the arithmetic every variant performs) and their
//! dispatch on a [`super::matrix::Kernel`] (`crate::simd::multiversion!`). Each variant computes every output element as
//! `acc = y[i]; acc = fma(a_ij, x_j, acc)` over the stored j in increasing order, so all give
//! the same bits. The callers ([`super::matrix::Matrix::mul_add_to`]) have checked
//! `x.len() == cols` and `y.len() == rows`; every stored column index is < cols.

use super::matrix::LANES;

crate::simd::multiversion! {
    #[inline]
    pub(super) fn dense(a: &[f64], ld: usize, x: &[f64], y: &mut [f64]) {
        scalar => dense_scalar(a, ld, x, y),
        vector => dense_body(a, ld, x, y),
    }
}

crate::simd::multiversion! {
    #[inline]
    pub(super) fn sparse(m: &SellRef, x: &[f64], y: &mut [f64]) {
        scalar => sparse_scalar(m, x, y),
        vector => sparse_body(m, x, y),
        // SAFETY: this variant runs only where the CPU has AVX-512F, AVX2 and FMA (the macro's
        // level), and every index in `m.indices` is < x.len() (see `sparse_avx512`).
        avx512 => unsafe { sparse_avx512(m, x, y) },
    }
}

/// One fused multiply-add behind a call the loop vectoriser cannot look through: the scalar
/// kernels use it so that they run one element at a time.
#[inline(never)]
fn fma_one(a: f64, b: f64, c: f64) -> f64 {
    a.mul_add(b, c)
}

/// The dense kernel one output element at a time: acc = y[i], then acc = fma(a_ij, x_j, acc)
/// for j ascending, as every other variant computes it.
fn dense_scalar(a: &[f64], ld: usize, x: &[f64], y: &mut [f64]) {
    assert!(a.len() >= ld * x.len() && ld >= y.len());
    for (i, yi) in y.iter_mut().enumerate() {
        let mut acc = *yi;
        for (j, &xj) in x.iter().enumerate() {
            acc = fma_one(a[j * ld + i], xj, acc);
        }
        *yi = acc;
    }
}

/// The sparse kernel one row at a time (same order of the stored entries as [`sparse_body`]).
fn sparse_scalar(m: &SellRef, x: &[f64], y: &mut [f64]) {
    let rows = y.len();
    for (c, (&start, &len)) in m.chunk_start.iter().zip(m.chunk_len).enumerate() {
        let r0 = c * LANES;
        for l in 0..(rows - r0).min(LANES) {
            let mut acc = y[r0 + l];
            for k in 0..len {
                let e = start + k * LANES + l;
                acc = fma_one(m.values[e], x[m.indices[e] as usize], acc);
            }
            y[r0 + l] = acc;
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
    assert!(a.len() >= ld * x.len() && ld >= y.len() && ld.is_multiple_of(LANES));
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
pub(super) struct SellRef<'a> {
    pub(super) chunk_start: &'a [usize],
    pub(super) chunk_len: &'a [usize],
    pub(super) indices: &'a [u32],
    pub(super) values: &'a [f64],
}

#[inline(always)]
fn sparse_body(m: &SellRef, x: &[f64], y: &mut [f64]) {
    let rows = y.len();
    // Every stored column index is < cols (a `Matrix` invariant, its fields are private) and
    // `mul_add_to` asserted cols == x.len().
    assert!(!x.is_empty() || m.values.is_empty());
    assert_eq!(m.chunk_start.len(), rows.div_ceil(LANES));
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
                // SAFETY: j < cols == x.len(): stored indices are < cols (`from_dense`, fields
                // private) and `mul_add_to` asserted x.len() == cols in every build.
                let xj = unsafe { *x.get_unchecked(j) };
                acc[l] = vs[l].mul_add(xj, acc[l]);
            }
        }
        y[r0..r0 + lanes].copy_from_slice(&acc[..lanes]);
    }
}

/// The sparse kernel written with AVX-512 intrinsics (LLVM does not vectorize the gather):
/// one 8-lane gather of x and one fused multiply-add per stored entry of a chunk. Same
/// arithmetic, lane by lane, as [`sparse_body`].
///
/// # Safety
/// The CPU must support AVX-512F, AVX2 and FMA, and every index in `m.indices` must be
/// < x.len() (true for a `Matrix` after `mul_add_to`'s length check).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn sparse_avx512(m: &SellRef, x: &[f64], y: &mut [f64]) {
    use std::arch::x86_64::*;
    let rows = y.len();
    assert!(m.indices.len() == m.values.len() && (!x.is_empty() || m.values.is_empty()));
    assert_eq!(m.chunk_start.len(), rows.div_ceil(LANES));
    for (c, (&start, &len)) in m.chunk_start.iter().zip(m.chunk_len).enumerate() {
        let r0 = c * LANES;
        let lanes = (rows - r0).min(LANES);
        let mask: __mmask8 = if lanes == LANES { 0xff } else { ((1u16 << lanes) - 1) as u8 };
        assert!(start + len * LANES <= m.values.len());
        // SAFETY: the chunk's entries lie inside `indices`/`values` (asserted just above), every
        // index is < cols == x.len() (stored indices are < cols by `from_dense`, the fields are
        // private, and `mul_add_to` asserted x.len() == cols), r0 < rows = y.len() (one chunk per
        // 8 rows, asserted) and the masked load/store touch rows r0 .. r0 + lanes ≤ rows of y
        // only. The caller guarantees AVX-512F (see `sparse`).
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

