//! Cholesky factorisation A = L Lᵀ of a symmetric positive-definite matrix and its solve: a thin
//! wrapper of `nalgebra::Cholesky` (left-looking column updates, then the two triangular solves;
//! generic code with no run-time CPU dispatch, and no matrix–matrix product, so no
//! `matrixmultiply` kernel, is involved).

use nalgebra::DMatrix;

use super::Square;

/// The factor of A = L Lᵀ.
#[derive(Debug, Clone)]
pub struct Cholesky {
    chol: nalgebra::Cholesky<f64, nalgebra::Dyn>,
}

impl Cholesky {
    /// Factorise A (symmetric; only its lower triangle is read). `None` when A holds NaN/∞ or is
    /// not numerically positive definite (a pivot that is not positive, or a non-finite factor).
    pub fn factor(a: &Square) -> Option<Cholesky> {
        if a.as_slice().iter().any(|v| !v.is_finite()) {
            return None;
        }
        let chol = nalgebra::Cholesky::new(DMatrix::from_row_slice(a.n(), a.n(), a.as_slice()))?;
        let l = chol.l_dirty();
        (0..a.n()).all(|j| l[(j, j)] > 0.0 && l.column(j).iter().all(|v| v.is_finite())).then_some(Cholesky { chol })
    }

    /// The lower factor L, row-major.
    pub fn l(&self) -> Square {
        let l = self.chol.l();
        let n = l.nrows();
        Square::from_row_major(n, (0..n * n).map(|k| l[(k / n, k % n)]).collect())
    }

    /// Solve A X = B in place for B (m × q, row-major).
    pub fn solve_in_place(&self, b: &mut [f64], q: usize) {
        let m = self.chol.l_dirty().nrows();
        assert_eq!(b.len(), m * q, "Cholesky::solve: right-hand side of {} entries, expected {m} × {q}", b.len());
        let mut x = DMatrix::from_row_slice(m, q, b);
        self.chol.solve_mut(&mut x);
        for i in 0..m {
            for o in 0..q {
                b[i * q + o] = x[(i, o)];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factor_and_solve_a_known_system() {
        // A = L Lᵀ with L = [[2, 0, 0], [1, 3, 0], [-1, 0.5, 1]].
        let a = Square::from_row_major(3, vec![4., 2., -2., 2., 10., 0.5, -2., 0.5, 2.25]);
        let c = Cholesky::factor(&a).unwrap();
        for (got, want) in c.l().as_slice().iter().zip([2., 0., 0., 1., 3., 0., -1., 0.5, 1.]) {
            assert!((got - want).abs() < 1e-15, "{:?}", c.l());
        }
        // x = [1, -2, 3] → b = A x.
        let mut b = vec![4. - 4. - 6., 2. - 20. + 1.5, -2. - 1. + 6.75];
        c.solve_in_place(&mut b, 1);
        for (got, want) in b.iter().zip([1., -2., 3.]) {
            assert!((got - want).abs() < 1e-14, "{b:?}");
        }
    }

    #[test]
    fn indefinite_and_singular_matrices_are_refused() {
        assert!(Cholesky::factor(&Square::from_row_major(2, vec![1., 2., 2., 1.])).is_none());
        assert!(Cholesky::factor(&Square::from_row_major(2, vec![1., 1., 1., 1.])).is_none());
        assert!(Cholesky::factor(&Square::from_row_major(1, vec![f64::NAN])).is_none());
    }
}
