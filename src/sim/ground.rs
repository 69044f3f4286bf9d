//! The ground as rapier colliders: a plane (box) for flat ground and slopes, a heightfield for
//! rough ground, and friction patches applied per contact through a physics hook
//! (docs/robot.md §6 Terrain).
//!
//! Rough ground height, from the run's seed (sub-stream `ROUGH_STREAM`):
//! ```text
//! h(x, y) = s(r) · a · Σ_{m=1..M} sin(k_m · (x cos θ_m + y sin θ_m) + φ_m),   a = H / (2√M)
//! λ_m = 2π/k_m ~ U[0.1, 0.5] m,  θ_m, φ_m ~ U[0, 2π),  M = 24
//! s(r) = smoothstep((r − 0.3 m) / 0.7 m), r = distance from the start point (level start)
//! ```
//! so that the RMS height is that of a single wave H from trough to crest, H/(2√2).
//!
//! Friction patches: the plane is tiled with squares of `size_m`; tile (i, j) has the friction
//! coefficient μ_ij = lo + (hi − lo)·u_ij, u_ij uniform from a hash of (seed, i, j). A foot
//! touching tile (i, j) gets min(μ_foot, μ_ij) (the same min rule as the uniform ground).
//!
//! Link pairs: the links only *detect* the ground (robot.rs), yet rapier computes a contact
//! manifold for every link whose bounding box overlaps the ground's, which on rough ground means
//! capsule–triangle tests for every heightfield cell under a tibia. [`GroundHooks`] skips a link
//! pair when the link is provably clear of the ground by more than [`LINK_GAP_M`]
//! ([`clear_of`]: every capsule point above the plane, or above the highest heightfield
//! vertex within that distance around it, by more than the gap); rapier then computes no
//! manifold for it. A skipped pair has no contact points (the gap exceeds rapier's prediction
//! distance), links take no impulses (their solver groups are empty), and the diagnostics count
//! only penetrating points, so the physics and the link-contact count are unchanged.

use std::f64::consts::{PI, TAU};

use rand::RngExt;
use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

use super::terrain::Terrain;
use crate::error::{Error, Result};
use crate::validate as check;
use crate::seed::{mix64, rng_sub, Purpose};

/// Sub-stream of `Purpose::Sim` for the rough ground's waves.
pub const ROUGH_STREAM: u64 = 3;
/// Number of plane waves of the rough ground.
pub const ROUGH_WAVES: usize = 24;
/// Wavelength range of the rough ground's waves, m.
pub const ROUGH_WAVELENGTH_M: [f64; 2] = [0.1, 0.5];
/// Heightfield cell size, m (≪ the shortest wavelength, ≈ the foot radius).
pub const ROUGH_CELL_M: f64 = 0.02;
/// Half-width of the rough patch across the walking direction, m.
pub const ROUGH_HALF_WIDTH_M: f64 = 6.0;

/// Friction patches on the ground.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrictionPatches {
    /// Tile side (default 0.5 m, range [0.05, 10] m).
    pub size_m: f64,
    /// Range of the tiles' friction coefficients (default [0.4, 1.0]; estimate: dry to dusty floor).
    pub friction: [f64; 2],
}

impl Default for FrictionPatches {
    fn default() -> Self {
        FrictionPatches { size_m: 0.5, friction: [0.4, 1.0] }
    }
}

impl FrictionPatches {
    /// Check the settings; the error names the field.
    pub fn validate(&self) -> Result<()> {
        check::in_range("friction_patches.size_m", self.size_m, 0.05, 10.0)?;
        let [lo, hi] = self.friction;
        if !(lo.is_finite() && hi.is_finite() && 0.05 <= lo && lo <= hi && hi <= 10.0) {
            return Err(Error::param("friction_patches.friction", format!("[{lo}, {hi}]"), "[lo, hi] with 0.05 ≤ lo ≤ hi ≤ 10"));
        }
        Ok(())
    }

    /// The friction coefficient of the tile under world point (x, y).
    pub fn at(&self, seed: u64, x: f64, y: f64) -> f64 {
        let (i, j) = ((x / self.size_m).floor() as i64, (y / self.size_m).floor() as i64);
        let h = mix64(mix64(mix64(seed ^ 0x46_52_49_43) ^ i as u64) ^ (j as u64).rotate_left(32));
        let u = (h >> 11) as f64 / (1u64 << 53) as f64;
        self.friction[0] + (self.friction[1] - self.friction[0]) * u
    }
}

/// A link pair is skipped when the link is clear of the ground by more than this, m (more than
/// rapier's contact prediction distance, 2 mm at the default length unit).
pub const LINK_GAP_M: f32 = 0.005;

/// Whether every point of the capsule with segment `a`–`b` and radius `r` (world frame) is more
/// than `gap` from `ground`, the collider [`build`] made. Conservative: `false` whenever it
/// cannot tell (a capsule reaching beyond the heightfield, another shape).
pub fn clear_of(ground: &Collider, a: Vec3, b: Vec3, r: f32, gap: f32) -> bool {
    // in the ground's frame: the box's top face is z = half height, the heightfield is y-up
    let to_local = ground.position().inverse();
    let (a, b) = (to_local.transform_point(a), to_local.transform_point(b));
    if let Some(c) = ground.shape().as_cuboid() {
        // a capsule's lowest point over a plane is at one end of its segment
        return a.z.min(b.z) - c.half_extents.z - r > gap;
    }
    let Some(hf) = ground.shape().as_heightfield() else { return false };
    // any ground point within `gap` of the capsule lies over this box, and the surface over a
    // cell never rises above the cell's highest vertex
    let reach = Vec3::splat(r + gap);
    let ((i0, j0), (i1, j1)) = (hf.unclamped_cell_at_point(a.min(b) - reach), hf.unclamped_cell_at_point(a.max(b) + reach));
    let heights = hf.heights();
    if i0 < 0 || j0 < 0 || i1 + 1 >= heights.nrows() as isize || j1 + 1 >= heights.ncols() as isize {
        return false;
    }
    let mut top = f32::NEG_INFINITY;
    for j in j0 as usize..=j1 as usize + 1 {
        for i in i0 as usize..=i1 as usize + 1 {
            top = top.max(heights[(i, j)]);
        }
    }
    a.y.min(b.y) - r - top * hf.scale().y > gap
}

/// The physics hook that applies friction patches and skips link pairs clear of the ground.
pub struct GroundHooks {
    /// The patches and the run's seed, if any.
    pub patches: Option<(FrictionPatches, u64)>,
    /// The feet's friction coefficient.
    pub foot_friction: f64,
    /// The ground collider.
    pub ground: ColliderHandle,
}

impl PhysicsHooks for GroundHooks {
    fn filter_contact_pair(&self, context: &PairFilterContext) -> Option<SolverFlags> {
        let other = if context.collider1 == self.ground { context.collider2 } else { context.collider1 };
        if let (Some(ground), Some(co)) = (context.colliders.get(self.ground), context.colliders.get(other)) {
            if let Some(c) = co.shape().as_capsule() {
                let pose = co.position();
                if clear_of(ground, pose.transform_point(c.segment.a), pose.transform_point(c.segment.b), c.radius, LINK_GAP_M) {
                    return None;
                }
            }
        }
        Some(SolverFlags::default())
    }

    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        let Some((patches, seed)) = self.patches else { return };
        let Some(m) = context.rigid_mut() else { return };
        let Some(c) = m.solver_contacts.first() else { return };
        let p = c.anchor1;
        *m.friction = patches.at(seed, p.x as f64, p.y as f64).min(self.foot_friction) as Real;
    }
}

/// The rough ground's height function (see the module docs).
#[derive(Debug, Clone)]
pub struct RoughSurface {
    amplitude: f64,
    waves: Vec<[f64; 4]>,
}

impl RoughSurface {
    /// Draw the waves for bump height `h` (m) from `seed`.
    pub fn new(h: f64, seed: u64) -> Self {
        let mut r = rng_sub(seed, Purpose::Sim, ROUGH_STREAM);
        let waves = (0..ROUGH_WAVES)
            .map(|_| {
                let k = TAU / r.random_range(ROUGH_WAVELENGTH_M[0]..ROUGH_WAVELENGTH_M[1]);
                let th: f64 = r.random_range(0.0..TAU);
                [k * th.cos(), k * th.sin(), r.random_range(0.0..TAU), 0.0]
            })
            .collect();
        RoughSurface { amplitude: h / (2.0 * (ROUGH_WAVES as f64).sqrt()), waves }
    }

    /// Height at world (x, y), m.
    pub fn height(&self, x: f64, y: f64) -> f64 {
        let rr = x.hypot(y);
        let u = ((rr - 0.3) / 0.7).clamp(0.0, 1.0);
        let s = u * u * (3.0 - 2.0 * u);
        if s == 0.0 {
            return 0.0;
        }
        s * self.amplitude * self.waves.iter().map(|w| (w[0] * x + w[1] * y + w[2]).sin()).sum::<f64>()
    }
}

/// The ground collider for `terrain`, on a fixed body; `length_m` is how far along +x the
/// robot may walk (rough ground only).
pub fn build(world: &mut PhysicsWorld, terrain: Terrain, seed: u64, length_m: f64, friction: f64, groups: (InteractionGroups, InteractionGroups)) -> ColliderHandle {
    let with = |b: ColliderBuilder| {
        b.friction(friction as f32)
            .friction_combine_rule(CoefficientCombineRule::Min)
            .restitution(0.0)
            .collision_groups(groups.0)
            .solver_groups(groups.1)
            .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS | ActiveHooks::FILTER_CONTACT_PAIRS)
    };
    match terrain {
        Terrain::Rough { bump_height_m } => {
            let surface = RoughSurface::new(bump_height_m, seed);
            let (x0, x1) = (-2.0, length_m.max(2.0) + 2.0);
            let nx = ((x1 - x0) / ROUGH_CELL_M).ceil() as usize + 1;
            let ny = (2.0 * ROUGH_HALF_WIDTH_M / ROUGH_CELL_M).ceil() as usize + 1;
            let (sx, sy) = ((nx - 1) as f64 * ROUGH_CELL_M, (ny - 1) as f64 * ROUGH_CELL_M);
            let cx = 0.5 * (x0 + x0 + sx);
            // parry's heightfield is y-up with rows along its z and columns along its x; rotated by
            // +90° about x, its local (x, y, z) is world (x, −z, y) around the centre (cx, 0, 0).
            let mut data: Vec<Real> = vec![0.0; nx * ny];
            for j in 0..nx {
                let x = cx - 0.5 * sx + j as f64 * ROUGH_CELL_M;
                for i in 0..ny {
                    let lz = -0.5 * sy + i as f64 * ROUGH_CELL_M;
                    data[i + j * ny] = surface.height(x, -lz) as Real;
                }
            }
            let heights = rapier3d::parry::utils::Array2::new(ny, nx, data);
            let body = world.insert_body(RigidBodyBuilder::fixed().pose(Pose::from_parts(
                Vec3::new(cx as f32, 0.0, 0.0),
                Rotation::from_axis_angle(Vec3::X, (PI / 2.0) as f32),
            )));
            world.insert_collider(with(ColliderBuilder::heightfield(heights, Vec3::new(sx as f32, 1.0, sy as f32))), Some(body))
        }
        _ => {
            // A thick box whose top face is the plane through the origin.
            let rot = Rotation::from_axis_angle(Vec3::Y, terrain.pitch_about_y() as f32);
            let body = world.insert_body(RigidBodyBuilder::fixed().pose(Pose::from_parts(rot * Vec3::new(0.0, 0.0, -0.5), rot)));
            world.insert_collider(with(ColliderBuilder::cuboid(200.0, 20.0, 0.5)), Some(body))
        }
    }
}

/// The x range and half-width |y| the robot may reach on rough ground of length `length_m`.
pub fn rough_extent(length_m: f64) -> ([f64; 2], f64) {
    ([-2.0, length_m.max(2.0) + 2.0], ROUGH_HALF_WIDTH_M)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// The least of a convex function on [0, 1] (golden-section search, to f32 precision).
    fn convex_min(f: impl Fn(f32) -> f32) -> f32 {
        let g = 0.618_034f32;
        let (mut lo, mut hi) = (0.0f32, 1.0f32);
        for _ in 0..40 {
            let (t1, t2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if f(t1) <= f(t2) {
                hi = t2;
            } else {
                lo = t1;
            }
        }
        f(0.5 * (lo + hi)).min(f(0.0)).min(f(1.0))
    }

    /// The capsule–ground distance computed independently of [`clear_of`]: along the segment,
    /// the distance of its point to a convex piece of the ground (the cuboid, or each heightfield
    /// triangle within 5 cm) is a convex function, minimised by golden-section search with
    /// parry's point projection; the least over the pieces, minus the radius. (parry's own
    /// capsule–triangle `distance` returned 0 for a capsule 6.7 mm above a triangle, and it has
    /// no capsule–heightfield distance.)
    fn distance_to_ground(ground: &Collider, capsule: &Capsule) -> f32 {
        use rapier3d::parry::bounding_volume::Aabb;
        use rapier3d::parry::query::PointQuery;
        let to_local = ground.position().inverse();
        let (a, b) = (to_local.transform_point(capsule.segment.a), to_local.transform_point(capsule.segment.b));
        let along = |shape: &dyn PointQuery| convex_min(|t| {
            let p = a.lerp(b, t);
            (shape.project_local_point(p, true).point - p).length()
        });
        let mut best = f32::INFINITY;
        if let Some(hf) = ground.shape().as_heightfield() {
            let reach = Vec3::splat(capsule.radius + 0.05);
            hf.map_elements_in_local_aabb(&Aabb::new(a.min(b) - reach, a.max(b) + reach), &mut |_, tri| best = best.min(along(tri)));
        } else {
            best = along(ground.shape().as_cuboid().expect("flat ground is a cuboid"));
        }
        best - capsule.radius
    }

    /// Against the capsule–ground distance computed independently (`distance_to_ground`), on
    /// the built colliders (rough ground and a slope): a capsule judged clear is always farther than the gap, and the test is not
    /// vacuous (capsules both clear and in reach occur, and most capsules well clear are judged so).
    #[test]
    fn clear_of_never_skips_a_capsule_within_the_gap() {
        for terrain in [Terrain::ROUGH, Terrain::DOWNHILL] {
            let mut world = PhysicsWorld::new();
            let groups = (InteractionGroups::all(), InteractionGroups::all());
            let h = build(&mut world, terrain, 3, 4.0, 0.8, groups);
            let ground = &world.colliders[h];
            let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(11);
            let (mut clear, mut near, mut well_clear, mut well_clear_seen) = (0, 0, 0, 0);
            for _ in 0..4000 {
                let (x, y) = (r.random_range(-1.5..5.5f32), r.random_range(-0.5..0.5f32));
                let ground_z = match terrain {
                    Terrain::Rough { .. } => 0.0,
                    _ => -x * (terrain.pitch_about_y() as f32).tan(),
                };
                let centre = Vec3::new(x, y, ground_z + r.random_range(-0.01..0.06f32));
                let dir = Vec3::new(r.random_range(-1.0..1.0), r.random_range(-1.0..1.0), r.random_range(-1.0..1.0)).normalize_or(Vec3::Z);
                let half = r.random_range(0.005..0.05f32);
                let radius = r.random_range(0.004..0.015f32);
                let (a, b) = (centre - half * dir, centre + half * dir);
                let capsule = Capsule::new(a, b, radius);
                let d = distance_to_ground(ground, &capsule);
                let judged = clear_of(ground, a, b, radius, LINK_GAP_M);
                if judged {
                    clear += 1;
                    assert!(d > LINK_GAP_M, "{terrain:?}: capsule {a:?}–{b:?} r {radius} judged clear at distance {d}");
                }
                if d <= LINK_GAP_M {
                    near += 1;
                }
                if d > 0.03 {
                    well_clear_seen += 1;
                    well_clear += judged as usize;
                }
            }
            assert!(clear > 400 && near > 400, "{terrain:?}: {clear} clear, {near} within the gap");
            assert!(well_clear as f64 > 0.8 * well_clear_seen as f64, "{terrain:?}: only {well_clear} of {well_clear_seen} capsules 3 cm clear judged clear");
        }
    }

    #[test]
    fn rough_surface_has_the_set_rms_and_a_level_start() {
        let s = RoughSurface::new(0.01, 4);
        let mut sum2 = 0.0;
        let n = 200;
        for i in 0..n {
            for j in 0..n {
                let h = s.height(2.0 + i as f64 * 0.037, -3.0 + j as f64 * 0.031);
                sum2 += h * h;
            }
        }
        let rms = (sum2 / (n * n) as f64).sqrt();
        let expected = 0.01 / (2.0 * 2f64.sqrt());
        assert!((rms / expected - 1.0).abs() < 0.25, "RMS {rms} vs {expected}");
        assert_eq!(s.height(0.1, 0.1), 0.0);
    }

    #[test]
    fn friction_patches_stay_in_range_and_vary() {
        let f = FrictionPatches::default();
        f.validate().unwrap();
        let v: Vec<f64> = (0..400).map(|k| f.at(7, k as f64 * 0.25, -(k as f64) * 0.13)).collect();
        assert!(v.iter().all(|m| (0.4..=1.0).contains(m)));
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        assert!((mean - 0.7).abs() < 0.05, "mean friction {mean}");
        assert_eq!(f.at(7, 0.1, 0.1), f.at(7, 0.4, 0.4), "same tile, same friction");
        assert!(FrictionPatches { friction: [0.9, 0.5], ..f }.validate().unwrap_err().to_string().contains("friction_patches.friction"));
    }
}
