//! Eigenvalues of a general real matrix, for the ESN's spectral radius ρ(W) = max |λ|
//! (`docs/models.md` §3): Householder reduction to upper Hessenberg form, then the Francis
//! double-shift QR iteration on the Hessenberg matrix with exceptional shifts after 10 and 20
//! iterations (the EISPACK `hqr` algorithm; Golub & Van Loan §7.5; Press et al., *Numerical
//! Recipes*, 2nd ed., §11.5–11.6). Deflation when |h_{l,l−1}| ≤ ε (|h_{l−1,l−1}| + |h_{ll}|).
//!
//! Cost ≈ 10 n³ flops (the reduction) + ≈ 10 n³ (the iteration); no balancing, which the
//! rescaled random matrices of an ESN do not need.

use super::Square;
use crate::error::{Error, Result};

/// QR iterations allowed per eigenvalue before giving up (EISPACK's 30).
const MAX_ITS: usize = 30;

/// Every eigenvalue (re, im) of a square matrix, complex pairs adjacent.
pub fn eigenvalues(a: &Square) -> Result<Vec<(f64, f64)>> {
    if a.as_slice().iter().any(|v| !v.is_finite()) {
        return Err(Error::numerical("eigenvalues", "the matrix contains NaN or infinity"));
    }
    let mut h = a.clone();
    hessenberg(&mut h);
    hqr(&mut h)
}

/// ρ(A) = max |λ| over the eigenvalues of A.
pub fn spectral_radius(a: &Square) -> Result<f64> {
    Ok(eigenvalues(a)?.iter().fold(0.0f64, |m, &(re, im)| m.max(re.hypot(im))))
}

/// A ← Qᵀ A Q upper Hessenberg, by Householder reflections on columns 0 … n−3.
fn hessenberg(a: &mut Square) {
    let n = a.n();
    let mut v = vec![0.0; n];
    for k in 0..n.saturating_sub(2) {
        let scale: f64 = (k + 1..n).map(|i| a.get(i, k).abs()).sum();
        if scale == 0.0 {
            continue;
        }
        let mut sigma = 0.0;
        for i in k + 1..n {
            v[i] = a.get(i, k) / scale;
            sigma += v[i] * v[i];
        }
        let alpha = if v[k + 1] >= 0.0 { -sigma.sqrt() } else { sigma.sqrt() };
        // v = x/scale − α e₁, H = I − 2 v vᵀ / (vᵀ v), vᵀv = 2 (σ − α x₁).
        let vtv = 2.0 * (sigma - alpha * v[k + 1]);
        v[k + 1] -= alpha;
        // Left: rows k+1.., columns k..
        for j in k..n {
            let mut s = 0.0;
            for i in k + 1..n {
                s += v[i] * a.get(i, j);
            }
            let f = 2.0 * s / vtv;
            for i in k + 1..n {
                *a.at(i, j) -= f * v[i];
            }
        }
        // Right: all rows, columns k+1..
        for i in 0..n {
            let mut s = 0.0;
            for j in k + 1..n {
                s += a.get(i, j) * v[j];
            }
            let f = 2.0 * s / vtv;
            for j in k + 1..n {
                *a.at(i, j) -= f * v[j];
            }
        }
        for i in k + 2..n {
            *a.at(i, k) = 0.0;
        }
    }
}

/// Eigenvalues of an upper Hessenberg matrix (destroyed), by the Francis double-shift QR
/// iteration (`hqr`, written 0-based).
fn hqr(a: &mut Square) -> Result<Vec<(f64, f64)>> {
    let n = a.n();
    let mut wr = vec![0.0; n];
    let mut wi = vec![0.0; n];
    if n == 0 {
        return Ok(vec![]);
    }
    let mut anorm = 0.0;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            anorm += a.get(i, j).abs();
        }
    }
    let g = |a: &Square, i: isize, j: isize| a.get(i as usize, j as usize);
    let mut nn = n as isize - 1;
    let mut t = 0.0;
    while nn >= 0 {
        let mut its = 0;
        loop {
            // Look for a single small subdiagonal element.
            let mut l = nn;
            while l >= 1 {
                let mut s = g(a, l - 1, l - 1).abs() + g(a, l, l).abs();
                if s == 0.0 {
                    s = anorm;
                }
                if g(a, l, l - 1).abs() <= f64::EPSILON * s {
                    *a.at(l as usize, l as usize - 1) = 0.0;
                    break;
                }
                l -= 1;
            }
            let mut x = g(a, nn, nn);
            if l == nn {
                // One root found.
                wr[nn as usize] = x + t;
                wi[nn as usize] = 0.0;
                nn -= 1;
                break;
            }
            let mut y = g(a, nn - 1, nn - 1);
            let mut w = g(a, nn, nn - 1) * g(a, nn - 1, nn);
            if l == nn - 1 {
                // Two roots found.
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let mut z = q.abs().sqrt();
                x += t;
                let (i0, i1) = (nn as usize - 1, nn as usize);
                if q >= 0.0 {
                    z = p + z.copysign(p);
                    wr[i0] = x + z;
                    wr[i1] = if z != 0.0 { x - w / z } else { x + z };
                    wi[i0] = 0.0;
                    wi[i1] = 0.0;
                } else {
                    wr[i0] = x + p;
                    wr[i1] = x + p;
                    wi[i0] = -z;
                    wi[i1] = z;
                }
                nn -= 2;
                break;
            }
            if its == MAX_ITS {
                return Err(Error::numerical("eigenvalues (Hessenberg QR)", format!("no convergence in {MAX_ITS} iterations")));
            }
            if its == 10 || its == 20 {
                // Exceptional shift.
                t += x;
                for i in 0..=nn {
                    *a.at(i as usize, i as usize) -= x;
                }
                let s = g(a, nn, nn - 1).abs() + g(a, nn - 1, nn - 2).abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            // Form the shift and look for two consecutive small subdiagonal elements.
            let (mut p, mut q, mut r);
            let mut m = nn - 2;
            loop {
                let z = g(a, m, m);
                let rr = x - z;
                let ss = y - z;
                p = (rr * ss - w) / g(a, m + 1, m) + g(a, m, m + 1);
                q = g(a, m + 1, m + 1) - z - rr - ss;
                r = g(a, m + 2, m + 1);
                let s = p.abs() + q.abs() + r.abs();
                p /= s;
                q /= s;
                r /= s;
                if m == l {
                    break;
                }
                let u = g(a, m, m - 1).abs() * (q.abs() + r.abs());
                let v = p.abs() * (g(a, m - 1, m - 1).abs() + z.abs() + g(a, m + 1, m + 1).abs());
                if u <= f64::EPSILON * v {
                    break;
                }
                m -= 1;
            }
            for i in m + 2..=nn {
                *a.at(i as usize, i as usize - 2) = 0.0;
                if i != m + 2 {
                    *a.at(i as usize, i as usize - 3) = 0.0;
                }
            }
            // Double QR step on rows l..nn and columns m..nn.
            let mut k = m;
            while k <= nn - 1 {
                if k != m {
                    p = g(a, k, k - 1);
                    q = g(a, k + 1, k - 1);
                    r = if k != nn - 1 { g(a, k + 2, k - 1) } else { 0.0 };
                    x = p.abs() + q.abs() + r.abs();
                    if x != 0.0 {
                        p /= x;
                        q /= x;
                        r /= x;
                    }
                }
                let s = (p * p + q * q + r * r).sqrt().copysign(p);
                if s != 0.0 {
                    if k == m {
                        if l != m {
                            *a.at(k as usize, k as usize - 1) = -g(a, k, k - 1);
                        }
                    } else {
                        *a.at(k as usize, k as usize - 1) = -s * x;
                    }
                    p += s;
                    x = p / s;
                    y = q / s;
                    let z = r / s;
                    q /= p;
                    r /= p;
                    for j in k..=nn {
                        let mut pp = g(a, k, j) + q * g(a, k + 1, j);
                        if k != nn - 1 {
                            pp += r * g(a, k + 2, j);
                            *a.at(k as usize + 2, j as usize) -= pp * z;
                        }
                        *a.at(k as usize + 1, j as usize) -= pp * y;
                        *a.at(k as usize, j as usize) -= pp * x;
                    }
                    let mmin = if nn < k + 3 { nn } else { k + 3 };
                    for i in l..=mmin {
                        let mut pp = x * g(a, i, k) + y * g(a, i, k + 1);
                        if k != nn - 1 {
                            pp += z * g(a, i, k + 2);
                            *a.at(i as usize, k as usize + 2) -= pp * r;
                        }
                        *a.at(i as usize, k as usize + 1) -= pp * q;
                        *a.at(i as usize, k as usize) -= pp;
                    }
                }
                k += 1;
            }
            if l >= nn - 1 {
                break;
            }
        }
    }
    Ok(wr.into_iter().zip(wi).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sq(n: usize, mut f: impl FnMut(usize, usize) -> f64) -> Square {
        Square::from_row_major(n, (0..n * n).map(|k| f(k / n, k % n)).collect())
    }

    fn sorted(mut e: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
        e.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        e
    }

    #[test]
    fn known_spectra() {
        // Rotation by 90° scaled by 2: ±2i.
        let e = sorted(eigenvalues(&sq(2, |i, j| [[0., -2.], [2., 0.]][i][j])).unwrap());
        assert!(e[0].0.abs() < 1e-15 && (e[0].1 + 2.0).abs() < 1e-15 && (e[1].1 - 2.0).abs() < 1e-15, "{e:?}");
        // Triangular: the diagonal.
        let t = [[0.5, 9.0, 1.0], [0.0, -0.7, 3.0], [0.0, 0.0, 0.2]];
        let e = sorted(eigenvalues(&sq(3, |i, j| t[i][j])).unwrap());
        for (got, want) in e.iter().zip([-0.7, 0.2, 0.5]) {
            assert!((got.0 - want).abs() < 1e-14 && got.1 == 0.0, "{e:?}");
        }
        // Companion matrix of (λ−1)(λ−2)(λ−3)(λ²+1) = λ⁵ − 6λ⁴ + 12λ³ − 12λ² + 11λ − 6.
        let c = [6.0, -12.0, 12.0, -11.0, 6.0];
        let comp = sq(5, |i, j| if i == 0 { c[j] } else if j + 1 == i { 1.0 } else { 0.0 });
        let e = sorted(eigenvalues(&comp).unwrap());
        let want = [(0.0, -1.0), (0.0, 1.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0)];
        for (g, w) in e.iter().zip(want) {
            assert!((g.0 - w.0).abs() < 1e-9 && (g.1 - w.1).abs() < 1e-9, "{e:?}");
        }
        assert_eq!(spectral_radius(&Square::zeros(4)).unwrap(), 0.0);
        assert!(spectral_radius(&sq(2, |_, _| f64::NAN)).is_err());
    }

    #[test]
    fn trace_and_determinant_of_random_matrices() {
        // Σλ = tr A and Πλ = det A (det by Gaussian elimination with partial pivoting).
        let mut rnd = xorshift(1);
        for n in [1, 2, 3, 7, 20, 60] {
            let a = sq(n, |_, _| rnd());
            let e = eigenvalues(&a).unwrap();
            assert_eq!(e.len(), n);
            let tr: f64 = (0..n).map(|i| a.get(i, i)).sum();
            let (sr, si) = e.iter().fold((0.0, 0.0), |s, z| (s.0 + z.0, s.1 + z.1));
            assert!((sr - tr).abs() < 1e-10 * n as f64 && si.abs() < 1e-10, "n {n}: Σλ = {sr}+{si}i, tr = {tr}");
            let (pr, pi) = e.iter().fold((1.0, 0.0), |p: (f64, f64), z| (p.0 * z.0 - p.1 * z.1, p.0 * z.1 + p.1 * z.0));
            let det = determinant(&a);
            assert!((pr - det).abs() < 1e-8 * det.abs().max(1.0) && pi.abs() < 1e-8 * det.abs().max(1.0), "n {n}: Πλ = {pr}+{pi}i, det = {det}");
        }
    }

    #[test]
    fn spectral_radius_agrees_with_gelfand_on_a_sparse_random_matrix() {
        // ρ = lim ‖A^k‖^(1/k), here k = 2^12 by repeated squaring with renormalisation:
        // m ← m² / ‖m²‖, log c ← 2 log c + ln ‖m²‖, so log ‖A^k‖ = log c.
        let mut rnd = xorshift(7);
        let n = 40;
        let a = sq(n, |_, _| {
            let (keep, v) = (rnd(), rnd());
            if keep.abs() < 0.2 { v } else { 0.0 }
        });
        let rho = spectral_radius(&a).unwrap();
        let mut m = a.clone();
        let mut log = 0.0;
        for _ in 0..12 {
            let mut p = Square::zeros(n);
            for i in 0..n {
                for k in 0..n {
                    for j in 0..n {
                        *p.at(i, j) += m.get(i, k) * m.get(k, j);
                    }
                }
            }
            let f = p.as_slice().iter().map(|v| v * v).sum::<f64>().sqrt();
            log = 2.0 * log + f.ln();
            m = Square::from_row_major(n, p.as_slice().iter().map(|v| v / f).collect());
        }
        let gelfand = (log / 4096.0).exp();
        assert!(rho > 0.1 && (gelfand / rho - 1.0).abs() < 5e-3, "Gelfand {gelfand}, QR {rho}");
    }

    fn xorshift(seed: u64) -> impl FnMut() -> f64 {
        let mut state = 0x2545_f491_4f6c_dd1du64 ^ seed;
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    fn determinant(a: &Square) -> f64 {
        let n = a.n();
        let mut m = a.clone();
        let mut det = 1.0;
        for c in 0..n {
            let p = (c..n).max_by(|&i, &j| m.get(i, c).abs().total_cmp(&m.get(j, c).abs())).unwrap();
            if m.get(p, c) == 0.0 {
                return 0.0;
            }
            if p != c {
                for j in 0..n {
                    let (x, y) = (m.get(c, j), m.get(p, j));
                    *m.at(c, j) = y;
                    *m.at(p, j) = x;
                }
                det = -det;
            }
            det *= m.get(c, c);
            for i in c + 1..n {
                let f = m.get(i, c) / m.get(c, c);
                for j in c..n {
                    let v = m.get(c, j);
                    *m.at(i, j) -= f * v;
                }
            }
        }
        det
    }
}
