//! Kernel quality and generalisation rank (Legenstein & Maass 2007, "Edge of chaos and
//! prediction of computational performance for neural circuit models", Neural Networks 20).
//!
//! Drive the reservoir with m input streams of L samples each, from a fresh state every time,
//! and stack the final states into an m × p matrix M (one row per stream), centred over the
//! streams (the state every stream shares carries no information about which stream it was):
//!
//! * **kernel quality** KQ = rank(M) for m independent streams u_i(t) ~ U[−1, 1]: how many
//!   different inputs the reservoir separates linearly (high is good);
//! * **generalisation rank** GR = rank(M) for m noisy copies u_i(t) = v(t) + ε_i(t) of one
//!   template v(t) ~ U[−1, 1], ε ~ U[−a, a] (a = 0.1 by default): how many directions input
//!   noise spreads the states over (an upper bound on the VC dimension of the readout's class;
//!   low is good, and KQ − GR is the circuit's margin).
//!
//! Rank is the effective rank: singular values above `RANK_TOL` = 1 % of the largest singular
//! value of the *kernel* matrix, the same threshold for both so the two are comparable (a
//! numerical rank would count every tiny noise direction). m = p + 1 streams (at most
//! `MAX_STREAMS`), so both ranks can reach p after centring; L = max(K, washout) with K the
//! memory-capacity lag range, so a stream is as long as the memory being measured.

use ndarray::{Array2, Axis};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::encode;
use crate::error::{Error, Result};
use crate::reservoir::Reservoir;

/// Effective-rank threshold, relative to the kernel matrix's largest singular value.
pub const RANK_TOL: f64 = 0.01;
/// Most streams used.
pub const MAX_STREAMS: usize = 201;
/// Default noise amplitude a of the generalisation streams.
pub const GR_NOISE: f64 = 0.1;

/// Both ranks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ranks {
    /// KQ.
    pub kernel_quality: usize,
    /// GR.
    pub generalisation_rank: usize,
    /// m.
    pub streams: usize,
    /// L.
    pub stream_len: usize,
}

fn final_states(model: &dyn Reservoir, streams: &[Vec<f64>]) -> Result<Array2<f64>> {
    let p = model.state_dim();
    let mut m = Array2::<f64>::zeros((streams.len(), p));
    for (i, u) in streams.iter().enumerate() {
        let run = model.run(encode(model, u).view())?;
        let last = run.states.nrows().checked_sub(1).ok_or_else(|| Error::param("stream length", 0, "at least 1 sample"))?;
        m.row_mut(i).assign(&run.states.row(last));
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(Error::numerical("kernel quality", "the states contain NaN or infinity"));
    }
    let mean = m.mean_axis(Axis(0)).expect("at least one stream");
    Ok(m - mean.insert_axis(Axis(0)))
}

fn singular_values(m: &Array2<f64>) -> Result<Vec<f64>> {
    if m.is_empty() {
        return Ok(vec![]);
    }
    // Singular values of M equal those of Mᵀ; decompose whichever is tall.
    let (rows, cols) = m.dim();
    let (a, r, c): (Vec<f64>, usize, usize) =
        if rows >= cols { (m.iter().copied().collect(), rows, cols) } else { (m.t().iter().copied().collect(), cols, rows) };
    if let Some(svd) = crate::linalg::ThinSvd::new(&a, r, c) {
        return Ok(svd.s);
    }
    // One-sided Jacobi need not converge on a matrix far below full rank whose columns are not
    // exact copies (NVAR's monomials of 12 identical probe channels: 324 features, 5 distinct):
    // the rounding noise left in the dependent columns is rotated against itself. The
    // eigenvalues of the c × c Gram matrix AᵀA give the same singular values, √λ, to far better
    // than the 1 % rank threshold; only then is this path taken, so every other model's numbers
    // are the SVD's as before.
    let mut g = nalgebra::DMatrix::<f64>::zeros(c, c);
    for i in 0..c {
        for j in i..c {
            let v: f64 = (0..r).map(|k| a[k * c + i] * a[k * c + j]).sum();
            g[(i, j)] = v;
            g[(j, i)] = v;
        }
    }
    let eig = nalgebra::SymmetricEigen::try_new(g, f64::EPSILON, 10_000)
        .ok_or_else(|| Error::numerical("kernel quality SVD", "neither the Jacobi SVD nor the eigenvalues of AᵀA converged"))?;
    let mut s: Vec<f64> = eig.eigenvalues.iter().map(|l| l.max(0.0).sqrt()).collect();
    s.sort_by(|x, y| y.total_cmp(x));
    Ok(s)
}

/// KQ and GR of `model` with `streams` streams of `len` samples and noise amplitude `noise`.
pub fn ranks(model: &dyn Reservoir, streams: usize, len: usize, noise: f64, rng: &mut ChaCha8Rng) -> Result<Ranks> {
    if streams < 2 {
        return Err(Error::param("streams", streams, "at least 2"));
    }
    if len == 0 {
        return Err(Error::param("stream length", len, "at least 1 sample"));
    }
    let kernel: Vec<Vec<f64>> = (0..streams).map(|_| (0..len).map(|_| rng.random_range(-1.0..1.0)).collect()).collect();
    let template: Vec<f64> = (0..len).map(|_| rng.random_range(-1.0..1.0)).collect();
    let general: Vec<Vec<f64>> = (0..streams)
        .map(|_| template.iter().map(|v| v + if noise > 0.0 { rng.random_range(-noise..noise) } else { 0.0 }).collect())
        .collect();
    let sk = singular_values(&final_states(model, &kernel)?)?;
    let sg = singular_values(&final_states(model, &general)?)?;
    let tol = RANK_TOL * sk.first().copied().unwrap_or(0.0);
    let count = |s: &[f64]| if tol > 0.0 { s.iter().filter(|&&v| v > tol).count() } else { 0 };
    Ok(Ranks { kernel_quality: count(&sk), generalisation_rank: count(&sg), streams, stream_len: len })
}
