use resbench::diagnostics::{self, Options};

use crate::model_args::ModelArgs;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    model: ModelArgs,
    /// Samples after the washout for the memory capacity.
    #[arg(long, default_value_t = Options::default().samples)]
    samples: usize,
    /// Largest lag k of the memory capacity.
    #[arg(long, default_value_t = Options::default().max_lag)]
    max_lag: usize,
    /// Print the input shares of every neuron (models with synapses).
    #[arg(long)]
    per_neuron: bool,
}

pub fn main(a: Args) -> resbench::Result<()> {
    let model = a.model.build()?;
    let opts = Options { samples: a.samples, max_lag: a.max_lag, ..Options::default() };
    let d = diagnostics::diagnose(model.as_ref(), &opts, a.model.seed)?;
    let m = &d.memory;
    if model.trains() {
        outln!("note: `{}` trains its own weights in every trial; these diagnostics are of its seeded initial (untrained) weights", model.name());
    }
    outln!("model {} (seed {}): {} state features, numerical rank {}, {} samples", model.name(), a.model.seed, model.state_dim(), m.rank, m.samples);
    outln!("memory capacity MC = {:.3} (k = 0…{}; adjusted R², Jaeger 2001)", m.total, a.max_lag);
    let show: Vec<String> = m.per_lag.iter().take(11).enumerate().map(|(k, v)| format!("{k}:{v:.3}")).collect();
    outln!("  MC_k, k ≤ 10: {}", show.join(" "));
    let r = &d.ranks;
    outln!(
        "kernel quality KQ = {}, generalisation rank GR = {} ({} streams of {} samples, noise ±{})",
        r.kernel_quality, r.generalisation_rank, r.streams, r.stream_len, opts.gr_noise
    );
    if let Some(sh) = &d.shares {
        let pooled: Vec<String> = sh.sources.iter().zip(sh.pooled()).map(|(s, v)| format!("{s} {:.1} %", 100.0 * v)).collect();
        outln!("input shares of the liquid (pooled |delivered jump|): {}", pooled.join(", "));
        if a.per_neuron {
            outln!("{:<8} {}", "neuron", sh.sources.iter().map(|s| format!("{s:>10}")).collect::<String>());
            for (n, row) in sh.neurons.iter().zip(sh.shares()) {
                outln!("{n:<8} {}", row.iter().map(|v| format!("{:>9.1}%", 100.0 * v)).collect::<String>());
            }
        }
    } else {
        outln!("input shares: not applicable (the model has no synapses)");
    }
    Ok(())
}
