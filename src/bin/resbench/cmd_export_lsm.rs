use std::path::PathBuf;

use resbench::cpu_time::measure;
use resbench::data::csv;
use resbench::nest::export;
use resbench::reservoir::lsm::{Lsm, LsmParams};
use resbench::reservoir::{params, Reservoir};

#[derive(clap::Args)]
pub struct Args {
    /// Dataset CSV; its first N torque samples are the patterns.
    #[arg(long)]
    dataset: PathBuf,
    /// Number of patterns N.
    #[arg(long, default_value_t = 5000)]
    patterns: usize,
    /// Master seed (network and noise, as `resbench run --model lsm --seed S`).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// LSM hyperparameter, repeatable: --set n_exc=14.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Output directory (fixture format, for scripts/peers/nest_lsm.py and `resbench replay`).
    #[arg(long)]
    out: PathBuf,
}

/// Export, then time resbench's own run of the same network (simulation only, CPU seconds).
pub fn main(a: Args) -> resbench::Result<()> {
    let ds = csv::read_dataset(&a.dataset, 2)?;
    let inputs = export::encode_head(&ds, a.patterns)?;
    let p: LsmParams = params::from_map("lsm", &params::parse_sets(&a.sets)?)?;
    let lsm = Lsm::new(p, a.seed)?;
    let ex = export::export(&lsm, inputs.view(), &a.out)?;
    println!(
        "exported {} patterns ({} steps, {} neurons, {} connections, {} noise events, {} spikes) to {}",
        ex.n_patterns, ex.n_steps, lsm.neurons(), ex.connections, ex.noise_events, ex.spikes, a.out.display()
    );
    let (run, cpu) = measure(|| lsm.run(inputs.view()));
    run?;
    println!("resbench_lsm_cpu_s {cpu:.6}");
    Ok(())
}
