//! Range checks for validated parameters (linfa's param guard style), used by every layer that
//! turns user values into validated params: `reservoir` (`XParams::validate`), `snn`, `sim` and
//! `readout`. Each error names the parameter, the value and the accepted range.

use crate::error::{Error, Result};

/// `lo ≤ v ≤ hi`.
pub fn in_range(name: &str, v: f64, lo: f64, hi: f64) -> Result<()> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(Error::param(name, v, &format!("a number in [{lo}, {hi}]")))
    }
}

/// `v > 0` and finite.
pub fn positive(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::param(name, v, "a finite number > 0"))
    }
}

/// `v ≥ 0` and finite.
pub fn non_negative(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::param(name, v, "a finite number ≥ 0"))
    }
}

/// `lo ≤ v ≤ hi` for counts.
pub fn count(name: &str, v: usize, lo: usize, hi: usize) -> Result<()> {
    if v >= lo && v <= hi {
        Ok(())
    } else {
        Err(Error::param(name, v, &format!("an integer in [{lo}, {hi}]")))
    }
}
