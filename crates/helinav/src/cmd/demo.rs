//! `helinav demo [--out DIR]` (docs/design.md §5): a navigation run on the built-in
//! `scenarios/demo.toml` (embedded in the binary): static obstacles seen in the first camera
//! frames, a pop-up obstacle on the path and an obstacle moving across the dish; the paper's
//! controller `plos-pid-eso`, the full vision loop, the twin at its default physics. Writes
//! every output to `runs/demo/` and prints a short summary. The path-following experiments
//! stay reachable through their scenario files (`helinav simulate scenarios/curve.toml`).

use super::common::{finish, run_err};
use super::scenarios::shipped;
use crate::error::CliError;
use crate::report::{OutputDir, plot_runs, print_summary, write_run};
use helinav_harness::{RunOptions, run_scenario};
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
    let sc = shipped("demo").ok_or_else(|| CliError::failed("demo scenario not embedded"))??;
    eprintln!(
        "helinav demo: {} — navigate start → goal through static obstacles the camera shows, a \
         pop-up obstacle on the path and a moving one; plos-pid-eso, rendered camera frames + \
         vision, the twin's default physics …",
        sc.name
    );
    let opts = RunOptions {
        keep_log: true,
        ..Default::default()
    };
    let stage = OutputDir::prepare(&args.out)?;
    let r = run_scenario(&sc, &opts).map_err(run_err)?;
    write_run(stage.path(), &r)?;
    plot_runs(stage.path(), &[&r], &r.scenario.name)?;
    stage.commit()?;
    print_summary(&r);
    // What is there, not a list kept by hand: every file the run wrote.
    let mut names: Vec<String> = std::fs::read_dir(&args.out)
        .map_err(|e| CliError::failed(format!("{}: {e}", args.out.display())))?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    outln!("wrote {}/: {}", args.out.display(), names.join(", "));
    finish(&r)
}
