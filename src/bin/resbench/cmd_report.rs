use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Output directory of a previous `reproduce` (config.toml, results.csv, traces/).
    #[arg(long, default_value = "reports")]
    out: PathBuf,
}

pub fn main(a: Args) -> resbench::Result<()> {
    let report = resbench::report::write_all(&a.out)?;
    outln!("report: {}", report.display());
    Ok(())
}
