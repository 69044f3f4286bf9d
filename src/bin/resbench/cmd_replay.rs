use std::path::PathBuf;

use resbench::nest::replay::Case;

#[derive(clap::Args)]
pub struct Args {
    /// Directory in the NEST reference format (connections.csv, noise_spikes.csv, input.csv,
    /// spikes.csv, vm_first50ms.csv, states.csv, states_last.csv, connections_final.csv, meta.json),
    /// or a `lif` directory (meta.json `"kind": "lif"`, see `resbench export-lif`).
    dir: PathBuf,
}

/// Exit status 0 only if everything matches.
pub fn main(a: Args) -> resbench::Result<()> {
    if resbench::nest::lif::is_lif_dir(&a.dir) {
        let case = resbench::nest::lif::LifCase::load(&a.dir)?;
        let rep = case.check()?;
        outln!("replay of {} (lif, {} steps, {} neurons)", a.dir.display(), case.n_steps, case.net.n);
        outln!("{rep}");
        if !rep.all_match() {
            std::process::exit(2);
        }
        return Ok(());
    }
    let case = Case::load(&a.dir)?;
    let rep = case.check()?;
    outln!("replay of {} ({} steps, {} neurons)", a.dir.display(), case.n_steps, case.net.neurons());
    outln!("{rep}");
    if !rep.all_match() {
        std::process::exit(2);
    }
    Ok(())
}
