//! `resbench`: the command-line front end. Each command is a few lines calling the library.

/// `println!` for the commands' output: when stdout is a pipe whose reader has gone
/// (`resbench time … | head -1`) the program ends quietly, as Unix tools do; any other failed
/// write ends it with an error naming stdout. (`println!` panics in both cases.)
macro_rules! outln {
    ($($arg:tt)*) => { $crate::write_stdout(format_args!("{}\n", format_args!($($arg)*))) };
}

/// [`outln!`] without the newline.
macro_rules! out {
    ($($arg:tt)*) => { $crate::write_stdout(format_args!($($arg)*)) };
}

mod cmd_diagnose;
mod cmd_estimate;
mod cmd_export_lif;
mod cmd_export_lsm;
mod cmd_grid;
mod cmd_import;
mod cmd_list;
mod cmd_merge;
mod cmd_plot_scaling;
mod cmd_replay;
mod cmd_report;
mod cmd_reproduce;
mod cmd_run;
mod cmd_search;
mod cmd_simulate;
mod cmd_slurm;
mod cmd_synthetic;
mod cmd_time;
mod cmd_train;
mod model_args;
mod shard_args;

use clap::{Parser, Subcommand};

/// Reservoir-computing benchmark for ground-reaction-force estimation in a trotting quadruped.
#[derive(Parser)]
#[command(name = "resbench", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one model on one dataset and print per-leg learning and test metrics.
    Run(cmd_run::Args),
    /// Re-run a NEST reference directory and compare spikes, V_m/U_m, states, synapses.
    Replay(cmd_replay::Args),
    /// List the registered models.
    List,
    /// Simulate the quadruped and write a dataset (CSV + JSON sidecar).
    Simulate(cmd_simulate::Args),
    /// Write the synthetic test dataset (known nonlinear map with memory).
    Synthetic(cmd_synthetic::Args),
    /// Run the whole reproduction (selection, tests, faults) and write the report.
    Reproduce(cmd_reproduce::Args),
    /// Run the Fig. 4 topology grid alone.
    Grid(cmd_grid::Args),
    /// Redraw tables, figures and REPORT.md from an output directory alone.
    Report(cmd_report::Args),
    /// Search the best model of a kind under a neuron budget (the accuracy–efficiency frontier).
    Search(cmd_search::Args),
    /// Export the LSM of a seed with a dataset's inputs and noise as a NEST network directory.
    ExportLsm(cmd_export_lsm::Args),
    /// Export the `maass` LIF liquid of a seed with a dataset's inputs as a NEST network directory.
    ExportLif(cmd_export_lif::Args),
    /// Time one model's state computation (best-of-R CPU seconds).
    Time(cmd_time::Args),
    /// Reservoir diagnostics: memory capacity, kernel quality, generalisation rank, input shares.
    Diagnose(cmd_diagnose::Args),
    /// Merge the shards of a run (`--shard`) into results.csv, byte-identical to one machine's, and report.
    Merge(cmd_merge::Args),
    /// Write sbatch scripts that run a config as Slurm job arrays, one per stage, then merge.
    Slurm(cmd_slurm::Args),
    /// Train an estimator (reservoir + GRF and contact readouts) and write it to a JSON file.
    Train(cmd_train::Args),
    /// Stream torque rows through a trained estimator: one GRF/contact row out per row in.
    Estimate(cmd_estimate::Args),
    /// Import a ROS 2 bag (MCAP) as a dataset: JointState efforts and foot forces resampled.
    Import(cmd_import::Args),
    /// Draw the scaling figure (CPU time per biological second vs network size) from its CSV.
    PlotScaling(cmd_plot_scaling::Args),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(a) => cmd_run::main(a),
        Command::List => cmd_list::main(),
        Command::Replay(a) => cmd_replay::main(a),
        Command::Synthetic(a) => cmd_synthetic::main(a),
        Command::Simulate(a) => cmd_simulate::main(a),
        Command::Reproduce(a) => cmd_reproduce::main(a),
        Command::Grid(a) => cmd_grid::main(a),
        Command::Report(a) => cmd_report::main(a),
        Command::Search(a) => cmd_search::main(a),
        Command::ExportLsm(a) => cmd_export_lsm::main(a),
        Command::ExportLif(a) => cmd_export_lif::main(a),
        Command::Time(a) => cmd_time::main(a),
        Command::Diagnose(a) => cmd_diagnose::main(a),
        Command::Merge(a) => cmd_merge::main(a),
        Command::Slurm(a) => cmd_slurm::main(a),
        Command::Train(a) => cmd_train::main(a),
        Command::Estimate(a) => cmd_estimate::main(a),
        Command::Import(a) => cmd_import::main(a),
        Command::PlotScaling(a) => cmd_plot_scaling::main(a),
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

/// Write to stdout for [`outln!`] and [`out!`].
fn write_stdout(args: std::fmt::Arguments) {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout.write_fmt(args).and_then(|()| stdout.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: writing to stdout: {e}");
        std::process::exit(1);
    }
}
