//! `resbench`: the command-line front end. Each command is a few lines calling the library.

mod cmd_list;
mod cmd_run;
mod cmd_simulate;
mod cmd_synthetic;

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
    /// List the registered models.
    List,
    /// Simulate the quadruped and write a dataset (CSV + JSON sidecar).
    Simulate(cmd_simulate::Args),
    /// Write the synthetic test dataset (known nonlinear map with memory).
    Synthetic(cmd_synthetic::Args),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(a) => cmd_run::main(a),
        Command::List => cmd_list::main(),
        Command::Synthetic(a) => cmd_synthetic::main(a),
        Command::Simulate(a) => cmd_simulate::main(a),
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
