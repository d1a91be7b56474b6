//! `cpg-biped`: simulate the CPG-coupled Taga biped from the command line.

#[macro_use]
mod output;

mod arg_checks;
mod compare;
mod evaluate;
mod files;
mod model_args;
mod plot;
mod robustness;
mod simulate;
mod stability;
mod terrain_args;
mod train;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "cpg-biped",
    version,
    about = "CPG-coupled Taga biped and the CPG-actor-critic of Mori et al. (2004)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one run under a fixed θ and print its gait summary.
    Simulate(simulate::SimulateArgs),
    /// Learn θ with CMA-ES, the natural actor-critic or the paper's CPG-actor-critic (writes
    /// curve.csv, checkpoint.json, curve.svg, best.json).
    Train(train::TrainArgs),
    /// Run the paper's test task (or its Table 1 or 2) and count successes.
    Evaluate(evaluate::EvaluateArgs),
    /// Test one θ on the paper's five slopes, rough ground of ±1 to ±5 cm and pushes of
    /// −1.5 to +1.5 m/s (docs/robustness.md).
    Robustness(robustness::RobustnessArgs),
    /// The Floquet multipliers of θ's gait: the stride-to-stride return map on the right
    /// foot's touch-down, linearised (docs/robustness.md).
    Stability(stability::StabilityArgs),
    /// Benchmark learners: train each for several seeds, test the runs, write a table and
    /// a figure (docs/learners.md).
    Compare(compare::CompareArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Train(args) => train::run(args),
        Command::Evaluate(args) => evaluate::run(args),
        Command::Robustness(args) => robustness::run(args),
        Command::Stability(args) => stability::run(args),
        Command::Compare(args) => compare::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
