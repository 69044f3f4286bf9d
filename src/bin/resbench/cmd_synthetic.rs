use std::path::PathBuf;

use resbench::data::{csv, synthetic};

#[derive(clap::Args)]
pub struct Args {
    /// Number of samples (50 ms apart).
    #[arg(long, default_value_t = 600)]
    samples: usize,
    /// Seed of the amplitudes and phases.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output CSV (a JSON sidecar is written beside it).
    #[arg(long)]
    out: PathBuf,
}

pub fn main(a: Args) -> resbench::Result<()> {
    let ds = synthetic::synthetic_dataset(a.samples, a.seed);
    csv::write_dataset(&ds, &a.out)?;
    outln!("wrote {} samples to {}", ds.len(), a.out.display());
    Ok(())
}
