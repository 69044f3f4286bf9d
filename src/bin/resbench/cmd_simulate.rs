use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};
use resbench::data::csv;
use resbench::sim::disturbances::{PayloadSteps, Pushes};
use resbench::sim::ground::FrictionPatches;
use resbench::sim::{generate, ladder, CommandParams, Conditions, Sampling, SamplingSpec, SimConfig, Terrain};

#[derive(clap::Args)]
pub struct Args {
    /// flat (default), downhill (−5°), uphill (+5°), rough (1 cm bumps), rough:H (bumps of H m)
    /// or a slope in degrees (positive uphill).
    #[arg(long, allow_hyphen_values = true)]
    terrain: Option<String>,
    /// A rung of the sensing ladder (docs/robot.md §8): `paper` (the paper's simulator:
    /// position-controlled joints, applied joint torque, rigid feet, raw contact force, 50 ms
    /// means), then servo, present_current, gear_friction, backlash, rubber_feet, grf_sensor,
    /// read_instants, command_schedule, friction_patches, rough_ground, each adding one effect.
    /// Sets every sensing and condition option (they cannot be given with it); --terrain may
    /// move a rung below rough_ground onto another ground (`--rung paper --terrain downhill`).
    /// With --rung, --seed S is run S (1–10): on rungs that draw nothing from the seed the gait
    /// also starts (S − 1) × 0.137 s later, so that the runs differ.
    #[arg(long, conflicts_with_all = ["sampling", "torque_sampling", "grf_sampling", "grf_sensor_cutoff_hz", "commands", "friction_patches", "pushes", "payload_steps", "torque_noise_pct", "freq_change", "speed_change", "change_interval", "payload", "friction"])]
    rung: Option<String>,
    /// Number of samples recorded after the warm-up (50 ms apart).
    #[arg(long, default_value_t = 5000)]
    samples: usize,
    /// Master seed (every random draw: noise, schedules, rough ground, patches, disturbances).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output CSV (a JSON sidecar is written beside it).
    #[arg(long)]
    out: PathBuf,
    /// Window mean (default) or the value at the sample time, for both torque and GRF.
    #[arg(long, value_enum, default_value_t = Sampling::Mean)]
    sampling: Sampling,
    /// Torque sampling, overriding --sampling: mean over the cycle or the servo's bus instant.
    #[arg(long, value_enum)]
    torque_sampling: Option<Sampling>,
    /// GRF sampling, overriding --sampling.
    #[arg(long, value_enum)]
    grf_sampling: Option<Sampling>,
    /// Cutoff of the foot force sensors' first-order low-pass, Hz (default: the robot
    /// parameters' 15 Hz; 0 = the raw per-step contact force; docs/robot.md §3).
    #[arg(long)]
    grf_sensor_cutoff_hz: Option<f64>,
    /// Command schedule drawn from the seed (speed, frequency, heading/turn rate, duty, stops).
    #[arg(long)]
    commands: bool,
    /// Friction patches (0.5 m tiles, μ in [0.4, 1.0]).
    #[arg(long)]
    friction_patches: bool,
    /// Random pushes on the trunk (1–3 N for 0.1 s every 4–10 s).
    #[arg(long)]
    pushes: bool,
    /// Random payload steps (0–0.5 kg every 10–30 s).
    #[arg(long)]
    payload_steps: bool,
    /// Gaussian torque noise, std in % of the servo's 4.1 N·m full scale.
    #[arg(long, default_value_t = 0.0)]
    torque_noise_pct: f64,
    /// Relative gait-frequency change per segment (e.g. 0.2 = ±20 %).
    #[arg(long, default_value_t = 0.0)]
    freq_change: f64,
    /// Relative target-speed change per segment.
    #[arg(long, default_value_t = 0.0)]
    speed_change: f64,
    /// Segment length of frequency/speed changes, s.
    #[arg(long, default_value_t = 10.0)]
    change_interval: f64,
    /// Extra payload on the trunk, kg.
    #[arg(long, default_value_t = 0.0)]
    payload: f64,
    /// Ground friction coefficient (default: the robot parameters' 0.8).
    #[arg(long)]
    friction: Option<f64>,
}

pub fn main(a: Args) -> resbench::Result<()> {
    let terrain = a.terrain.as_deref().map(Terrain::parse).transpose()?;
    let cfg = match &a.rung {
        Some(name) => rung_config(name, terrain, &a)?,
        None => options_config(terrain.unwrap_or(Terrain::Flat), &a),
    };
    cfg.validate()?;
    let bar = ProgressBar::new(a.samples as u64);
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} samples {elapsed} (eta {eta})").unwrap_or_else(|_| ProgressStyle::default_bar()));
    let ds = generate(&cfg, |k| bar.set_position(k as u64))?;
    bar.finish_and_clear();
    csv::write_dataset(&ds, &a.out)?;
    outln!("wrote {} samples ({}) to {}", ds.len(), cfg.terrain.label(), a.out.display());
    Ok(())
}

/// The ladder rung's configuration, on `terrain` if given (not for a rung that sets the ground).
fn rung_config(name: &str, terrain: Option<Terrain>, a: &Args) -> resbench::Result<SimConfig> {
    let k = ladder::index(name)?;
    ladder::check_run(a.seed)?;
    let mut cfg = ladder::config(k, a.samples, a.seed);
    if let Some(t) = terrain {
        if ladder::RUNGS[..=k].iter().any(|r| r.fields.contains(&"terrain")) && t != cfg.terrain {
            return Err(resbench::Error::param("terrain", a.terrain.as_deref().unwrap_or(""), &format!("no --terrain with --rung {name}: that rung sets the ground itself")));
        }
        cfg.terrain = t;
    }
    Ok(cfg)
}

/// The configuration from the individual options.
fn options_config(terrain: Terrain, a: &Args) -> SimConfig {
    let mut cfg = SimConfig::new(terrain, a.samples, a.seed);
    if let Some(f) = a.grf_sensor_cutoff_hz {
        cfg.params.grf_sensor_cutoff_hz = f;
    }
    cfg.sampling = SamplingSpec { torque: a.torque_sampling.unwrap_or(a.sampling), grf: a.grf_sampling.unwrap_or(a.sampling) };
    cfg.conditions = Conditions {
        torque_noise_pct: a.torque_noise_pct,
        freq_change: a.freq_change,
        speed_change: a.speed_change,
        change_interval_s: a.change_interval,
        payload_kg: a.payload,
        ground_friction: a.friction,
        commands: a.commands.then(CommandParams::default),
        friction_patches: a.friction_patches.then(FrictionPatches::default),
        pushes: a.pushes.then(Pushes::default),
        payload_steps: a.payload_steps.then(PayloadSteps::default),
    };
    cfg
}
