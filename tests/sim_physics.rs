//! Physics sanity of the dataset generator (short runs, release): upright walking, trot
//! pattern, force balance, static readout checks against an independent statics computation,
//! the downhill trot, rough ground under a command schedule, determinism, and the same sanity
//! checks on every committed dataset (from its CSV and sidecar, no simulation).
//! Run with `cargo test --release --test sim_physics`.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use resbench::data::{csv, Dataset};
use resbench::sim::disturbances::Disturbances;
use resbench::sim::{generate_with_diagnostics, CommandParams, Diagnostics, SimConfig, Terrain};

type Run = (SimConfig, Dataset, Diagnostics);

fn run(terrain: Terrain, samples: usize, seed: u64) -> Run {
    let cfg = SimConfig::new(terrain, samples, seed);
    let (ds, d) = generate_with_diagnostics(&cfg, |_| {}).unwrap();
    (cfg, ds, d)
}

fn flat_run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| run(Terrain::Flat, 300, 3)) // 15 s recorded
}

fn slope_run(downhill: bool) -> &'static Run {
    static DOWN: OnceLock<Run> = OnceLock::new();
    static UP: OnceLock<Run> = OnceLock::new();
    if downhill {
        DOWN.get_or_init(|| run(Terrain::DOWNHILL, 300, 3))
    } else {
        UP.get_or_init(|| run(Terrain::UPHILL, 300, 3))
    }
}

fn standing(terrain: Terrain) -> Run {
    // Read at rest, 1 s after the 3 s warm-up (the gait never starts: speed and swing height 0).
    let mut cfg = SimConfig::new(terrain, 20, 1);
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

/// Diagonal (FR–HL, FL–HR) and lateral (FR–FL, HR–HL) GRF correlations and stance fractions.
fn trot_stats(g: &[Vec<f64>], weight_n: f64) -> ([f64; 2], [f64; 2], [f64; 4]) {
    let diag = [pearson(&g[0], &g[3]), pearson(&g[2], &g[1])];
    let lat = [pearson(&g[0], &g[2]), pearson(&g[1], &g[3])];
    let threshold = 0.1 * weight_n / 2.0;
    let stance = core::array::from_fn(|l| g[l].iter().filter(|v| **v > threshold).count() as f64 / g[l].len() as f64);
    (diag, lat, stance)
}

/// Largest minus smallest of the four stance fractions.
fn spread(stance: &[f64; 4]) -> f64 {
    let (lo, hi) = stance.iter().fold((f64::MAX, f64::MIN), |(a, b), s| (a.min(*s), b.max(*s)));
    hi - lo
}

fn grf_columns(ds: &Dataset) -> Vec<Vec<f64>> {
    (0..4).map(|l| ds.grf.column(l).to_vec()).collect()
}

fn assert_trot(name: &str, g: &[Vec<f64>], weight_n: f64) {
    let (diag, lat, stance) = trot_stats(g, weight_n);
    // in phase (> 0.35: the lowest on the committed datasets is FR–HL of the paper's uphill set,
    // 0.41 — the 50 ms means of a rigid foot's raw contact force carry the touch-down impulses,
    // docs/robot.md §8 — and 0.49 on the realistic ones, realistic_uphill_run1 under the command
    // schedule), while the lateral pairs stay in anti-phase
    assert!(diag.iter().all(|r| *r > 0.35), "{name}: diagonal GRF correlations {diag:?}");
    assert!(lat.iter().all(|r| *r < 0.0), "{name}: lateral GRF correlations {lat:?}");
    assert!(stance.iter().all(|s| (0.35..=0.85).contains(s)), "{name}: stance fractions {stance:?}");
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

fn assert_upright_walking(name: &str, cfg: &SimConfig, d: &Diagnostics) {
    assert_eq!(d.link_contact_steps, 0, "{name}: only the feet may touch the ground");
    let slope = cfg.terrain.radians();
    for (k, r) in d.trunk_rpy.iter().enumerate() {
        assert!(r[0].abs() < 15f64.to_radians() && (r[1] + slope).abs() < 15f64.to_radians(), "{name} sample {k}: roll/pitch {r:?}");
    }
    let (a, b) = (d.trunk_pos[0], d.trunk_pos[d.trunk_pos.len() - 1]);
    let along = (b[0] - a[0]) * slope.cos() + (b[2] - a[2]) * slope.sin();
    let v = along / ((d.trunk_pos.len() - 1) as f64 * cfg.params.sample_period_s);
    let target = cfg.params.target_speed_m_s;
    assert!(v > 0.5 * target && v < 1.5 * target, "{name}: forward speed {v} m/s, set {target} m/s");
}

fn assert_balance(name: &str, ds: &Dataset, weight_n: f64) {
    let mean: f64 = (0..ds.len()).map(|i| ds.grf.row(i).sum()).sum::<f64>() / ds.len() as f64;
    assert!((mean / weight_n - 1.0).abs() < 0.03, "{name}: mean total vertical GRF {mean} N vs m·g {weight_n} N");
}

#[test]
fn upright_walking_trot_and_balance_on_flat_ground() {
    let (cfg, ds, d) = flat_run();
    assert_upright_walking("flat", cfg, d);
    let h0 = resbench::sim::robot::nominal_height(&cfg.params);
    for p in &d.trunk_pos {
        assert!((h0 - 0.03..=h0 + 0.02).contains(&p[2]), "trunk height {} outside [{}, {}]", p[2], h0 - 0.03, h0 + 0.02);
    }
    assert_trot("flat", &grf_columns(ds), d.mass_kg * d.gravity);
    let (_, _, stance) = trot_stats(&grf_columns(ds), d.mass_kg * d.gravity);
    assert!(spread(&stance) < 0.1, "flat: stance fractions {stance:?}");
    assert_balance("flat", ds, d.mass_kg * d.gravity);
    let tmax = ds.torques.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let limit = cfg.params.servo.read_torque(cfg.params.servo.current_limit_a);
    assert!(tmax <= limit + 1e-9, "max |torque| {tmax} above the current limit's {limit}");
    assert!(tmax > 0.2, "torques are read at all: max {tmax}");
}

#[test]
fn slopes_trot_like_flat_ground() {
    let (_, flat, fd) = flat_run();
    let (fdiag, _, _) = trot_stats(&grf_columns(flat), fd.mass_kg * fd.gravity);
    for downhill in [true, false] {
        let (cfg, ds, d) = slope_run(downhill);
        let name = if downhill { "downhill" } else { "uphill" };
        assert_upright_walking(name, cfg, d);
        let g = grf_columns(ds);
        assert_trot(name, &g, d.mass_kg * d.gravity);
        assert_balance(name, ds, d.mass_kg * d.gravity);
        let (diag, _, stance) = trot_stats(&g, d.mass_kg * d.gravity);
        // the slope's trot is no worse than flat ground's (diagonal pairs in phase)
        for k in 0..2 {
            assert!(diag[k] > fdiag[k] - 0.2, "{name}: diagonal correlation {} vs flat {}", diag[k], fdiag[k]);
        }
        // The four stance fractions within 0.1 of each other (the support-centring trim,
        // docs/robot.md §5; without it the hind feet stayed loaded ≈ 0.2 of a cycle longer).
        assert!(spread(&stance) < 0.1, "{name}: stance fractions {stance:?}");
        let n = ds.len();
        let front: f64 = (0..n).map(|i| ds.grf[[i, 0]] + ds.grf[[i, 2]]).sum();
        let hind: f64 = (0..n).map(|i| ds.grf[[i, 1]] + ds.grf[[i, 3]]).sum();
        // Support centring leans the support pattern under the COM until the trunk's mean pitch
        // is the ground's: neither pair carries the robot alone.
        let share = front / (front + hind);
        assert!((0.35..0.65).contains(&share), "{name}: the front legs carry {share} of the weight");
        let rel: f64 = d.trunk_rpy.iter().map(|r| r[1] + cfg.terrain.radians()).sum::<f64>() / d.trunk_rpy.len() as f64;
        assert!(rel.abs() < 1f64.to_radians(), "{name}: mean trunk pitch {}° from the ground's", rel.to_degrees());
    }
}

#[test]
fn standing_still_grfs_balance_and_torques_match_statics() {
    for terrain in [Terrain::Flat, Terrain::DOWNHILL] {
        let (cfg, ds, d) = standing(terrain);
        let g = d.gravity;
        let total: f64 = ds.grf.row(ds.len() - 1).sum();
        assert!((total / (d.mass_kg * g) - 1.0).abs() < 0.03, "{terrain:?}: ΣGRF {total} vs m·g");
        // At rest the ground's forces on the four feet balance the weight horizontally too.
        let horizontal = (0..2).map(|k| d.snapshot.iter().map(|s| s.foot_force[k]).sum::<f64>().abs()).fold(0.0, f64::max);
        assert!(horizontal < 0.03 * d.mass_kg * g, "{terrain:?}: horizontal foot forces sum to {horizontal} N");
        let servo = &cfg.params.servo;
        let m = servo.motor();
        // A motor at rest delivers η·K_m·i = τ_joint + f with |f| ≤ τ_c (stiction): the
        // current-derived torque lies within the friction band around the statics.
        let band = servo.coulomb_friction_nm + m.efficiency * m.km * servo.current_unit_a + 0.02;
        for (l, s) in d.snapshot.iter().enumerate() {
            for j in 0..3 {
                // Statics of the distal chain (links j…2 and the foot) about joint j: the
                // free revolute joint carries torque about its axis only through the gear.
                let p = s.joint_point[j];
                let mut mo = cross(sub(s.contact_point, p), s.foot_force);
                for i in j..3 {
                    let w = cross(sub(s.link_com[i], p), [0.0, 0.0, -s.link_mass[i] * g]);
                    mo = [mo[0] + w[0], mo[1] + w[1], mo[2] + w[2]];
                }
                let expected = -dot(s.joint_axis[j], mo);
                let got = s.torque[j];
                // Foot force and gear torque are both means over the last 50 ms window (a single
                // step's contact impulse is not a static force, docs/robot.md §3).
                let tol = 0.02 + 0.03 * expected.abs();
                assert!((got - expected).abs() < tol, "{terrain:?} leg {l} joint {j}: joint torque {got} vs statics {expected}");
                let from_current = m.efficiency * m.km * s.current[j];
                assert!((from_current - expected).abs() <= band, "{terrain:?} leg {l} joint {j}: η·K_m·i = {from_current} vs statics {expected} (band {band})");
            }
        }
        if terrain == Terrain::DOWNHILL {
            let r = ds.grf.row(ds.len() - 1);
            assert!(r[0] + r[2] > 1.2 * (r[1] + r[3]), "downhill: the front (downhill) legs carry more: {r}");
        }
    }
}

#[test]
fn rough_ground_under_a_command_schedule() {
    let mut cfg = SimConfig::new(Terrain::ROUGH, 400, 11);
    cfg.conditions.commands = Some(CommandParams { segment_s: [3.0, 5.0], stop_probability: 0.0, ..CommandParams::default() });
    let (ds, d) = generate_with_diagnostics(&cfg, |_| {}).unwrap();
    assert_eq!(d.link_contact_steps, 0, "rough: only the feet may touch the ground");
    for r in &d.trunk_rpy {
        assert!(r[0].abs() < 15f64.to_radians() && r[1].abs() < 15f64.to_radians(), "rough: roll/pitch {r:?}");
    }
    assert_trot("rough", &grf_columns(&ds), d.mass_kg * d.gravity);
    assert_balance("rough", &ds, d.mass_kg * d.gravity);
    let f = &ds.extra.iter().find(|(k, _)| k == "cmd_freq_hz").unwrap().1;
    let (lo, hi) = f.iter().fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
    assert!(hi - lo > 0.1, "the commanded frequency changes: [{lo}, {hi}]");
}

#[test]
fn same_seed_gives_identical_csv() {
    let mut cfg = SimConfig::new(Terrain::ROUGH, 40, 9);
    cfg.conditions.torque_noise_pct = 2.0;
    cfg.conditions.commands = Some(CommandParams::default());
    let a = csv::to_csv_bytes(&generate_with_diagnostics(&cfg, |_| {}).unwrap().0).unwrap();
    let b = csv::to_csv_bytes(&generate_with_diagnostics(&cfg, |_| {}).unwrap().0).unwrap();
    assert!(a == b, "same seed, different bytes");
    cfg.seed = 10;
    let c = csv::to_csv_bytes(&generate_with_diagnostics(&cfg, |_| {}).unwrap().0).unwrap();
    assert!(a != c, "the seed reaches the run");
}

// ── committed datasets ─────────────────────────────────────────────────────

fn committed() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "csv")).collect();
    v.sort();
    v
}

/// The columns of a committed CSV by name (the loader drops the extra ones).
fn raw_column(path: &Path, name: &str) -> Option<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let i = lines.next()?.split(',').position(|h| h == name)?;
    Some(lines.map(|l| l.split(',').nth(i).unwrap().parse().unwrap()).collect())
}

#[test]
fn every_committed_dataset_balances_stays_upright_and_trots() {
    let files = committed();
    assert!(files.len() >= 3, "datasets/ holds the committed datasets");
    for path in files {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let ds = csv::read_dataset(&path, 100).unwrap();
        let side = ds.sidecar.as_ref().unwrap_or_else(|| panic!("{name}: no sidecar"));
        let g = side["params"]["gravity_m_s2"].as_f64().unwrap();
        // with payload steps the mass changes: balance against the run's mean mass, from the
        // sidecar's conditions and seed (the same draw as the simulator's)
        let cfg: SimConfig = serde_json::from_value(serde_json::json!({
            "params": side["params"], "conditions": side["conditions"], "terrain": side["terrain"],
            "samples": side["samples"], "seed": side["seed"], "sampling": side["sampling"],
        }))
        .unwrap_or_else(|e| panic!("{name}: sidecar does not describe a run: {e}"));
        let c = &cfg.conditions;
        let dist = Disturbances::draw(c.pushes.as_ref(), c.payload_steps.as_ref(), cfg.seed, cfg.params.warmup_s, cfg.duration_s());
        let base = side["mass_kg"].as_f64().unwrap() - c.payload_kg;
        let mass = (0..ds.len()).map(|k| base + dist.payload_at(cfg.params.warmup_s + (k + 1) as f64 * cfg.params.sample_period_s, c.payload_kg)).sum::<f64>() / ds.len() as f64;
        assert_eq!(side["link_ground_contact_steps"].as_u64(), Some(0), "{name}: a link touched the ground");
        let tilt = side["max_tilt_deg"].as_f64().unwrap_or_else(|| panic!("{name}: sidecar without max_tilt_deg"));
        assert!(tilt < 15.0, "{name}: trunk tilted {tilt}° from the ground's plane");
        assert_balance(&name, &ds, mass * g);
        // trot statistics over the walking samples (a stop is not a trot)
        let walking: Vec<usize> = match raw_column(&path, "cmd_amplitude") {
            Some(a) => (0..ds.len()).filter(|&i| a[i] >= 1.0).collect(),
            None => (0..ds.len()).collect(),
        };
        assert!(walking.len() > ds.len() / 2, "{name}: walking most of the time");
        let g4: Vec<Vec<f64>> = (0..4).map(|l| walking.iter().map(|&i| ds.grf[[i, l]]).collect()).collect();
        assert_trot(&name, &g4, mass * g);
    }
}
