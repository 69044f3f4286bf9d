//! Per-leg min–max target scaling fitted on the training part (docs/protocol.md §4):
//! y' = (y − min_train) / (max_train − min_train), so training GRFs span [0, 1] and every metric
//! is in those units. A leg whose training GRF is constant gets span 1.

use ndarray::{Array1, Array2, ArrayView2, Axis};

/// Fitted per-column min–max scaler.
#[derive(Debug, Clone, PartialEq)]
pub struct MinMax {
    /// Column minima on the training part.
    pub min: Array1<f64>,
    /// Column spans (max − min) on the training part, 1 where constant.
    pub span: Array1<f64>,
}

impl MinMax {
    /// Fit on training values (n × columns).
    pub fn fit(train: ArrayView2<f64>) -> MinMax {
        let min = train.map_axis(Axis(0), |c| c.iter().cloned().fold(f64::INFINITY, f64::min));
        let max = train.map_axis(Axis(0), |c| c.iter().cloned().fold(f64::NEG_INFINITY, f64::max));
        let span = (&max - &min).mapv(|s| if s > 0.0 && s.is_finite() { s } else { 1.0 });
        MinMax { min, span }
    }

    /// Scale values to the training [0, 1] range.
    pub fn apply(&self, y: ArrayView2<f64>) -> Array2<f64> {
        (&y - &self.min) / &self.span
    }

    /// Back to physical units.
    pub fn invert(&self, y: ArrayView2<f64>) -> Array2<f64> {
        &y * &self.span + &self.min
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::array;

    #[test]
    fn train_spans_unit_interval_and_inverts() {
        let tr = array![[0.0, 10.0], [5.0, 10.0], [10.0, 10.0]];
        let m = MinMax::fit(tr.view());
        assert_eq!(m.apply(array![[5.0, 10.0], [20.0, 11.0]].view()), array![[0.5, 0.0], [2.0, 1.0]]);
        let y = array![[3.0, 7.0]];
        assert_eq!(m.invert(m.apply(y.view()).view()), y);
    }
}
