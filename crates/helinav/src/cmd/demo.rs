//! `helinav demo [--out DIR]` (SPEC.md §5): the built-in curve scenario (`scenarios/curve.toml`,
//! embedded in the binary) with the paper's controller `plos-pid-eso` and the full vision loop;
//! writes every output to `runs/demo/` and prints a short summary.

use super::common::{finish, run_err};
use super::scenarios::shipped;
use crate::error::CliError;
use crate::report::{plot_runs, print_summary, write_run};
use helinav_control::ControllerKind;
use helinav_supervisor::{RunOptions, run_scenario};
use std::path::PathBuf;

/// Arguments of `helinav demo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder.
    #[arg(long, default_value = "runs/demo")]
    pub out: PathBuf,
}

/// Runs `helinav demo`.
pub fn run(args: Args) -> Result<(), CliError> {
    let sc = shipped("curve").ok_or_else(|| CliError::failed("curve scenario not embedded"))??;
    eprintln!(
        "helinav demo: {} — a sine of two periods, the robot starting 30 µm off it, the paper's \
         plos-pid-eso controller, rendered camera frames + vision tracker, PHYSICS.md defaults …",
        sc.name
    );
    let opts = RunOptions {
        controller: Some(ControllerKind::PlosPidEso),
        keep_log: true,
        ..Default::default()
    };
    let r = run_scenario(&sc, &opts).map_err(run_err)?;
    write_run(&args.out, &r)?;
    plot_runs(&args.out, &[&r], &r.scenario.name)?;
    print_summary(&r);
    println!(
        "wrote {0}/metrics.json, {0}/log.csv, {0}/trajectory.png|svg, {0}/errors.png|svg",
        args.out.display()
    );
    finish(&r)
}
