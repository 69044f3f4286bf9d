//! Random parameters (docs/nest-semantics.md §1.7), drawn per connection:
//!
//! * [`Dist::Redraw`]: NEST 3 `redraw(normal(mean, std), min, max)`: draw again while v < min or
//!   v > max (closed interval), error after 1000 redraws. ±∞ bounds are allowed (one-sided).
//! * [`Dist::Uniform`]: `uniform(min, max)` = min + (max − min)·U[0, 1), i.e. [min, max).
//! * [`Dist::Normal`]: unclipped normal.
//! * [`Dist::Const`].

use rand::{Rng, RngExt};
use rand_distr::{Distribution, StandardNormal};

use crate::error::{Error, Result};

/// Number of redraws after which NEST gives up.
pub const MAX_REDRAWS: usize = 1000;

/// A parameter distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dist {
    /// Always this value.
    Const(f64),
    /// [min, max).
    Uniform { min: f64, max: f64 },
    /// N(mean, std), unclipped.
    Normal { mean: f64, std: f64 },
    /// N(mean, std) redrawn into [min, max].
    Redraw { mean: f64, std: f64, min: f64, max: f64 },
}

impl Dist {
    /// Check the distribution's own parameters; `name` is used in errors.
    pub fn validate(&self, name: &str) -> Result<()> {
        let bad = |what: &str| Err(Error::param(name, format!("{self:?}"), what));
        match *self {
            Dist::Const(v) if !v.is_finite() => bad("a finite constant"),
            Dist::Uniform { min, max } if !(min.is_finite() && max.is_finite() && min <= max) => {
                bad("finite bounds with min ≤ max")
            }
            Dist::Normal { mean, std } if !(mean.is_finite() && std.is_finite() && std >= 0.0) => {
                bad("a finite mean and std ≥ 0")
            }
            Dist::Redraw { mean, std, min, max } => {
                if !(mean.is_finite() && std.is_finite() && std >= 0.0 && !min.is_nan() && !max.is_nan() && min <= max) {
                    return bad("a finite mean, std ≥ 0 and bounds min ≤ max");
                }
                // Reject bounds so far out that 1000 redraws almost surely fail.
                let z = |b: f64| if std > 0.0 { (b - mean) / std } else { (b - mean).signum() * f64::INFINITY };
                if z(max) < -4.0 || z(min) > 4.0 || (std == 0.0 && (mean < min || mean > max)) {
                    return bad("bounds that contain a reasonable part of the normal (within 4 std of the mean)");
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// One draw.
    #[inline]
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R, name: &str) -> Result<f64> {
        match *self {
            Dist::Const(v) => Ok(v),
            Dist::Uniform { min, max } => {
                let u: f64 = rng.random();
                Ok(min + (max - min) * u)
            }
            Dist::Normal { mean, std } => {
                let z: f64 = StandardNormal.sample(rng);
                Ok(mean + std * z)
            }
            Dist::Redraw { mean, std, min, max } => {
                for _ in 0..MAX_REDRAWS {
                    let z: f64 = StandardNormal.sample(rng);
                    let v = mean + std * z;
                    if !(v < min || v > max) {
                        return Ok(v);
                    }
                }
                Err(Error::param(name, format!("{self:?}"), "a redraw that succeeds within 1000 draws"))
            }
        }
    }
}
