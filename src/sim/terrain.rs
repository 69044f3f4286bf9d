//! Terrains: flat ground or a constant slope, made by rotating the ground collider about the
//! world y axis so that world z stays vertical (gravity is −z everywhere; docs/robot.md "Terrain").
//!
//! The robot walks along +x. A slope of s degrees (positive = uphill) is the plane
//! z = tan(s)·x through the origin, i.e. the ground rotated by −s about +y: its normal is
//! n = (−sin s, 0, cos s). Downhill is −5°, uphill +5°.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Steepest slope accepted, degrees.
pub const MAX_SLOPE_DEG: f64 = 30.0;

/// The ground the robot walks on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Terrain {
    /// Level ground.
    Flat,
    /// A constant slope along the walking direction, degrees, positive uphill.
    Slope { degrees: f64 },
}

impl Terrain {
    /// The paper's downhill terrain (−5°).
    pub const DOWNHILL: Terrain = Terrain::Slope { degrees: -5.0 };
    /// The paper's uphill terrain (+5°).
    pub const UPHILL: Terrain = Terrain::Slope { degrees: 5.0 };

    /// Parse `flat`, `downhill` (−5°), `uphill` (+5°) or a number of degrees (`-7.5`).
    pub fn parse(s: &str) -> Result<Terrain> {
        let t = match s.trim().to_ascii_lowercase().as_str() {
            "flat" => Terrain::Flat,
            "downhill" => Terrain::DOWNHILL,
            "uphill" => Terrain::UPHILL,
            other => {
                let deg: f64 = other
                    .trim_end_matches("deg")
                    .trim_end_matches('°')
                    .parse()
                    .map_err(|_| Error::param("terrain", s, "flat, downhill, uphill or a slope in degrees (e.g. -5)"))?;
                if deg == 0.0 { Terrain::Flat } else { Terrain::Slope { degrees: deg } }
            }
        };
        let d = t.degrees();
        if !d.is_finite() || d.abs() > MAX_SLOPE_DEG {
            return Err(Error::param("terrain", s, &format!("a slope within ±{MAX_SLOPE_DEG}°")));
        }
        Ok(t)
    }

    /// Slope in degrees (0 on flat ground), positive uphill.
    pub fn degrees(self) -> f64 {
        match self {
            Terrain::Flat => 0.0,
            Terrain::Slope { degrees } => degrees,
        }
    }

    /// Slope in radians.
    pub fn radians(self) -> f64 {
        self.degrees().to_radians()
    }

    /// Rotation angle of the ground (and of the robot's initial pose) about +y, rad: −slope.
    pub fn pitch_about_y(self) -> f64 {
        -self.radians()
    }

    /// A short name for file names and the sidecar: `flat`, `slope_-5deg`.
    pub fn label(self) -> String {
        match self {
            Terrain::Flat => "flat".into(),
            Terrain::Slope { degrees } => format!("slope_{degrees}deg"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_names_and_degrees() {
        assert_eq!(Terrain::parse("flat").unwrap(), Terrain::Flat);
        assert_eq!(Terrain::parse("Downhill").unwrap().degrees(), -5.0);
        assert_eq!(Terrain::parse("uphill").unwrap().degrees(), 5.0);
        assert_eq!(Terrain::parse("-7.5").unwrap().degrees(), -7.5);
        assert_eq!(Terrain::parse("0").unwrap(), Terrain::Flat);
        assert!(Terrain::parse("hill").unwrap_err().to_string().contains("terrain"));
        assert!(Terrain::parse("45").is_err());
    }
}
