//! Sagittal-plane leg kinematics (hip2 + knee), used by the gait to turn foot trajectories into
//! joint targets.
//!
//! In the plane of a leg (x forward, z up, both in the trunk frame, origin at hip2) a segment at
//! angle φ (rotation about +y from straight down) points along d(φ) = (−sin φ, −cos φ). In the
//! nominal pose (robot.rs) the femur is at φ₁ = −α (knee ahead of hip2) and the tibia at
//! φ₂ = +β with L₁ sin α = L₂ sin β, so the foot is straight below hip2 at depth
//! h = L₁ cos α + L₂ cos β. The joints add up: φ₁ = −α + q₂, φ₂ = β + q₂ + q₃, so that
//! (q₂, q₃) = (0, 0) is the nominal pose, +q₂ swings the foot backwards and +q₃ bends the knee.
//!
//! Forward: p = L₁ d(φ₁) + L₂ d(φ₂). Inverse (knee forward): with p = r d(ψ),
//! δ₁ = acos((L₁² + r² − L₂²) / 2L₁r), δ₂ = acos((L₂² + r² − L₁²) / 2L₂r),
//! φ₁ = ψ − δ₁, φ₂ = ψ + δ₂. Out-of-reach targets are clamped to r ∈ [|L₁ − L₂| + ε, L₁ + L₂ − ε].

use super::params::SimParams;

/// Reach margin kept from full extension / full fold, m.
const REACH_MARGIN_M: f64 = 1e-3;

/// The sagittal geometry of one leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegGeometry {
    /// Femur length L₁, m.
    pub l1: f64,
    /// Tibia length L₂, m.
    pub l2: f64,
    /// Nominal femur angle α from the vertical, rad.
    pub alpha: f64,
    /// Nominal tibia angle β from the vertical, rad.
    pub beta: f64,
}

impl LegGeometry {
    /// The geometry of `p` (validated parameters).
    pub fn new(p: &SimParams) -> Self {
        let alpha = p.nominal_femur_angle_rad;
        let beta = (p.femur_m * alpha.sin() / p.tibia_m).asin();
        LegGeometry { l1: p.femur_m, l2: p.tibia_m, alpha, beta }
    }

    /// Nominal depth of the foot centre below hip2, m.
    pub fn depth(&self) -> f64 {
        self.l1 * self.alpha.cos() + self.l2 * self.beta.cos()
    }

    /// Foot position (x, z) relative to hip2 for joint offsets (q₂, q₃).
    pub fn forward(&self, q2: f64, q3: f64) -> (f64, f64) {
        let f1 = -self.alpha + q2;
        let f2 = self.beta + q2 + q3;
        (-self.l1 * f1.sin() - self.l2 * f2.sin(), -self.l1 * f1.cos() - self.l2 * f2.cos())
    }

    /// Joint offsets (q₂, q₃) that put the foot at (x, z) relative to hip2 (knee forward).
    pub fn inverse(&self, x: f64, z: f64) -> (f64, f64) {
        let lo = (self.l1 - self.l2).abs() + REACH_MARGIN_M;
        let hi = self.l1 + self.l2 - REACH_MARGIN_M;
        let r = x.hypot(z).clamp(lo, hi);
        let psi = (-x).atan2(-z);
        let acos = |c: f64| c.clamp(-1.0, 1.0).acos();
        let d1 = acos((self.l1 * self.l1 + r * r - self.l2 * self.l2) / (2.0 * self.l1 * r));
        let d2 = acos((self.l2 * self.l2 + r * r - self.l1 * self.l1) / (2.0 * self.l2 * r));
        let q2 = psi - d1 + self.alpha;
        let q3 = psi + d2 - self.beta - q2;
        (q2, q3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nominal_pose_and_round_trip() {
        let g = LegGeometry::new(&SimParams::default());
        let (x, z) = g.forward(0.0, 0.0);
        assert!(x.abs() < 1e-12 && (z + g.depth()).abs() < 1e-12, "nominal foot straight below hip2: {x}, {z}");
        let (q2, q3) = g.inverse(0.0, -g.depth());
        assert!(q2.abs() < 1e-9 && q3.abs() < 1e-9);
        // +q2 moves the foot back, +q3 (knee bend) lifts it.
        assert!(g.forward(0.1, 0.0).0 < 0.0);
        assert!(g.forward(0.0, 0.1).1 > -g.depth());
        for (x, z) in [(0.03, -0.14), (-0.03, -0.15), (0.0, -0.12), (0.02, -0.13)] {
            let (q2, q3) = g.inverse(x, z);
            let (fx, fz) = g.forward(q2, q3);
            assert!((fx - x).abs() < 1e-9 && (fz - z).abs() < 1e-9, "({x}, {z}) → ({fx}, {fz})");
        }
    }
}
