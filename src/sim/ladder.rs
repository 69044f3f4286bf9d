//! The paper's conditions and the sensing ladder (docs/robot.md §8): a sequence of simulator
//! configurations on flat ground at the paper's constant command, from the paper's simulator
//! to the realistic robot, each rung adding exactly one physical effect to the one before.
//!
//! ```text
//!  0 paper             position-controlled joints, applied joint torque, rigid feet,
//!                      raw contact force, both averaged over the 50 ms step (CoppeliaSim)
//!  1 servo             + XM430 electromechanics: position loop, PWM, DC motor, current limit,
//!                        gear compliance (no friction, no backlash; the joint torque is read)
//!  2 present_current   + the torque read from the motor current (× 1.79 N·m/A, 2.69 mA quantum)
//!  3 gear_friction     + gearbox Coulomb and viscous friction
//!  4 backlash          + 0.25° of gear backlash
//!  5 rubber_feet       + compliant rubber feet (40 Hz, ζ = 1)
//!  6 grf_sensor        + the foot force sensor's 15 Hz bandwidth
//!  7 read_instants     + one read per cycle: each current at its bus instant, the GRF at the
//!                        sample time (instead of the cycle's means)
//!  8 command_schedule  + the seeded command schedule (speed, frequency, duty, heading, stops)
//!  9 friction_patches  + friction patches                     (= realistic_flat)
//! 10 rough_ground      + rough ground, 1 cm bumps              (= realistic_rough)
//! ```
//!
//! The order goes from the robot's own hardware outwards: the actuator, how its torque is
//! sensed, the gearbox's imperfections, the feet, the force sensor, how the software samples
//! both sensors, then how the robot is operated and where. Effects that come with the hardware
//! (rungs 1–7) precede those a lab chooses (8–10), so that the hardware's cost is measured on
//! the paper's own task. Each rung is [`config`] of the one before with the fields named in
//! [`Rung::fields`] changed; a test checks that consecutive committed sidecars differ in
//! exactly those fields.

use serde_json::{json, Value};

use super::actuator::{Actuator, Feet, TorqueReadout};
use super::commands::CommandParams;
use super::generate::SimConfig;
use super::ground::FrictionPatches;
use super::params::SimParams;
use super::sensors::{Sampling, SamplingSpec};
use super::servo::ServoParams;
use super::terrain::Terrain;
use crate::error::{Error, Result};

/// One rung: its name, the effect it adds, the config fields that effect sets (dotted paths in
/// the sidecar) and how it changes the previous rung's config.
#[derive(Debug, Clone, Copy)]
pub struct Rung {
    /// Short name (CLI `--rung`, dataset file names, Table IV).
    pub name: &'static str,
    /// The physical effect this rung adds, one sentence.
    pub adds: &'static str,
    /// Sidecar fields the effect sets (`params.servo.backlash_rad`, `sampling.grf`, …).
    pub fields: &'static [&'static str],
    apply: fn(&mut SimConfig),
}

fn paper(c: &mut SimConfig) {
    let servo = ServoParams { coulomb_friction_nm: 0.0, viscous_friction_nms: 0.0, backlash_rad: 0.0, ..ServoParams::default() };
    c.params = SimParams {
        actuator: Actuator::position_joint(),
        torque_readout: TorqueReadout::Applied,
        feet: Feet::Rigid,
        grf_sensor_cutoff_hz: 0.0,
        servo,
        ..SimParams::default()
    };
    c.sampling = SamplingSpec::both(Sampling::Mean);
}

/// The rungs, in order (module docs).
pub const RUNGS: [Rung; 11] = [
    Rung {
        name: "paper",
        adds: "the paper's simulator: position-controlled joints with a torque limit, the applied joint torque and the raw foot contact force, each averaged over the 50 ms step; rigid feet",
        fields: &[],
        apply: paper,
    },
    Rung {
        name: "servo",
        adds: "XM430 servo electromechanics (position loop, PWM, DC motor with back-EMF and current limit, gear compliance), the joint torque still read ideally",
        fields: &["params.actuator"],
        apply: |c| c.params.actuator = Actuator::Servo,
    },
    Rung {
        name: "present_current",
        adds: "the torque read from the motor current (Present Current, 2.69 mA quantum, × 1.79 N·m/A): motor-side torque",
        fields: &["params.torque_readout"],
        apply: |c| c.params.torque_readout = TorqueReadout::PresentCurrent,
    },
    Rung {
        name: "gear_friction",
        adds: "gearbox Coulomb (0.23 N·m) and viscous (0.01 N·m·s/rad) friction",
        fields: &["params.servo.coulomb_friction_nm", "params.servo.viscous_friction_nms"],
        apply: |c| {
            let d = ServoParams::default();
            c.params.servo.coulomb_friction_nm = d.coulomb_friction_nm;
            c.params.servo.viscous_friction_nms = d.viscous_friction_nms;
        },
    },
    Rung {
        name: "backlash",
        adds: "0.25° of gear backlash",
        fields: &["params.servo.backlash_rad"],
        apply: |c| c.params.servo.backlash_rad = ServoParams::default().backlash_rad,
    },
    Rung {
        name: "rubber_feet",
        adds: "compliant rubber feet (contact spring 40 Hz, damping ratio 1)",
        fields: &["params.feet"],
        apply: |c| c.params.feet = Feet::Rubber,
    },
    Rung {
        name: "grf_sensor",
        adds: "the foot force sensor's bandwidth (first-order low-pass, 15 Hz)",
        fields: &["params.grf_sensor_cutoff_hz"],
        apply: |c| c.params.grf_sensor_cutoff_hz = SimParams::default().grf_sensor_cutoff_hz,
    },
    Rung {
        name: "read_instants",
        adds: "one read per 50 ms cycle: each servo's current at its bus instant, the force sensor at the sample time (instead of the cycle's means)",
        fields: &["sampling.torque", "sampling.grf"],
        apply: |c| c.sampling = SamplingSpec::both(Sampling::Instant),
    },
    Rung {
        name: "command_schedule",
        adds: "the seeded command schedule: speed, frequency, duty and heading change every 2–6 s, with stops",
        fields: &["conditions.commands"],
        apply: |c| c.conditions.commands = Some(CommandParams::default()),
    },
    Rung {
        name: "friction_patches",
        adds: "friction patches (0.5 m tiles, μ in [0.4, 1.0])",
        fields: &["conditions.friction_patches"],
        apply: |c| c.conditions.friction_patches = Some(FrictionPatches::default()),
    },
    Rung {
        name: "rough_ground",
        adds: "rough ground (1 cm bumps)",
        fields: &["terrain"],
        apply: |c| c.terrain = Terrain::ROUGH,
    },
];

/// Index of the rung called `name`; the error lists the names.
pub fn index(name: &str) -> Result<usize> {
    RUNGS.iter().position(|r| r.name == name).ok_or_else(|| {
        Error::param("rung", name, &format!("one of {}", RUNGS.iter().map(|r| r.name).collect::<Vec<_>>().join(", ")))
    })
}

/// How much later the gait starts in each run after the first, on a rung whose run draws
/// nothing from its seed (s): 0.137 s is 0.26 of a 1.9 Hz gait cycle and no multiple of the
/// 50 ms sample period, so every sample falls at another phase, and the contacts' chaos (§1)
/// makes the walk a different trajectory within a second.
pub const RUN_START_OFFSET_S: f64 = 0.137;
/// Most runs of one rung (the standing time must stay within the warm-up).
pub const MAX_RUNS: u64 = 10;

/// Whether a configuration draws anything from its seed (noise, schedules, ground, patches,
/// disturbances).
pub fn draws_from_seed(c: &SimConfig) -> bool {
    let k = &c.conditions;
    k.torque_noise_pct > 0.0
        || k.freq_change > 0.0
        || k.speed_change > 0.0
        || k.commands.is_some()
        || k.friction_patches.is_some()
        || k.pushes.is_some()
        || k.payload_steps.is_some()
        || matches!(c.terrain, Terrain::Rough { .. })
}

/// The configuration of rung `k` (every rung up to `k` applied to the paper's), on flat
/// ground unless a rung sets the terrain, for run `run` (1…[`MAX_RUNS`]) of `samples` samples.
/// The run is the seed; a rung that draws nothing from its seed also starts its gait
/// (run − 1)·[`RUN_START_OFFSET_S`] later, so that its runs differ.
pub fn config(k: usize, samples: usize, run: u64) -> SimConfig {
    let mut c = SimConfig::new(Terrain::Flat, samples, run);
    for r in &RUNGS[..=k.min(RUNGS.len() - 1)] {
        (r.apply)(&mut c);
    }
    if !draws_from_seed(&c) {
        c.params.stand_s += run.saturating_sub(1) as f64 * RUN_START_OFFSET_S;
    }
    c
}

/// Check a run number.
pub fn check_run(run: u64) -> Result<()> {
    if (1..=MAX_RUNS).contains(&run) {
        Ok(())
    } else {
        Err(Error::param("seed", run, &format!("a run number in [1, {MAX_RUNS}] with --rung")))
    }
}

/// The paper's conditions on `terrain` (rung 0 on another ground: the paper's downhill and
/// uphill sets).
pub fn paper_config(terrain: Terrain, samples: usize, run: u64) -> SimConfig {
    SimConfig { terrain, ..config(0, samples, run) }
}

/// The sidecar's `ladder` entry of `cfg`: the rung whose configuration it is (samples and seed
/// aside), or the paper's conditions on another terrain; `None` otherwise.
pub fn identify(cfg: &SimConfig) -> Option<Value> {
    let same = |c: &SimConfig| c.params == cfg.params && c.conditions == cfg.conditions && c.sampling == cfg.sampling;
    for (k, r) in RUNGS.iter().enumerate() {
        let c = config(k, cfg.samples, cfg.seed);
        if same(&c) && c.terrain == cfg.terrain {
            return Some(json!({ "rung": k, "name": r.name, "adds": r.adds, "fields": r.fields }));
        }
    }
    (matches!(cfg.terrain, Terrain::Slope { .. }) && same(&config(0, cfg.samples, cfg.seed)))
        .then(|| json!({ "preset": "paper", "adds": RUNGS[0].adds, "terrain": cfg.terrain }))
}

/// `fields` in the order [`differing_fields`] reports them (sorted).
pub fn sorted(fields: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = fields.iter().map(|f| f.to_string()).collect();
    v.sort();
    v
}

/// The leaf paths (`params.servo.backlash_rad`, …) at which two sidecar values differ, sorted; a value
/// that is an object on one side and not on the other, or an enum whose tag changes, counts as
/// one difference at its own path.
pub fn differing_fields(a: &Value, b: &Value) -> Vec<String> {
    fn walk(a: &Value, b: &Value, path: &str, out: &mut Vec<String>) {
        match (a, b) {
            (Value::Object(x), Value::Object(y)) if x.get("kind") == y.get("kind") => {
                let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
                keys.sort();
                keys.dedup();
                for k in keys {
                    let p = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
                    walk(x.get(k).unwrap_or(&Value::Null), y.get(k).unwrap_or(&Value::Null), &p, out);
                }
            }
            _ if a != b => out.push(path.to_string()),
            _ => {}
        }
    }
    let mut out = vec![];
    walk(a, b, "", &mut out);
    out.sort();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn side(c: &SimConfig) -> Value {
        json!({ "params": c.params, "conditions": c.conditions, "terrain": c.terrain, "sampling": c.sampling })
    }

    #[test]
    fn every_rung_is_valid_and_changes_exactly_its_fields() {
        for k in 0..RUNGS.len() {
            let c = config(k, 100, 1);
            c.validate().unwrap_or_else(|e| panic!("rung {k} ({}): {e}", RUNGS[k].name));
            assert_eq!(identify(&c).unwrap()["rung"], k);
            if k > 0 {
                let d = differing_fields(&side(&config(k - 1, 100, 1)), &side(&c));
                assert_eq!(d, sorted(RUNGS[k].fields), "rung {k} ({})", RUNGS[k].name);
            }
        }
        assert_eq!(index("backlash").unwrap(), 4);
        // runs of a seedless rung differ by their start, seeded ones by their seed only
        assert!(!draws_from_seed(&config(7, 100, 1)) && draws_from_seed(&config(8, 100, 1)));
        assert_eq!(config(3, 100, 2).params.stand_s, config(3, 100, 1).params.stand_s + RUN_START_OFFSET_S);
        assert_eq!(config(9, 100, 2).params.stand_s, config(9, 100, 1).params.stand_s);
        assert_eq!(identify(&config(3, 100, 2)).unwrap()["rung"], 3);
        config(0, 100, MAX_RUNS).validate().unwrap();
        assert!(check_run(0).is_err() && check_run(MAX_RUNS + 1).is_err() && check_run(2).is_ok());
        assert!(index("nope").unwrap_err().to_string().contains("paper, servo"));
        // the realistic set is the top of the ladder: the defaults with the command schedule,
        // friction patches and instant reads
        let mut realistic = SimConfig::new(Terrain::Flat, 100, 1);
        realistic.conditions.commands = Some(CommandParams::default());
        realistic.conditions.friction_patches = Some(FrictionPatches::default());
        realistic.sampling = SamplingSpec::both(Sampling::Instant);
        assert_eq!(config(9, 100, 1), realistic);
        // the paper's conditions on a slope are not a rung but are recognised
        let down = paper_config(Terrain::DOWNHILL, 100, 1);
        assert_eq!(identify(&down).unwrap()["preset"], "paper");
        assert!(identify(&SimConfig::new(Terrain::DOWNHILL, 100, 1)).is_none());
    }

    #[test]
    fn differing_fields_reports_leaves_and_tag_changes() {
        let a = json!({"p": {"x": 1, "y": {"kind": "a", "z": 1}}, "q": null});
        let b = json!({"p": {"x": 2, "y": {"kind": "b"}}, "q": {"w": 1}});
        assert_eq!(differing_fields(&a, &b), ["p.x", "p.y", "q"]);
        assert!(differing_fields(&a, &a).is_empty());
    }
}
