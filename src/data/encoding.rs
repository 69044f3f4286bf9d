//! Input encodings (docs/protocol.md §3). Every model receives the same physical
//! torques and says how it wants them scaled; the scale is fitted on the training torques only.
//!
//! Symmetric encoding of channel c with training scale s_c = max_t |τ_c(t)| (train part):
//!
//! ```text
//! enc_c(τ) = centre + half_range · τ / s_c
//! ```
//!
//! so 0 N·m ↦ `centre` whatever the channel's range. The spiking models use centre 25 pA,
//! half-range 25 pA (training torques span [0, 50] pA, "zero torque = 25 pA", paper §IV); rate
//! models use centre 0, half-range 1 (training torques span [−1, 1]). Test torques beyond the
//! training range map beyond the interval: nothing is clipped. A channel that is constant zero
//! on the training part gets s_c = 1 (so it maps to `centre`).

use std::ops::Range;

use ndarray::{s, Array1, Array2, ArrayView2, Axis};

/// How a model wants its torques scaled.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Encoding {
    /// `centre + half_range · τ / max|τ|`, per channel.
    Symmetric {
        /// Where 0 N·m lands.
        centre: f64,
        /// Where ±max|τ| land, relative to the centre.
        half_range: f64,
    },
}

impl Encoding {
    /// The spiking models' encoding: [0, 50] pA with 0 N·m ↦ 25 pA.
    pub const CURRENT_PA: Encoding = Encoding::Symmetric { centre: 25.0, half_range: 25.0 };
    /// The rate models' encoding: [−1, 1] with 0 N·m ↦ 0.
    pub const UNIT: Encoding = Encoding::Symmetric { centre: 0.0, half_range: 1.0 };

    /// Fit the per-channel scale on training torques (n × channels, N·m).
    pub fn fit(self, train_torques: ArrayView2<f64>) -> FittedEncoding {
        let scale = train_torques.map_axis(Axis(0), |c| {
            let m = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if m > 0.0 && m.is_finite() { m } else { 1.0 }
        });
        FittedEncoding { encoding: self, scale }
    }

    /// Fit on the training rows `train` of a whole torque sequence (n × channels, N·m): the one
    /// place where every caller (trial, spike recording, NEST export) fits its encoding.
    pub fn fit_on(self, torques: ArrayView2<f64>, train: Range<usize>) -> FittedEncoding {
        self.fit(torques.slice(s![train, ..]))
    }
}

/// An encoding with its per-channel scale fitted on training data.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedEncoding {
    /// The encoding.
    pub encoding: Encoding,
    /// Per-channel max |τ| on the training part, N·m.
    pub scale: Array1<f64>,
}

impl FittedEncoding {
    /// Encode physical torques (n × channels, N·m).
    pub fn apply(&self, torques: ArrayView2<f64>) -> Array2<f64> {
        let Encoding::Symmetric { centre, half_range } = self.encoding;
        let mut out = torques.to_owned();
        for mut row in out.rows_mut() {
            for (v, s) in row.iter_mut().zip(self.scale.iter()) {
                *v = centre + half_range * (*v / s);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::array;

    #[test]
    fn zero_torque_maps_to_25_pa_and_range_to_0_50() {
        let train = array![[1.0, -4.0], [-2.0, 2.0], [0.5, 0.0]];
        let f = Encoding::CURRENT_PA.fit(train.view());
        let e = f.apply(array![[0.0, 0.0], [2.0, -4.0], [-2.0, 4.0]].view());
        assert_eq!(e, array![[25.0, 25.0], [50.0, 0.0], [0.0, 50.0]]);
        let u = Encoding::UNIT.fit(train.view()).apply(array![[0.0, 2.0]].view());
        assert_eq!(u, array![[0.0, 0.5]]);
    }

    #[test]
    fn constant_zero_channel_maps_to_centre() {
        let train = array![[0.0], [0.0]];
        let f = Encoding::CURRENT_PA.fit(train.view());
        assert_eq!(f.apply(array![[0.0]].view()), array![[25.0]]);
    }
}
