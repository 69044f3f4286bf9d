use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};
use resbench::data::csv;
use resbench::sim::{generate, Conditions, Sampling, SimConfig, Terrain};

#[derive(clap::Args)]
pub struct Args {
    /// flat, downhill (−5°), uphill (+5°) or a slope in degrees (positive uphill).
    #[arg(long, default_value = "flat", allow_hyphen_values = true)]
    terrain: String,
    /// Number of samples recorded after the warm-up (50 ms apart).
    #[arg(long, default_value_t = 5000)]
    samples: usize,
    /// Master seed (torque noise, frequency/speed schedule).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output CSV (a JSON sidecar is written beside it).
    #[arg(long)]
    out: PathBuf,
    /// Window mean (default) or the value at the sample time.
    #[arg(long, value_enum, default_value_t = Sampling::Mean)]
    sampling: Sampling,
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
    let mut cfg = SimConfig::new(Terrain::parse(&a.terrain)?, a.samples, a.seed);
    cfg.sampling = a.sampling;
    cfg.conditions = Conditions {
        torque_noise_pct: a.torque_noise_pct,
        freq_change: a.freq_change,
        speed_change: a.speed_change,
        change_interval_s: a.change_interval,
        payload_kg: a.payload,
        ground_friction: a.friction,
    };
    cfg.validate()?;
    let bar = ProgressBar::new(a.samples as u64);
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} samples {elapsed} (eta {eta})").unwrap_or_else(|_| ProgressStyle::default_bar()));
    let ds = generate(&cfg, |k| bar.set_position(k as u64))?;
    bar.finish_and_clear();
    csv::write_dataset(&ds, &a.out)?;
    println!("wrote {} samples ({}) to {}", ds.len(), cfg.terrain.label(), a.out.display());
    Ok(())
}
