//! `resbench slurm --config FILE --shards N`: sbatch scripts that run a config as Slurm job
//! arrays, one array of N tasks per stage (`--array=0-(N-1)`, task `$SLURM_ARRAY_TASK_ID` runs
//! `--shard $SLURM_ARRAY_TASK_ID/N --stage S`), each stage after the previous one succeeded
//! (`--dependency=afterok`), then one job that merges and writes the report; and `submit.sh`,
//! which submits them in order. Nothing is submitted here.

use std::path::{Path, PathBuf};

use resbench::experiment::stages::{Pipeline, Stage};
use resbench::experiment::{Harness, Kinds};
use resbench::Error;

#[derive(clap::Args)]
pub struct Args {
    /// Experiment config (TOML).
    #[arg(long)]
    config: PathBuf,
    /// Array tasks per stage (≥ 1).
    #[arg(long)]
    shards: usize,
    /// Output directory of the run (shards, results.csv, report).
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    /// Where to write the scripts (default: <out>/slurm).
    #[arg(long)]
    scripts: Option<PathBuf>,
    /// Slurm partition (`#SBATCH --partition`).
    #[arg(long)]
    partition: Option<String>,
    /// Time limit per task (`#SBATCH --time`, e.g. 2:00:00).
    #[arg(long)]
    time: Option<String>,
    /// Memory per task (`#SBATCH --mem`, e.g. 4G).
    #[arg(long)]
    mem: Option<String>,
    /// CPUs per task (`#SBATCH --cpus-per-task`; the task's RAYON_NUM_THREADS).
    #[arg(long, default_value_t = 1)]
    cpus: usize,
    /// Shard `resbench grid` instead of `reproduce`.
    #[arg(long, conflicts_with = "model")]
    grid: bool,
    /// Shard `resbench search --model M --budget B` instead of `reproduce`.
    #[arg(long, requires = "budget")]
    model: Option<String>,
    /// Neuron budget of `--model`.
    #[arg(long, requires = "model")]
    budget: Option<usize>,
    /// The resbench binary the tasks run (default: this one); every node must see it.
    #[arg(long)]
    bin: Option<PathBuf>,
}

/// A shell word in single quotes.
fn sq(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

fn abs(p: &Path) -> resbench::Result<PathBuf> {
    std::path::absolute(p).map_err(|e| Error::io(p, e))
}

fn header(a: &Args, name: &str, cwd: &Path, logs: &Path, array: Option<usize>) -> String {
    let mut s = String::from("#!/bin/bash\n");
    s.push_str(&format!("#SBATCH --job-name=resbench-{name}\n"));
    if let Some(n) = array {
        s.push_str(&format!("#SBATCH --array=0-{}\n", n - 1));
    }
    s.push_str(&format!("#SBATCH --chdir={}\n", cwd.display()));
    let log = if array.is_some() { "%x.%A_%a.out" } else { "%x.%j.out" };
    s.push_str(&format!("#SBATCH --output={}\n", logs.join(log).display()));
    s.push_str(&format!("#SBATCH --cpus-per-task={}\n", a.cpus));
    for (k, v) in [("partition", &a.partition), ("time", &a.time), ("mem", &a.mem)] {
        if let Some(v) = v {
            s.push_str(&format!("#SBATCH --{k}={v}\n"));
        }
    }
    s.push_str("#SBATCH --kill-on-invalid-dep=yes\nset -euo pipefail\nexport RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n");
    s
}

pub fn main(a: Args) -> resbench::Result<()> {
    if a.shards == 0 {
        return Err(Error::param("--shards", 0, "an integer ≥ 1"));
    }
    if a.cpus == 0 {
        return Err(Error::param("--cpus", 0, "an integer ≥ 1"));
    }
    let (p, text) = match (&a.model, a.budget) {
        (Some(m), Some(b)) => (Pipeline::Search { model: m.clone(), budget: b }, crate::cmd_search::edited_text(&a.config, m, b, None, None)?),
        _ if a.grid => (Pipeline::Grid, std::fs::read_to_string(&a.config).map_err(|e| Error::io(&a.config, e))?),
        _ => (Pipeline::Reproduce, std::fs::read_to_string(&a.config).map_err(|e| Error::io(&a.config, e))?),
    };
    let h = Harness::from_text(&text, &a.config, &a.out, Kinds::registry())?;
    if p == Pipeline::Grid && h.config.grid.is_none() {
        return Err(Error::Config { file: a.config.clone(), msg: "no [grid] section".into() });
    }
    let stages = p.stages(&h);
    if stages.is_empty() {
        return Err(Error::Config { file: a.config.clone(), msg: "nothing to run: no [frontier] section for `search`".into() });
    }
    let cwd = abs(Path::new("."))?;
    let (config, out) = (abs(&a.config)?, abs(&a.out)?);
    let scripts = abs(&a.scripts.clone().unwrap_or_else(|| a.out.join("slurm")))?;
    let logs = scripts.join("logs");
    std::fs::create_dir_all(&logs).map_err(|e| Error::io(&logs, e))?;
    let bin = match &a.bin {
        Some(b) => abs(b)?,
        None => std::env::current_exe().map_err(|e| Error::io("resbench", e))?,
    };
    let command = match &p {
        Pipeline::Reproduce => "reproduce".to_string(),
        Pipeline::Grid => "grid".to_string(),
        Pipeline::Search { model, budget } => format!("search --model {} --budget {budget}", sq(model)),
    };
    let run = |extra: &str| {
        format!("exec {} {command} --config {} --out {}{extra}\n", sq(&bin.display().to_string()), sq(&config.display().to_string()), sq(&out.display().to_string()))
    };
    let mut files = vec![];
    for (i, stage) in stages.iter().enumerate() {
        let name = format!("{i:02}-{}", stage.name());
        let mut s = header(&a, &name, &cwd, &logs, Some(a.shards));
        s.push_str(&run(&format!(" --stage {} --shard \"$SLURM_ARRAY_TASK_ID/{}\"", stage.name(), a.shards)));
        files.push((format!("{name}.sbatch"), s));
    }
    let name = format!("{:02}-merge", stages.len());
    let mut s = header(&a, &name, &cwd, &logs, None);
    s.push_str(&format!(
        "exec {} merge --config {} --out {}\n",
        sq(&bin.display().to_string()),
        sq(&out.join(resbench::results::CONFIG_COPY).display().to_string()),
        sq(&out.display().to_string())
    ));
    files.push((format!("{name}.sbatch"), s));
    let mut submit = format!(
        "#!/bin/sh\n# Submit `resbench {}` of {} as {} job arrays of {} tasks (stages: {}), each after\n\
         # the previous one succeeded, then the merge and report. Rerunning it after a failure is\n\
         # safe: finished shards skip their trials.\nset -eu\ncd \"$(dirname \"$0\")\"\ndep=\"\"\n",
        p.tag(),
        config.display(),
        stages.len(),
        a.shards,
        stages.iter().map(Stage::name).collect::<Vec<_>>().join(" → ")
    );
    for (f, _) in &files {
        submit.push_str(&format!("id=$(sbatch --parsable $dep {f})\nid=${{id%%;*}}\necho \"{f}: job $id\"\ndep=\"--dependency=afterok:$id\"\n"));
    }
    submit.push_str("echo \"$id\" > last-job-id\n");
    files.push(("submit.sh".into(), submit));
    for (f, s) in &files {
        resbench::atomic_file::write(&scripts.join(f), s.as_bytes())?;
    }
    outln!("wrote {} sbatch scripts ({} stages × {} tasks, then the merge) in {}", files.len() - 1, stages.len(), a.shards, scripts.display());
    outln!("submit with: sh {}", sq(&scripts.join("submit.sh").display().to_string()));
    Ok(())
}
