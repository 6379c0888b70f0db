//! `helinav simulate SCENARIO.toml [--controller KIND] [--seed N] [--out DIR] [--json]`
//! (docs/design.md §5): one scenario through the digital twin.
//!
//! Writes into `--out` (default `runs/NAME/`): `metrics.json`, `log.csv`, `trajectory.png` /
//! `.svg`, `errors.png` / `.svg`, `replay.html` and `run.mcap` ([`crate::report`]).

use super::common::{finish, load, run_err};
use super::flags::{ControllerFlag, OutputFlags, RunFlags, SeedFlag};
use crate::error::CliError;
use crate::report::{OutputDir, plot_runs, print_summary, write_run};
use helinav_harness::run_scenario;
use std::path::PathBuf;

/// Arguments of `helinav simulate`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// The scenario file (TOML, docs/design.md §4).
    pub scenario: PathBuf,
    /// `--controller`.
    #[command(flatten)]
    pub controller: ControllerFlag,
    /// `--seed`.
    #[command(flatten)]
    pub seed: SeedFlag,
    /// Sensor and disturbance overrides.
    #[command(flatten)]
    pub flags: RunFlags,
    /// `--out`, `--json` (the metrics).
    #[command(flatten)]
    pub output: OutputFlags,
}

/// Runs `helinav simulate`.
pub fn run(args: Args) -> Result<(), CliError> {
    let sc = load(&args.scenario)?;
    let controller = args.controller.kind()?;
    let opts = args.flags.options(controller, args.seed.seed, true)?;
    let out = args.output.dir_or(&sc.name);
    eprintln!(
        "helinav simulate: {} ({} s max, {}, {} sensor) …",
        args.scenario.display(),
        sc.duration_s,
        opts.controller.unwrap_or(sc.controller.kind),
        opts.sensor.unwrap_or(sc.camera.sensor)
    );
    let stage = OutputDir::prepare(&out)?;
    let r = run_scenario(&sc, &opts).map_err(run_err)?;
    write_run(stage.path(), &r)?;
    plot_runs(stage.path(), &[&r], &r.scenario.name)?;
    stage.commit()?;
    let m = &r.outcome.metrics;
    if args.output.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(m).map_err(CliError::failed)?
        );
    } else {
        print_summary(&r);
        outln!("outputs in {}/", out.display());
    }
    finish(&r)
}
