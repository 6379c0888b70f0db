//! `helinav`: the command-line tool (docs/design.md §5).
//!
//! Exit codes: 0 done; 1 the task failed (no path, goal not reached, collision); 2 bad input,
//! with a message naming the file, key or line. No input may make it panic.

mod cmd;
mod error;
mod plot;
mod report;

use clap::{Parser, Subcommand};
use error::CliError;
use std::process::ExitCode;

/// Navigation control for magnetic helical microrobots.
#[derive(Parser, Debug)]
#[command(name = "helinav", version, about, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Plan a path on a map: grid, inflation, JPS (or A*), corridors, min-jerk trajectory.
    Plan(cmd::plan::Args),
    /// Benchmark the grid planners on a Moving AI map and scenario file.
    Gridbench(cmd::gridbench::Args),
    /// Robot pose and obstacles in one camera image.
    Locate(cmd::locate::Args),
    /// Run one scenario through the digital twin.
    Simulate(cmd::simulate::Args),
    /// Run every controller on one scenario and compare them.
    Compare(cmd::compare::Args),
    /// Run one scenario with seeds 1..N in parallel and summarise.
    Montecarlo(cmd::montecarlo::Args),
    /// Combine the partial results of `montecarlo --shard` into the single-run summary.
    Merge(cmd::merge::Args),
    /// The main job on a built-in scenario.
    Demo(cmd::demo::Args),
    /// List the shipped scenarios.
    Scenarios(cmd::scenarios::Args),
    /// ROS 2 nodes: `ros navigate` (the supervisor), `ros rig` (the twin); feature `ros`.
    #[cfg(feature = "ros")]
    Ros(helinav_ros::cli::RosArgs),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // clap prints help/version on stdout with exit 0, usage errors on stderr.
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    let result: Result<(), CliError> = match cli.command {
        Command::Plan(a) => cmd::plan::run(a),
        Command::Gridbench(a) => cmd::gridbench::run(a),
        Command::Locate(a) => cmd::locate::run(a),
        Command::Simulate(a) => cmd::simulate::run(a),
        Command::Compare(a) => cmd::compare::run(a),
        Command::Montecarlo(a) => cmd::montecarlo::run(a),
        Command::Merge(a) => cmd::merge::run(a),
        Command::Demo(a) => cmd::demo::run(a),
        Command::Scenarios(a) => cmd::scenarios::run(a),
        #[cfg(feature = "ros")]
        Command::Ros(a) => helinav_ros::cli::run(a).map_err(cmd::common::run_err),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("helinav: {e}");
            ExitCode::from(e.code())
        }
    }
}
