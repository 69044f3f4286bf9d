use std::path::PathBuf;

use resbench::data::{csv, split::Split};
use resbench::experiment::{run_trial, TrialSpec};
use resbench::readout::Ridge;
use resbench::report::console::leg_table;

use crate::model_args::{FitArgs, ModelArgs};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    fit: FitArgs,
    /// Also write the reservoir states of every sample (n × state_dim, no header, each value
    /// printed so that it reads back to the same bits) to this CSV.
    #[arg(long)]
    states_out: Option<PathBuf>,
}

pub fn main(a: Args) -> resbench::Result<()> {
    let ds = csv::read_dataset(&a.fit.dataset, 20)?;
    let model = a.model.build()?;
    let split = Split::chronological(ds.len(), a.fit.train_frac, 0.0, 10)?;
    for w in ds.constant_target_warnings(&[("training", split.train.clone()), ("test", split.test.clone())]) {
        eprintln!("{w}");
    }
    let spec = TrialSpec { dataset: &ds, split: split.clone(), ridge: Ridge { ridge: a.fit.ridge }, rls: None, faults: vec![] };
    let out = run_trial(model.as_ref(), &spec)?;
    if let Some(path) = &a.states_out {
        let mut text = String::new();
        for row in out.states.rows() {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
            text.push_str(&cells.join(","));
            text.push('\n');
        }
        resbench::atomic_file::write(path, text.as_bytes())?;
    }
    outln!(
        "model {} (seed {}) on {}: {} train / {} test samples, {} state features, {} trained weights",
        model.name(),
        a.model.seed,
        a.fit.dataset.display(),
        split.train.len(),
        split.test.len(),
        model.state_dim(),
        out.trainable_params
    );
    out!("{}", leg_table(&[("learning", &out.train), ("test", &out.test)]));
    if !out.curve.is_empty() {
        let best = out.curve.iter().min_by(|a, b| a.val_mse.total_cmp(&b.val_mse)).map_or(0, |e| e.epoch);
        outln!("training: {} epochs in {:.3} s (kept epoch {best}); epoch train_mse held_out_mse lr:", out.curve.len(), out.timings.train_s);
        for e in &out.curve {
            outln!("  {:>3} {:.5} {:.5} {:.2e}", e.epoch, e.train_mse, e.val_mse, e.lr);
        }
    }
    outln!("reservoir run {:.3} s, readout fit {:.3} s", out.timings.run_s, out.timings.fit_s);
    Ok(())
}
