use std::collections::BTreeMap;
use std::io::BufReader;
use std::path::PathBuf;

use resbench::bag::{self, EstimateBag, ImportOptions, Mapping, Resample, Stamps};
use resbench::data::timing::OnGap;
use resbench::deploy::{run_imported, run_stream_with, Estimator, Sinks, StreamOptions};
use resbench::readout::Rls;
use resbench::report::console::leg_table;

#[derive(clap::Args)]
pub struct Args {
    /// Estimator file written by `resbench train`.
    #[arg(long)]
    estimator: PathBuf,
    /// Torque rows (dataset schema, GRF columns optional); `-` (the default) reads standard input.
    #[arg(long, default_value = "-", conflicts_with = "bag")]
    input: String,
    /// Read the torques (and GRFs, if it has them) from a ROS 2 bag (MCAP) instead, resampled at
    /// the estimator's sample period as `resbench import` does.
    #[arg(long)]
    bag: Option<PathBuf>,
    /// Also write the estimates as a ROS 2 bag (MCAP): WrenchStamped on /grf_estimate/<leg>,
    /// Bool on /grf_estimate/contact/<leg>, stamped with each input sample's time.
    #[arg(long, visible_alias = "out-bag")]
    out: Option<PathBuf>,
    /// Mapping TOML for --bag (topics, names, signs, units) and for the forces written to --out.
    #[arg(long)]
    map: Option<PathBuf>,
    /// --bag: how a sample window becomes a sample.
    #[arg(long, value_enum, default_value_t = Resample::Mean)]
    resample: Resample,
    /// --bag: place messages by header stamp or log time.
    #[arg(long, value_enum, default_value_t = Stamps::Header)]
    stamps: Stamps,
    /// A row more than half a sample period late (a gap), less than half a period after the
    /// previous (a repeat) or before it (a step back): stop, warn and count, or restart the
    /// reservoir and its washout.
    #[arg(long, value_enum, default_value_t = OnGap::Warn)]
    on_gap: OnGap,
    /// Sample period, s, for an estimator file that records none (written by an older resbench).
    #[arg(long)]
    period: Option<f64>,
    /// Skip malformed rows (counted in a final warning) instead of stopping at the first.
    #[arg(long)]
    skip_bad: bool,
    /// Update the GRF readout by RLS whenever a row carries the measured GRFs.
    #[arg(long)]
    adapt: bool,
    /// RLS forgetting factor λ ∈ (0, 1] for --adapt.
    #[arg(long, default_value_t = 0.999, allow_negative_numbers = true)]
    lambda: f64,
    /// RLS initial P = δ·I for --adapt (δ > 0).
    #[arg(long, default_value_t = Rls::default().delta, allow_negative_numbers = true)]
    delta: f64,
}

pub fn main(a: Args) -> resbench::Result<()> {
    let est = Estimator::load(&a.estimator)?;
    let adapt = a.adapt.then_some(Rls { lambda: a.lambda, delta: a.delta });
    if let Some(r) = &adapt {
        r.validate()?;
    }
    let mapping = match &a.map {
        Some(p) => Mapping::load(p)?,
        None => Mapping::default(),
    };
    let source = match (&a.bag, a.input.as_str()) {
        (Some(b), _) => b.display().to_string(),
        (None, "-") => "<stdin>".to_string(),
        (None, f) => f.to_string(),
    };
    let opts = StreamOptions { source: source.clone(), skip_bad: a.skip_bad, adapt, on_gap: a.on_gap, period_s: a.period };
    let period = resbench::deploy::stream::stream_period(&est, &opts)?;
    let mut warn = |w: &str| eprintln!("{w}");

    // The input: a bag imported in memory, or CSV rows.
    let imported = match &a.bag {
        Some(path) => {
            let period_s = period.ok_or_else(|| {
                resbench::Error::data(&a.estimator, "the estimator file records no sample period (written by an older resbench): pass --period SECONDS to resample the bag")
            })?;
            let iopts = ImportOptions {
                mapping: mapping.clone(),
                period_s,
                resample: a.resample,
                stamps: a.stamps,
                on_gap: if a.on_gap == OnGap::Error { OnGap::Error } else { OnGap::Warn },
                require_grf: false,
                clamp_grf: true,
            };
            let b = bag::import(path, &iopts, &mut warn)?;
            let clamped: u64 = b.clamped.iter().sum();
            if clamped > 0 {
                warn(&format!(
                    "warning: {}: {clamped} resampled measured GRF value(s) below 0 N were set to 0 for the metrics (per leg FR, HR, FL, HL: {:?})",
                    path.display(),
                    b.clamped
                ));
            }
            Some(b)
        }
        None => None,
    };
    // Bag time of t_s = 0 for CSV rows: the dataset's sidecar (`resbench import` records it), else 0.
    let origin_ns = match (&imported, a.input.as_str()) {
        (Some(b), _) => b.origin_ns,
        (None, "-") => 0,
        (None, f) => sidecar_origin(f),
    };
    let mut out_bag = match &a.out {
        Some(p) => {
            let mut meta = BTreeMap::new();
            meta.insert("estimator".to_string(), a.estimator.display().to_string());
            meta.insert("model".to_string(), format!("{} (seed {})", est.body.kind, est.body.seed));
            meta.insert("input".to_string(), source.clone());
            meta.insert("resbench_version".to_string(), bag::RESBENCH_VERSION.to_string());
            Some(EstimateBag::create(p, &mapping, meta)?)
        }
        None => None,
    };

    let stdout = std::io::stdout();
    let out = std::io::BufWriter::new(stdout.lock());
    let summary = {
        let mut sinks = Sinks { warn: &mut warn, bag: out_bag.as_mut(), origin_ns };
        match (&imported, a.input.as_str()) {
            (Some(b), _) => run_imported(&est, b, out, &opts, &mut sinks)?,
            (None, "-") => run_stream_with(&est, std::io::stdin().lock(), out, &opts, &mut sinks)?,
            (None, f) => {
                let file = std::fs::File::open(f).map_err(|e| resbench::Error::io(f, e))?;
                run_stream_with(&est, BufReader::new(file), out, &opts, &mut sinks)?
            }
        }
    };
    if let Some(b) = out_bag {
        let n = b.samples;
        let path = b.finish()?;
        eprintln!("wrote {} samples of estimates to {} (/grf_estimate/<leg>, /grf_estimate/contact/<leg>)", n, path.display());
    }
    if summary.skipped > 0 {
        eprintln!(
            "warning: skipped {} malformed row(s); the first: {}",
            summary.skipped,
            summary.first_skipped.as_deref().unwrap_or("")
        );
    }
    if summary.time.total() > 0 {
        eprintln!("warning: {source}: {} (--on-gap {})", summary.time.summary(), a.on_gap.name());
    }
    if a.adapt && summary.metrics.is_none() {
        eprintln!("warning: --adapt: the input has no grf_* columns, so the readout was not updated");
    }
    if let Some((m, contact, n)) = &summary.metrics {
        eprintln!("{} rows estimated; metrics over the {n} rows after the {}-sample washout (min–max units):", summary.rows, est.body.washout);
        eprint!("{}", leg_table(&[("estimate", m)]));
        eprintln!("contact   accuracy   F1");
        for (leg, s) in resbench::data::channels::LEGS.iter().zip(contact) {
            eprintln!("  {leg:<7} {:>8.4} {:>6.4}", s.accuracy, s.f1);
        }
        if a.adapt {
            eprintln!("RLS updates: {}", summary.updates);
        }
    }
    Ok(())
}

/// `time_origin_ns` from the sidecar beside a CSV input, if it has one (else 0).
fn sidecar_origin(csv: &str) -> i64 {
    let side = resbench::data::csv::sidecar_path(std::path::Path::new(csv));
    std::fs::read_to_string(side)
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| v.get("time_origin_ns").and_then(|x| x.as_i64()))
        .unwrap_or(0)
}
