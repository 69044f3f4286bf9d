use resbench::cpu_time::measure;
use resbench::nest::export;
use resbench::reservoir::lsm::{Lsm, LsmParams};
use resbench::reservoir::Reservoir;

use crate::model_args::ExportArgs;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    export: ExportArgs,
}

/// Export, then time resbench's own run of the same network (simulation only, CPU seconds).
pub fn main(a: Args) -> resbench::Result<()> {
    let a = a.export;
    let (p, inputs): (LsmParams, _) = a.load("lsm")?;
    let lsm = Lsm::new(p, a.seed)?;
    let ex = export::export(&lsm, inputs.view(), &a.out)?;
    outln!(
        "exported {} patterns ({} steps, {} neurons, {} connections, {} noise events, {} spikes) to {}",
        ex.n_patterns, ex.n_steps, lsm.neurons(), ex.connections, ex.noise_events, ex.spikes, a.out.display()
    );
    let (run, cpu) = measure(|| lsm.run(inputs.view()))?;
    run?;
    outln!("resbench_lsm_cpu_s {cpu:.6}");
    Ok(())
}
