//! Terrains (docs/robot.md §6 Terrain): flat ground, a constant slope, or rough ground.
//!
//! A slope is made by rotating the ground collider about the world y axis so that world z stays
//! vertical (gravity is −z everywhere). The robot walks along +x. A slope of s degrees
//! (positive = uphill) is the plane z = tan(s)·x through the origin, i.e. the ground rotated by
//! −s about +y: its normal is n = (−sin s, 0, cos s). Downhill is −5°, uphill +5°.
//!
//! Rough ground is level on average with bumps: a heightfield (ground.rs) whose height is a sum
//! of random plane waves drawn from the run's seed, scaled so that the bumps are
//! `bump_height_m` from trough to crest (a single wave of that height has the same RMS).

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
    /// Level rough ground: bumps of `bump_height_m` trough to crest (default 0.01 m).
    Rough { bump_height_m: f64 },
}

impl Terrain {
    /// The paper's downhill terrain (−5°).
    pub const DOWNHILL: Terrain = Terrain::Slope { degrees: -5.0 };
    /// The paper's uphill terrain (+5°).
    pub const UPHILL: Terrain = Terrain::Slope { degrees: 5.0 };

    /// Rough ground with the default 1 cm bumps.
    pub const ROUGH: Terrain = Terrain::Rough { bump_height_m: 0.01 };
    /// Largest bump height accepted, m.
    pub const MAX_BUMP_M: f64 = 0.05;

    /// Parse `flat`, `downhill` (−5°), `uphill` (+5°), `rough` (1 cm bumps), `rough:H` (bumps
    /// of H metres) or a number of degrees (`-7.5`).
    pub fn parse(s: &str) -> Result<Terrain> {
        let lower = s.trim().to_ascii_lowercase();
        if let Some(rest) = lower.strip_prefix("rough") {
            let h = match rest.strip_prefix(':') {
                Some(v) => v.parse::<f64>().map_err(|_| Error::param("terrain", s, "rough:H with H the bump height in metres (e.g. rough:0.01)"))?,
                None if rest.is_empty() => 0.01,
                None => return Err(Error::param("terrain", s, "flat, downhill, uphill, rough, rough:H or a slope in degrees")),
            };
            if !(h.is_finite() && (0.0..=Self::MAX_BUMP_M).contains(&h)) {
                return Err(Error::param("terrain", s, &format!("a bump height in [0, {}] m", Self::MAX_BUMP_M)));
            }
            return Ok(Terrain::Rough { bump_height_m: h });
        }
        let t = match lower.as_str() {
            "flat" => Terrain::Flat,
            "downhill" => Terrain::DOWNHILL,
            "uphill" => Terrain::UPHILL,
            other => {
                let deg: f64 = other
                    .trim_end_matches("deg")
                    .trim_end_matches('°')
                    .parse()
                    .map_err(|_| Error::param("terrain", s, "flat, downhill, uphill, rough, rough:H or a slope in degrees (e.g. -5)"))?;
                if deg == 0.0 { Terrain::Flat } else { Terrain::Slope { degrees: deg } }
            }
        };
        let d = t.degrees();
        if !d.is_finite() || d.abs() > MAX_SLOPE_DEG {
            return Err(Error::param("terrain", s, &format!("a slope within ±{MAX_SLOPE_DEG}°")));
        }
        Ok(t)
    }

    /// Slope in degrees (0 on flat and rough ground), positive uphill.
    pub fn degrees(self) -> f64 {
        match self {
            Terrain::Flat | Terrain::Rough { .. } => 0.0,
            Terrain::Slope { degrees } => degrees,
        }
    }

    /// Bump height trough to crest, m (0 unless rough).
    pub fn bump_height_m(self) -> f64 {
        match self {
            Terrain::Rough { bump_height_m } => bump_height_m,
            _ => 0.0,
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

    /// A short name for file names and the sidecar: `flat`, `slope_-5deg`, `rough_0.01m`.
    pub fn label(self) -> String {
        match self {
            Terrain::Flat => "flat".into(),
            Terrain::Slope { degrees } => format!("slope_{degrees}deg"),
            Terrain::Rough { bump_height_m } => format!("rough_{bump_height_m}m"),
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
        assert_eq!(Terrain::parse("rough").unwrap(), Terrain::ROUGH);
        assert_eq!(Terrain::parse("rough:0.02").unwrap().bump_height_m(), 0.02);
        assert!(Terrain::parse("rough:0.2").unwrap_err().to_string().contains("bump height"));
        assert!(Terrain::parse("roughish").is_err());
    }
}
