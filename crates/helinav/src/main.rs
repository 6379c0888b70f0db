//! `helinav`: the command-line tool (docs/design.md §5).
//!
//! Exit codes: 0 done; 1 the task failed (no path, goal not reached, collision); 2 bad input,
//! with a message naming the file, key or line. No input may make it panic.

/// `println!` on standard output that never panics: a closed pipe (`helinav … | head`) ends
/// the program quietly with status 141 (as a tool killed by SIGPIPE), another write error
/// (`> /dev/full`) with a message and status 1.
macro_rules! outln {
    () => { $crate::stdout::write_out(format_args!("\n")) };
    ($($t:tt)*) => { $crate::stdout::write_out(format_args!("{}\n", format_args!($($t)*))) };
}

/// `print!` on standard output, as [`outln!`].
macro_rules! out {
    ($($t:tt)*) => { $crate::stdout::write_out(format_args!($($t)*)) };
}

mod cmd;
mod error;
mod plot;
mod report;
mod stdout;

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
    #[command(
        after_help = "Example:\n  helinav plan --map maps/dish.map --cell-um 5 --start 150,150 --goal 1600,1200 --out runs/plan"
    )]
    Plan(cmd::plan::Args),
    /// Benchmark the grid planners on a Moving AI map and scenario file.
    #[command(after_help = "Example:\n  helinav gridbench arena.map arena.map.scen --planner all")]
    Gridbench(cmd::gridbench::Args),
    /// Robot pose and obstacles in one camera image.
    #[command(after_help = "Example:\n  helinav locate frame.png --pixel-um 0.86 --json")]
    Locate(cmd::locate::Args),
    /// Run one scenario through the digital twin.
    #[command(
        after_help = "Example:\n  helinav simulate scenarios/curve.toml --controller plos-pid-eso --seed 3 --out runs/curve"
    )]
    Simulate(cmd::simulate::Args),
    /// Run every controller on one scenario and compare them.
    #[command(after_help = "Example:\n  helinav compare scenarios/curve.toml --out runs/compare")]
    Compare(cmd::compare::Args),
    /// Run one scenario with seeds 1..N in parallel and summarise.
    #[command(after_help = "Example:\n  helinav montecarlo scenarios/popup.toml --runs 50 --json")]
    Montecarlo(cmd::montecarlo::Args),
    /// The navigation benchmark: N generated worlds, graded, checked by an oracle, run and
    /// measured.
    #[command(
        after_help = "Example:\n  helinav bench --worlds 20 --seed 1 --grades 0,1,2,3,4 --out runs/bench"
    )]
    Bench(cmd::bench::Args),
    /// Combine the partial results of `montecarlo --shard` into the single-run summary.
    Merge(cmd::merge::Args),
    /// The main job on a built-in scenario.
    #[command(after_help = "Example:\n  helinav demo --out runs/demo")]
    Demo(cmd::demo::Args),
    /// List the shipped scenarios.
    #[command(
        after_help = "Examples:\n  helinav scenarios\n  helinav scenarios --defaults > my.toml\n  helinav scenarios --show curve"
    )]
    Scenarios(cmd::scenarios::Args),
    /// ROS 2 nodes: `ros navigate` (the supervisor), `ros rig` (the twin); feature `ros`.
    #[cfg(feature = "ros")]
    Ros(helinav_ros::cli::RosArgs),
    /// The paper's figure set (PNG, SVG, PDF) from the twin, in one command.
    #[command(after_help = "Example:\n  helinav figures --out docs/img --runs 50")]
    Figures(cmd::figures::Args),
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
        Command::Bench(a) => cmd::bench::run(a),
        Command::Merge(a) => cmd::merge::run(a),
        Command::Demo(a) => cmd::demo::run(a),
        Command::Scenarios(a) => cmd::scenarios::run(a),
        #[cfg(feature = "ros")]
        Command::Ros(a) => helinav_ros::cli::run(a).map_err(cmd::common::run_err),
        Command::Figures(a) => cmd::figures::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("helinav: {e}");
            ExitCode::from(e.code())
        }
    }
}
