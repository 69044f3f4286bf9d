//! Test inputs and comparisons shared by the reservoir tests.

use ndarray::Array2;
use rand::{RngExt, SeedableRng};
use resbench::data::encoding::Encoding;
use resbench::reservoir::Reservoir;

/// `n` rows of inputs in the model's encoded range: centre ± `reach` · half_range, uniform, from
/// `seed` (`reach` > 1 goes a little beyond the range, as test torques may).
pub fn encoded_inputs(model: &dyn Reservoir, n: usize, seed: u64, reach: f64) -> Array2<f64> {
    let Encoding::Symmetric { centre, half_range } = model.encoding();
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    Array2::from_shape_fn((n, model.input_dim()), |_| centre + half_range * r.random_range(-reach..reach))
}

/// The bit patterns of every entry, for bit-for-bit comparisons with a readable diff.
pub fn bits(a: &Array2<f64>) -> Vec<u64> {
    a.iter().map(|v| v.to_bits()).collect()
}
