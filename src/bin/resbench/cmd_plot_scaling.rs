use std::path::PathBuf;

use resbench::report::scaling;

#[derive(clap::Args)]
pub struct Args {
    /// Scaling CSV written by scripts/peers/scaling.py.
    #[arg(long, default_value = "docs/perf/scaling.csv")]
    csv: PathBuf,
    /// Output SVG.
    #[arg(long, default_value = "docs/perf/scaling.svg")]
    out: PathBuf,
}

/// Draw CPU time per biological second vs network size (log–log) from the measured CSV.
pub fn main(a: Args) -> resbench::Result<()> {
    let points = scaling::read(&a.csv)?;
    scaling::draw(&points, &a.out)?;
    outln!("wrote {} ({} points from {})", a.out.display(), points.len(), a.csv.display());
    Ok(())
}
