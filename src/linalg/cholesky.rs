//! Cholesky factorisation A = L Lᵀ of a symmetric positive-definite matrix and the two
//! triangular solves, in the order of the textbook (Golub & Van Loan, Algorithm 4.2.1, the
//! "dot product" form): l_jj = √(a_jj − Σ_{k<j} l_jk²), l_ij = (a_ij − Σ_{k<j} l_ik l_jk) / l_jj,
//! each sum with k ascending.

use super::Square;

/// The lower factor L of A = L Lᵀ.
#[derive(Debug, Clone)]
pub struct Cholesky {
    l: Square,
}

impl Cholesky {
    /// Factorise A (symmetric; only its lower triangle is read). `None` when a pivot is not
    /// positive and finite, i.e. A is not numerically positive definite.
    pub fn factor(a: &Square) -> Option<Cholesky> {
        let n = a.n();
        let mut l = Square::zeros(n);
        for j in 0..n {
            let lj = l.row(j)[..j].to_vec();
            let d = a.get(j, j) - dot(&lj, &lj);
            if !(d > 0.0 && d.is_finite()) {
                return None;
            }
            let ljj = d.sqrt();
            *l.at(j, j) = ljj;
            for i in j + 1..n {
                let v = (a.get(i, j) - dot(&l.row(i)[..j], &lj)) / ljj;
                *l.at(i, j) = v;
            }
        }
        Some(Cholesky { l })
    }

    /// Solve A x = b in place (forward then backward substitution).
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let n = self.l.n();
        assert_eq!(b.len(), n, "Cholesky::solve: right-hand side of length {}, expected {n}", b.len());
        for i in 0..n {
            let s = b[i] - dot(&self.l.row(i)[..i], &b[..i]);
            b[i] = s / self.l.get(i, i);
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for k in i + 1..n {
                s -= self.l.get(k, i) * b[k];
            }
            b[i] = s / self.l.get(i, i);
        }
    }
}

/// Σ a_k b_k, k ascending.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut s = 0.0;
    for (x, y) in a.iter().zip(b) {
        s += x * y;
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factor_and_solve_a_known_system() {
        // A = L Lᵀ with L = [[2, 0, 0], [1, 3, 0], [-1, 0.5, 1]].
        let a = Square::from_row_major(3, vec![4., 2., -2., 2., 10., 0.5, -2., 0.5, 2.25]);
        let c = Cholesky::factor(&a).unwrap();
        assert_eq!(c.l.as_slice(), &[2., 0., 0., 1., 3., 0., -1., 0.5, 1.]);
        // x = [1, -2, 3] → b = A x.
        let mut b = vec![4. - 4. - 6., 2. - 20. + 1.5, -2. - 1. + 6.75];
        c.solve_in_place(&mut b);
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
