use resbench::cpu_time::measure;
use resbench::nest::lif;
use resbench::reservoir::lif::{Lif, LifParams};
use resbench::reservoir::Reservoir;

use crate::model_args::ExportArgs;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    export: ExportArgs,
}

/// Export, then time resbench's own run of the same liquid (simulation only, CPU seconds).
pub fn main(a: Args) -> resbench::Result<()> {
    let a = a.export;
    let (p, inputs): (LifParams, _) = a.load("lif")?;
    let m = Lif::new(p, a.seed)?;
    let (steps, syn) = lif::export(&m, inputs.view(), &a.out)?;
    outln!("exported {} samples ({steps} steps, {} neurons, {syn} synapses) to {}", inputs.nrows(), m.neurons(), a.out.display());
    let (run, cpu) = measure(|| m.run(inputs.view()))?;
    run?;
    outln!("resbench_lif_cpu_s {cpu:.6}");
    Ok(())
}
