//! `helinav-ros navigate|rig SCENARIO.toml`: the same nodes as `helinav ros …` (the `helinav`
//! binary's `ros` feature), built with this crate so that its tests run them as processes.

use clap::Parser;
use std::process::ExitCode;

/// ROS 2 nodes of helinav (docs/ros.md).
#[derive(Parser, Debug)]
#[command(name = "helinav-ros", version)]
struct Cli {
    #[command(subcommand)]
    command: helinav_ros::cli::RosCommand,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    match helinav_ros::cli::run(helinav_ros::cli::RosArgs {
        command: cli.command,
    }) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("helinav-ros: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
