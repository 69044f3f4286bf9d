use std::path::PathBuf;

use resbench::data::csv;
use resbench::deploy::{train, TrainSpec};
use resbench::readout::{Ridge, Rls};
use resbench::report::console::leg_table;

use crate::model_args::{FitArgs, ModelArgs};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    model: ModelArgs,
    // `--ridge` is the contact readout's ridge too.
    #[command(flatten)]
    fit: FitArgs,
    /// Train the GRF readout by recursive least squares instead of ridge.
    #[arg(long)]
    rls: bool,
    /// RLS forgetting factor λ ∈ (0, 1] (with --rls).
    #[arg(long, default_value_t = Rls::default().lambda, allow_negative_numbers = true)]
    lambda: f64,
    /// RLS initial P = δ·I, δ > 0 (with --rls).
    #[arg(long, default_value_t = Rls::default().delta, allow_negative_numbers = true)]
    delta: f64,
    /// Estimator file to write (JSON).
    #[arg(long)]
    out: PathBuf,
}

pub fn main(a: Args) -> resbench::Result<()> {
    let ds = csv::read_dataset(&a.fit.dataset, 20)?;
    let params = a.model.params()?;
    let rls = a.rls.then_some(Rls { lambda: a.lambda, delta: a.delta });
    let spec = TrainSpec {
        dataset: &ds,
        kind: &a.model.model,
        params: &params,
        seed: a.model.seed,
        train_frac: a.fit.train_frac,
        ridge: Ridge { ridge: a.fit.ridge },
        rls,
    };
    let est = train(&spec)?;
    est.save(&a.out)?;
    let b = &est.body;
    outln!(
        "trained {} (seed {}) on {}: {} train / {} test samples, {} state features, GRF readout {}; wrote {}",
        b.kind,
        b.seed,
        a.fit.dataset.display(),
        b.dataset.split.train.len(),
        b.dataset.split.test.len(),
        b.state_dim,
        b.grf.solver,
        a.out.display()
    );
    out!("{}", leg_table(&[("test", &b.test.grf)]));
    outln!("contact (stance = GRF > {:.3} N)   accuracy   F1", b.contact.threshold_n.0[0]);
    for (leg, s) in resbench::data::channels::LEGS.iter().zip(&b.test.contact) {
        outln!("  {leg:<31} {:>8.4} {:>6.4}", s.accuracy, s.f1);
    }
    Ok(())
}
