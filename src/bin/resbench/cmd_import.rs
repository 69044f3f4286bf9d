use std::path::PathBuf;

use resbench::bag::{self, ImportOptions, Mapping, Resample, Stamps};
use resbench::data::csv;
use resbench::data::timing::{secs, OnGap};

#[derive(clap::Args)]
pub struct Args {
    /// The ROS 2 bag (MCAP storage: the .mcap file).
    bag: PathBuf,
    /// Dataset CSV to write (a JSON sidecar is written beside it).
    #[arg(long)]
    out: PathBuf,
    /// Mapping TOML: topics, joint names, signs, units (docs/deployment.md §1); default:
    /// JointState on /joint_states named FR_h1 … HL_k, WrenchStamped on /foot_force/FR … /HL.
    #[arg(long)]
    map: Option<PathBuf>,
    /// Sample period of the dataset, s.
    #[arg(long, default_value_t = 0.05)]
    period: f64,
    /// How a sample window (t − period, t] becomes a sample: the mean of its messages or the last one.
    #[arg(long, value_enum, default_value_t = Resample::Mean)]
    resample: Resample,
    /// Place messages by their header stamp or by the bag's log time.
    #[arg(long, value_enum, default_value_t = Stamps::Header)]
    stamps: Stamps,
    /// Gaps, repeated or out-of-order stamps and unreadable chunks: stop (error) or warn and
    /// count (warn; rows that cannot be formed are left out, never filled).
    #[arg(long, value_enum, default_value_t = OnGap::Warn)]
    on_gap: OnGap,
    /// Set resampled GRFs below 0 N (sensor noise around zero) to 0, counted in the sidecar;
    /// without it they are an error.
    #[arg(long)]
    clamp_grf: bool,
}

pub fn main(a: Args) -> resbench::Result<()> {
    if a.on_gap == OnGap::Reset {
        return Err(resbench::Error::param("on-gap", "reset", "error or warn for `import` (reset restarts a reservoir: it is for `estimate`)"));
    }
    let mapping = match &a.map {
        Some(p) => Mapping::load(p)?,
        None => Mapping::default(),
    };
    let opts = ImportOptions {
        mapping,
        period_s: a.period,
        resample: a.resample,
        stamps: a.stamps,
        on_gap: a.on_gap,
        require_grf: true,
        clamp_grf: a.clamp_grf,
    };
    let imported = bag::import(&a.bag, &opts, &mut |w| eprintln!("{w}"))?;
    let ds = imported.to_dataset(&a.out)?;
    csv::write_dataset(&ds, &a.out)?;
    let rate = imported.messages as f64 / imported.seconds.max(1e-9);
    outln!(
        "imported {} samples ({} s at {} s, {} resampling, {} stamps) from {}: {} messages in {:.2} s ({:.0} messages/s); wrote {} and {}",
        ds.len(),
        secs(ds.t_s[ds.len() - 1]),
        secs(a.period),
        a.resample.name(),
        a.stamps.name(),
        a.bag.display(),
        imported.messages,
        imported.seconds,
        rate,
        a.out.display(),
        csv::sidecar_path(&a.out).display()
    );
    let t = &imported.time;
    let mut parts = vec![];
    if t.total() > 0 {
        parts.push(t.summary());
    }
    if !imported.unreadable.is_empty() {
        parts.push(format!("{} unreadable part(s) of the file left out", imported.unreadable.len()));
    }
    if !parts.is_empty() {
        eprintln!(
            "warning: {}: {}; nothing was filled in (the sidecar's time_irregularities and bag.unreadable_chunks list them)",
            a.bag.display(),
            parts.join("; ")
        );
    }
    if let Some(reason) = &imported.linear_reason {
        eprintln!("note: {} was read linearly: {reason}", a.bag.display());
    }
    Ok(())
}
