//! Explicit seeds: one independent random stream per purpose, derived from one master seed, so
//! that changing how many numbers one purpose draws never shifts another's.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// What a random stream is used for. Each purpose gets its own stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Purpose {
    /// Reservoir weights, connectivity, delays.
    Weights,
    /// Poisson noise in spiking models.
    Noise,
    /// Simulator randomness (sensor noise, speed changes).
    Sim,
    /// Fault placement, where random.
    Fault,
    /// Hyperparameter search trajectories.
    Search,
    /// Probe inputs of the reservoir diagnostics.
    Diagnostics,
}

impl Purpose {
    fn tag(self) -> u64 {
        match self {
            Purpose::Weights => 0x57_45_49_47_48_54_53,
            Purpose::Noise => 0x4e_4f_49_53_45,
            Purpose::Sim => 0x53_49_4d,
            Purpose::Fault => 0x46_41_55_4c_54,
            Purpose::Search => 0x53_45_41_52_43_48,
            Purpose::Diagnostics => 0x44_49_41_47_4e_4f_53_45,
        }
    }
}

/// SplitMix64 finaliser: a bijective mix of 64 bits.
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The random stream for `purpose` under master seed `seed`.
pub fn rng(seed: u64, purpose: Purpose) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(mix64(seed ^ mix64(purpose.tag())))
}

/// A sub-stream of a purpose, e.g. one per trial or per population: `rng_sub(seed, p, k)`.
pub fn rng_sub(seed: u64, purpose: Purpose, sub: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(mix64(mix64(seed ^ mix64(purpose.tag())) ^ mix64(sub.wrapping_add(1))))
}
