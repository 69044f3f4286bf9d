use resbench::cpu_time::measure;

use crate::model_args::ModelArgs;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    model: ModelArgs,
    /// Input samples (rows).
    #[arg(long, default_value_t = 5000)]
    samples: usize,
    /// Runs; the best is printed.
    #[arg(long, default_value_t = 7)]
    repeats: usize,
}

/// Best-of-R CPU seconds of one `run` over a deterministic input in the model's encoded range.
pub fn main(a: Args) -> resbench::Result<()> {
    let model = a.model.build()?;
    let (rows, cols) = (a.samples.max(1), model.input_dim());
    let centre = if model.encoding() == resbench::data::encoding::Encoding::CURRENT_PA { 25.0 } else { 0.0 };
    let half = if centre > 0.0 { 25.0 } else { 1.0 };
    let u = ndarray::Array2::from_shape_fn((rows, cols), |(t, c)| centre + half * ((0.37 * t as f64 + 1.3 * c as f64).sin()));
    let mut best = f64::INFINITY;
    for _ in 0..a.repeats.max(1) {
        let (r, cpu) = measure(|| model.run(u.view()))?;
        r?;
        best = best.min(cpu);
    }
    outln!(
        "model {} ({} neurons, state {}): {} samples, best of {}: {:.6} s CPU = {:.3} us per sample",
        model.name(), model.neurons(), model.state_dim(), rows, a.repeats.max(1), best, best / rows as f64 * 1e6
    );
    outln!("resbench_time_cpu_s {best:.6}");
    Ok(())
}
