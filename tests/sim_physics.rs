//! Physics sanity of the dataset generator (short runs, release): upright walking, trot
//! pattern, force balance, static readout checks against an independent statics computation,
//! and determinism. Run with `cargo test --release --test sim_physics`.

use std::sync::OnceLock;

use resbench::data::{csv, Dataset};
use resbench::sim::{generate_with_diagnostics, Diagnostics, SimConfig, Terrain};

fn flat_run() -> &'static (SimConfig, Dataset, Diagnostics) {
    static RUN: OnceLock<(SimConfig, Dataset, Diagnostics)> = OnceLock::new();
    RUN.get_or_init(|| {
        let cfg = SimConfig::new(Terrain::Flat, 300, 3); // 15 s recorded
        let (ds, d) = generate_with_diagnostics(&cfg, |_| {}).unwrap();
        (cfg, ds, d)
    })
}

fn standing(terrain: Terrain) -> (SimConfig, Dataset, Diagnostics) {
    // Read at rest: 0.5 s after the 3 s warm-up on flat ground; on a slope the robot settles
    // (the feet creep into place) for 3 s more. Later, on flat ground, internal friction
    // slowly builds up until a foot slips, and a slipping foot's friction readout is not static.
    let n = if terrain == Terrain::Flat { 10 } else { 60 };
    let mut cfg = SimConfig::new(terrain, n, 1);
    cfg.params.target_speed_m_s = 0.0;
    cfg.params.swing_height_m = 0.0;
    let (ds, d) = generate_with_diagnostics(&cfg, |_| {}).unwrap();
    (cfg, ds, d)
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

fn col(ds: &Dataset, l: usize) -> Vec<f64> {
    ds.grf.column(l).to_vec()
}

/// Samples covering a whole number of gait cycles.
fn whole_cycles(cfg: &SimConfig, n: usize) -> usize {
    let per_cycle = 1.0 / (cfg.params.gait_frequency_hz * cfg.params.sample_period_s);
    ((n as f64 / per_cycle).floor() * per_cycle).round() as usize
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[test]
fn upright_and_walking_on_flat_ground() {
    let (cfg, _, d) = flat_run();
    for (k, r) in d.trunk_rpy.iter().enumerate() {
        assert!(r[0].abs() < 15f64.to_radians() && r[1].abs() < 15f64.to_radians(), "sample {k}: roll/pitch {r:?}");
    }
    let h0 = resbench::sim::robot::nominal_height(&cfg.params);
    for p in &d.trunk_pos {
        assert!((h0 - 0.03..=h0 + 0.02).contains(&p[2]), "trunk height {} outside [{}, {}]", p[2], h0 - 0.03, h0 + 0.02);
    }
    let (a, b) = (d.trunk_pos[0], d.trunk_pos[d.trunk_pos.len() - 1]);
    let v = (b[0] - a[0]) / ((d.trunk_pos.len() - 1) as f64 * cfg.params.sample_period_s);
    let target = cfg.params.target_speed_m_s;
    assert!(v > 0.5 * target && v < 1.5 * target, "forward speed {v} m/s, set {target} m/s");
    assert_eq!(d.link_contact_steps, 0, "only the feet may touch the ground");
}

#[test]
fn trot_pattern() {
    let (_, ds, d) = flat_run();
    let g: Vec<Vec<f64>> = (0..4).map(|l| col(ds, l)).collect();
    // FR 0, HR 1, FL 2, HL 3: diagonal partners FR–HL and FL–HR, lateral neighbours FR–FL, HR–HL.
    for (a, b) in [(0, 3), (2, 1)] {
        let r = pearson(&g[a], &g[b]);
        assert!(r > 0.5, "diagonal legs {a},{b}: r = {r}");
    }
    for (a, b) in [(0, 2), (1, 3)] {
        let r = pearson(&g[a], &g[b]);
        assert!(r < 0.0, "lateral neighbours {a},{b}: r = {r}");
    }
    let threshold = 0.1 * d.mass_kg * d.gravity / 2.0;
    for (l, c) in g.iter().enumerate() {
        let stance = c.iter().filter(|v| **v > threshold).count() as f64 / c.len() as f64;
        assert!((0.35..=0.8).contains(&stance), "leg {l}: stance fraction {stance}");
    }
}

#[test]
fn vertical_forces_balance_weight_and_torques_within_servo_limit() {
    let (cfg, ds, d) = flat_run();
    let n = whole_cycles(cfg, ds.len());
    let mean: f64 = (0..n).map(|i| ds.grf.row(i).sum()).sum::<f64>() / n as f64;
    let mg = d.mass_kg * d.gravity;
    assert!((mean / mg - 1.0).abs() < 0.03, "mean total vertical GRF {mean} N vs m·g {mg} N");
    let tmax = ds.torques.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    assert!(tmax <= cfg.params.servo_max_torque_nm + 1e-6, "max |torque| {tmax}");
    assert!(tmax > 0.2, "torques are read at all: max {tmax}");
}

#[test]
fn standing_still_grfs_balance_gravity() {
    for terrain in [Terrain::Flat, Terrain::DOWNHILL] {
        let (_, ds, d) = standing(terrain);
        let g = d.gravity;
        // GRFs: the four vertical forces carry the whole robot, and each matches the foot's contact.
        let total: f64 = ds.grf.row(ds.len() - 1).sum();
        assert!((total / (d.mass_kg * g) - 1.0).abs() < 0.03, "{terrain:?}: ΣGRF {total} vs m·g");
        // The horizontal (friction) forces of a robot at rest cancel.
        for axis in 0..2 {
            let sum: f64 = d.snapshot.iter().map(|s| s.foot_force[axis]).sum();
            // 2 % of m·g: the friction part of the readout is the last sub-step's impulse × substeps.
            assert!(sum.abs() < 0.02 * d.mass_kg * g, "{terrain:?}: Σ horizontal force[{axis}] = {sum} N");
        }
        for (l, s) in d.snapshot.iter().enumerate() {
            if terrain == Terrain::Flat {
                // On flat ground friction is horizontal: the GRF readout is the contact normal force.
                let (grf, normal) = (s.foot_force[2], s.contact_normal_force[2]);
                assert!((grf - normal).abs() < 1e-3 + 1e-3 * normal, "leg {l}: GRF {grf} vs contact normal {normal}");
            }
        }
        if terrain == Terrain::DOWNHILL {
            let r = ds.grf.row(ds.len() - 1);
            assert!(r[0] + r[2] > 1.2 * (r[1] + r[3]), "downhill: the front (downhill) legs carry more: {r}");
        }
    }
}

#[test]
fn standing_still_torques_match_statics() {
    for terrain in [Terrain::Flat, Terrain::DOWNHILL] {
        // (the GRF balance of the same standing runs is `standing_still_grfs_balance_gravity`)
        let (_, _, d) = standing(terrain);
        let g = d.gravity;
        for (l, s) in d.snapshot.iter().enumerate() {
            // Statics of everything distal to each joint: gravity on the links (the tibia's includes
            // the foot) and the ground's force at the contact point.
            for j in 0..3 {
                let p = s.joint_point[j];
                let mut m = cross(sub(s.contact_point, p), s.foot_force);
                for i in j..3 {
                    let w = cross(sub(s.link_com[i], p), [0.0, 0.0, -s.link_mass[i] * g]);
                    m = [m[0] + w[0], m[1] + w[1], m[2] + w[2]];
                }
                let expected = -dot(s.joint_axis[j], m);
                let got = s.torque[j];
                assert!((got - expected).abs() < 0.01 + 0.03 * expected.abs(), "{terrain:?} leg {l} joint {j}: torque {got} vs statics {expected}");
            }
        }
    }
}

#[test]
fn same_seed_gives_identical_csv() {
    let mut cfg = SimConfig::new(Terrain::Flat, 40, 9);
    cfg.conditions.torque_noise_pct = 2.0;
    let a = csv::to_csv_bytes(&generate_with_diagnostics(&cfg, |_| {}).unwrap().0).unwrap();
    let b = csv::to_csv_bytes(&generate_with_diagnostics(&cfg, |_| {}).unwrap().0).unwrap();
    assert!(a == b, "same seed, different bytes");
    cfg.seed = 10;
    let c = csv::to_csv_bytes(&generate_with_diagnostics(&cfg, |_| {}).unwrap().0).unwrap();
    assert!(a != c, "the seed reaches the torque noise");
}

#[test]
fn walking_on_slopes_stays_upright_and_loads_the_downhill_legs() {
    for terrain in [Terrain::DOWNHILL, Terrain::UPHILL] {
        let cfg = SimConfig::new(terrain, 300, 3);
        let (ds, d) = generate_with_diagnostics(&cfg, |_| {}).unwrap();
        assert_eq!(d.link_contact_steps, 0, "{terrain:?}: fell");
        // Upright relative to the slope (the trunk starts square to it: pitch = −slope).
        let slope = terrain.radians();
        for (k, r) in d.trunk_rpy.iter().enumerate() {
            assert!(r[0].abs() < 15f64.to_radians() && (r[1] + slope).abs() < 15f64.to_radians(), "{terrain:?} sample {k}: roll/pitch {r:?}");
        }
        // Walking up or down the slope at about the set speed.
        let (a, b) = (d.trunk_pos[0], d.trunk_pos[d.trunk_pos.len() - 1]);
        let along = (b[0] - a[0]) * slope.cos() + (b[2] - a[2]) * slope.sin();
        let v = along / ((d.trunk_pos.len() - 1) as f64 * cfg.params.sample_period_s);
        assert!(v > 0.5 * cfg.params.target_speed_m_s && v < 1.5 * cfg.params.target_speed_m_s, "{terrain:?}: speed {v} m/s");
        let n = whole_cycles(&cfg, ds.len());
        let mean: f64 = (0..n).map(|i| ds.grf.row(i).sum()).sum::<f64>() / n as f64;
        assert!((mean / (d.mass_kg * d.gravity) - 1.0).abs() < 0.03);
        let front: f64 = (0..n).map(|i| ds.grf[[i, 0]] + ds.grf[[i, 2]]).sum();
        let hind: f64 = (0..n).map(|i| ds.grf[[i, 1]] + ds.grf[[i, 3]]).sum();
        assert!(if terrain.degrees() < 0.0 { front > hind } else { hind > front });
    }
}
