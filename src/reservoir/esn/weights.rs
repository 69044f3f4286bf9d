//! Random weights of the ESN, drawn as ReservoirPy's default initialisers do
//! (`reservoirpy.mat_gen`), from the master seed's `Purpose::Weights` stream:
//!
//! - W (units × units): `normal` — exactly round(rc_connectivity · units²) entries (at least
//!   one) at distinct uniformly drawn positions, each N(0, 1); then rescaled by sr / ρ(W), ρ the
//!   largest |eigenvalue| of the dense copy from all its eigenvalues (nalgebra's real Schur
//!   form through `crate::linalg::eigen`, the same bits on every machine) — not estimated by
//!   power iteration.
//! - W_in (units × (1 + inputs)): `bernoulli` — column 0 is the bias column (scaled by `bias`),
//!   columns 1.. the inputs (scaled by `input_scaling`); round(input_connectivity · size)
//!   entries of each part (at least one) are ±1 with probability ½ each.
//!
//! Each matrix has its own sub-stream (W: 0, inputs: 1, bias: 2), so changing the number of
//! inputs never changes W.

use ndarray::{Array2, ArrayView2};
use rand::seq::index;
use rand::RngExt;
use rand_distr::StandardNormal;

use super::params::EsnParams;
use crate::error::{Error, Result};
use crate::seed::{rng_sub, Purpose};

/// Entries of a rows × cols matrix with `connectivity` density: round(c · size), ≥ 1.
fn nnz_for(rows: usize, cols: usize, connectivity: f64) -> usize {
    let size = rows * cols;
    ((connectivity * size as f64).round() as usize).clamp(1, size)
}

/// Positions (row, col) of `nnz` distinct entries, in row-major order.
fn positions<R: rand::Rng>(rng: &mut R, rows: usize, cols: usize, nnz: usize) -> Vec<(usize, usize)> {
    let mut flat = index::sample(rng, rows * cols, nnz).into_vec();
    flat.sort_unstable();
    flat.into_iter().map(|k| (k / cols, k % cols)).collect()
}

/// Largest |eigenvalue| of a square matrix.
pub fn spectral_radius(a: ArrayView2<f64>) -> Result<f64> {
    if a.nrows() != a.ncols() {
        return Err(Error::numerical("ESN spectral radius", format!("W is {} × {}, not square", a.nrows(), a.ncols())));
    }
    let sq = crate::linalg::Square::from_row_major(a.nrows(), a.iter().copied().collect());
    crate::linalg::spectral_radius(&sq).map_err(|e| Error::numerical("ESN spectral radius", e.to_string()))
}

/// Draws tried before a nilpotent W (ρ = 0, possible for tiny, very sparse reservoirs) is an
/// error. The redraws continue the same stream, so the result stays a function of the seed. Only
/// nilpotency is redrawn: an error of the eigenvalue routine is returned (once it was taken for
/// nilpotency, see docs/reproducibility.md, "When the committed numbers last changed").
pub const MAX_DRAWS: usize = 100;

/// The recurrent matrix W, rescaled to spectral radius `p.sr`.
pub fn recurrent(p: &EsnParams, seed: u64) -> Result<Array2<f64>> {
    let n = p.units;
    let mut w = Array2::<f64>::zeros((n, n));
    if p.sr == 0.0 {
        return Ok(w);
    }
    let mut rng = rng_sub(seed, Purpose::Weights, 0);
    let mut last = Ok(());
    for _ in 0..MAX_DRAWS {
        w.fill(0.0);
        for (i, j) in positions(&mut rng, n, n, nnz_for(n, n, p.rc_connectivity)) {
            w[[i, j]] = rng.sample(StandardNormal);
        }
        // `rescale`'s only `Param` error is a nilpotent draw: redraw; any other error is returned.
        last = rescale(&mut w, p.sr, p.rc_connectivity);
        match last {
            Ok(()) => return Ok(w),
            Err(Error::Param { .. }) => {}
            Err(e) => return Err(e),
        }
    }
    last.map(|_| w)
}

/// Multiply `w` by sr / ρ(w); an error naming `rc_connectivity` when ρ(w) = 0.
pub fn rescale(w: &mut Array2<f64>, sr: f64, rc_connectivity: f64) -> Result<()> {
    let rho = spectral_radius(w.view())?;
    if !(rho > 1e-12) || !rho.is_finite() {
        return Err(Error::param(
            "rc_connectivity",
            rc_connectivity,
            &format!(
                "a density that gives W ({} units) a non-zero spectral radius; {MAX_DRAWS} draws were \
                 nilpotent (ρ = {rho:e}): raise rc_connectivity or units, or set sr = 0",
                w.nrows()
            ),
        ));
    }
    *w *= sr / rho;
    Ok(())
}

/// The input matrix [bias | W_in] (units × (1 + inputs)).
pub fn input(p: &EsnParams, inputs: usize, seed: u64) -> Array2<f64> {
    let n = p.units;
    let mut w = Array2::<f64>::zeros((n, 1 + inputs));
    let draw = |sub: u64, cols: usize, offset: usize, scale: f64, w: &mut Array2<f64>| {
        if scale == 0.0 || cols == 0 {
            return;
        }
        let mut rng = rng_sub(seed, Purpose::Weights, sub);
        for (i, j) in positions(&mut rng, n, cols, nnz_for(n, cols, p.input_connectivity)) {
            w[[i, offset + j]] = if rng.random::<bool>() { scale } else { -scale };
        }
    };
    draw(1, inputs, 1, p.input_scaling, &mut w);
    draw(2, 1, 0, p.bias, &mut w);
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::array;

    #[test]
    fn spectral_radius_of_known_matrices() {
        // Rotation by 90° scaled by 2: eigenvalues ±2i.
        assert!((spectral_radius(array![[0.0, -2.0], [2.0, 0.0]].view()).unwrap() - 2.0).abs() < 1e-12);
        // Triangular: eigenvalues on the diagonal.
        let t = array![[0.5, 9.0, 1.0], [0.0, -0.7, 3.0], [0.0, 0.0, 0.2]];
        assert!((spectral_radius(t.view()).unwrap() - 0.7).abs() < 1e-12);
    }

    #[test]
    fn density_and_value_distribution_follow_the_parameters() {
        let p = EsnParams { units: 200, rc_connectivity: 0.05, input_connectivity: 0.2, input_scaling: 0.3, bias: 0.7, ..Default::default() };
        let w = recurrent(&p, 3).unwrap();
        assert_eq!(w.iter().filter(|v| **v != 0.0).count(), 2000);
        let win = input(&p, 12, 3);
        let inp = win.slice(ndarray::s![.., 1..]);
        assert_eq!(inp.iter().filter(|v| **v != 0.0).count(), 480);
        assert!(inp.iter().all(|v| *v == 0.0 || v.abs() == 0.3));
        let plus = inp.iter().filter(|v| **v > 0.0).count() as f64;
        assert!((plus / 480.0 - 0.5).abs() < 0.1, "sign balance {plus}/480");
        let b = win.column(0);
        assert_eq!(b.iter().filter(|v| **v != 0.0).count(), 40);
        assert!(b.iter().all(|v| *v == 0.0 || v.abs() == 0.7));
        // Changing the number of inputs leaves W and the bias column alone (each has its own
        // sub-stream): an ESN with 5 inputs has the 12-input ESN's W and bias weights.
        assert_eq!(input(&p, 5, 3).column(0), b);
        let esn = |inputs: usize| super::super::Esn::new(&p, inputs, 3).unwrap();
        assert_eq!(esn(5).recurrent(), esn(12).recurrent());
    }

    /// ρ by Gelfand's formula, ρ = lim ‖Aᵏv‖^(1/k): the mean log growth of a renormalised power
    /// iteration over steps 10,000–40,000 (0 if the iterate vanishes: a nilpotent matrix).
    fn gelfand(entries: &[(usize, usize, f64)], n: usize) -> f64 {
        let mut v = vec![1.0; n];
        let mut log = 0.0;
        for k in 0..40_000 {
            let mut next = vec![0.0; n];
            for &(i, j, x) in entries {
                next[i] += x * v[j];
            }
            let norm = next.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm == 0.0 {
                return 0.0;
            }
            v = next.iter().map(|x| x / norm).collect();
            if k >= 10_000 {
                log += norm.ln();
            }
        }
        (log / 30_000.0).exp()
    }

    #[test]
    fn spectral_radius_of_sparse_reducible_draws_converges_and_the_first_good_draw_is_kept() {
        // The ESN's draws at about two entries per row (18 units, rc_connectivity 0.115: 37
        // entries) are reducible, with nilpotent parts; the Hessenberg QR used before nalgebra's
        // Schur form returned an error on some of them (the draw of seed 3 among these). Every one
        // of 300 such draws must give ρ, equal to Gelfand's estimate.
        let (n, nnz) = (18, nnz_for(18, 18, 0.115));
        assert_eq!(nnz, 37);
        for seed in 0..300 {
            let mut rng = rng_sub(seed, Purpose::Weights, 0);
            let mut w = Array2::<f64>::zeros((n, n));
            let mut entries = vec![];
            for (i, j) in positions(&mut rng, n, n, nnz) {
                let x: f64 = rng.sample(StandardNormal);
                w[[i, j]] = x;
                entries.push((i, j, x));
            }
            let rho = spectral_radius(w.view()).unwrap_or_else(|e| panic!("draw of seed {seed}: {e}"));
            let g = gelfand(&entries, n);
            assert!((rho - g).abs() <= 2e-3 * g.max(1e-9) || (g == 0.0 && rho < 1e-6), "seed {seed}: ρ {rho}, Gelfand {g}");
            // A draw that is not nilpotent is the reservoir's W (no redraw): W = draw × sr / ρ.
            if g > 0.0 {
                let p = EsnParams { units: n, rc_connectivity: 0.115, sr: 1.0, ..Default::default() };
                let built = recurrent(&p, seed).unwrap();
                for &(i, j, x) in &entries {
                    assert!((built[[i, j]] - x / rho).abs() <= 1e-12 * (x / rho).abs().max(1.0), "seed {seed}: W[{i},{j}]");
                }
            }
        }
    }

    #[test]
    fn nilpotent_matrix_is_an_error_naming_rc_connectivity_and_tiny_reservoirs_redraw() {
        let mut w = array![[0.0, 1.0, 0.0], [0.0, 0.0, 2.0], [0.0, 0.0, 0.0]];
        let e = rescale(&mut w, 0.9, 0.1).unwrap_err().to_string();
        assert!(e.contains("rc_connectivity"), "{e}");
        // One entry in a 3×3 W is off-diagonal (nilpotent) for 2 draws in 3: redrawn.
        for seed in 0..20 {
            let p = EsnParams { units: 3, rc_connectivity: 0.1, ..Default::default() };
            let w = recurrent(&p, seed).unwrap();
            assert!((spectral_radius(w.view()).unwrap() - 0.9).abs() < 1e-12);
        }
    }
}
