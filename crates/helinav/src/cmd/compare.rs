//! `helinav compare SCENARIO.toml [--out DIR] [--json]` (docs/design.md §5): every controller (the
//! paper's four and the outside baseline, integral LOS) on one scenario, same seed; one plot
//! with every trajectory and error curve overlaid, and a table.
//!
//! Writes `DIR/compare.json`, `DIR/compare.md` (the table), `DIR/trajectory.*`,
//! `DIR/errors.*`, and each controller's `metrics.json` and `log.csv` in `DIR/KIND/`.
//!
//! With `--seeds A..=B` (and optionally `--sweep KEY=V1,V2,...`) it runs every controller over
//! the seeds in parallel and reports mean ± sd instead ([`super::compare_seeds`]).

use super::common::{load, run_err};
use super::flags::{OutputFlags, RunFlags, SeedFlag};
use crate::error::CliError;
use crate::report::{OutputDir, plot_runs, write_run};
use helinav_control::ControllerKind;
use helinav_harness::{RunOptions, RunResult, run_scenario};
use helinav_supervisor::metrics::Metrics;
use std::path::PathBuf;

/// Arguments of `helinav compare`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// The scenario file (TOML, docs/design.md §4).
    pub scenario: PathBuf,
    /// `--seed`.
    #[command(flatten)]
    pub seed: SeedFlag,
    /// Every controller over these seeds (`1..=10`, `1-10` or `1,4,7`), reported as mean ± sd.
    #[arg(long, conflicts_with = "seed")]
    pub seeds: Option<String>,
    /// One scenario key at several values (`disturbance.scale=0,0.5,1,2,4`, or
    /// `calibration=0,3,10,20`: per cent of gain error, position error in proportion); every
    /// controller over `--seeds` (default 1..=10) at each.
    #[arg(long)]
    pub sweep: Option<String>,
    /// Sensor and disturbance overrides.
    #[command(flatten)]
    pub flags: RunFlags,
    /// `--out` (default `runs/NAME-compare/`), `--json` (`{ "scenario", "results": [metrics,
    /// ...] }`).
    #[command(flatten)]
    pub output: OutputFlags,
}

/// The comparison table (Markdown).
pub fn table(results: &[&Metrics]) -> String {
    let mut s = String::from(
        "| controller | mean \\|E_d\\| µm | tracking \\|E_d\\| µm | steady \\|E_d\\| µm | steady \\|E_θ\\| rad | steady \\|E_θ\\| rad, 1 rot | max \\|E_d\\| µm | overshoot µm | settling s | collisions | reached | p99 ms |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for m in results {
        s.push_str(&format!(
            "| {} | {:.2} | {} | {:.2} | {:.4} | {:.4} | {:.1} | {:.2} | {} | {} | {} | {:.3} |\n",
            m.controller,
            m.mean_error_um,
            m.tracking_error_um
                .map_or("–".into(), |t| format!("{t:.2}")),
            m.steady_error_um,
            m.steady_heading_error_rad,
            m.steady_heading_error_1rot_rad,
            m.max_error_um,
            m.overshoot_um,
            m.settling_time_s
                .map_or("never".into(), |t| format!("{t:.1}")),
            m.collisions,
            if m.reached_goal { "yes" } else { "no" },
            m.frame_compute_p99_ms
        ));
    }
    s
}

/// Runs `helinav compare`.
pub fn run(args: Args) -> Result<(), CliError> {
    let sc = load(&args.scenario)?;
    if args.seeds.is_some() || args.sweep.is_some() {
        return run_seeds(&args, &sc);
    }
    let base = args.flags.options(None, args.seed.seed, true)?;
    let final_out = args.output.dir_or(&format!("{}-compare", sc.name));
    let stage = OutputDir::prepare(&final_out)?;
    let out = stage.path().to_path_buf();
    let mut runs: Vec<RunResult> = Vec::new();
    for kind in ControllerKind::ALL {
        eprintln!("helinav compare: {} with {kind} …", sc.name);
        let opts = RunOptions {
            controller: Some(kind),
            ..base.clone()
        };
        let r = run_scenario(&sc, &opts).map_err(run_err)?;
        write_run(&out.join(kind.as_str()), &r)?;
        runs.push(r);
    }
    let refs: Vec<&RunResult> = runs.iter().collect();
    plot_runs(&out, &refs, &sc.name)?;
    let metrics: Vec<&Metrics> = runs.iter().map(|r| &r.outcome.metrics).collect();
    let doc = serde_json::json!({ "scenario": sc.name, "results": metrics });
    let text = serde_json::to_string_pretty(&doc).map_err(CliError::failed)?;
    std::fs::write(out.join("compare.json"), text.clone() + "\n")?;
    let tab = table(&metrics);
    std::fs::write(out.join("compare.md"), &tab)?;
    stage.commit()?;
    let out = final_out;
    if args.output.json {
        outln!("{text}");
    } else {
        out!("{tab}");
        outln!("outputs in {}/", out.display());
    }
    // Every output is written; then exit 1 if any controller failed its task (docs/design.md §5).
    let failed: Vec<String> = metrics
        .iter()
        .filter_map(|m| m.failure.as_ref().map(|f| format!("{}: {f}", m.controller)))
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(CliError::failed(format!(
            "{}: task failed with {}",
            sc.name,
            failed.join("; ")
        )))
    }
}

/// `--seeds` / `--sweep`: every controller over the seeds, mean ± sd.
fn run_seeds(args: &Args, sc: &helinav_scenario::Scenario) -> Result<(), CliError> {
    use super::compare_seeds::{parse_seeds, parse_sweep, sweep_scenarios};
    let seeds = parse_seeds(args.seeds.as_deref().unwrap_or("1..=10"))?;
    let sweep = args.sweep.as_deref().map(parse_sweep).transpose()?;
    let scenarios = match &sweep {
        Some(_) => sweep_scenarios(&args.scenario, sweep.as_ref())?,
        None => vec![sc.clone()],
    };
    let base = args.flags.options(None, None, false)?;
    let out = args.output.dir_or(&format!("{}-compare", sc.name));
    let failed = super::compare_seeds::run(
        &scenarios,
        &base,
        &seeds,
        sweep.as_ref(),
        &out,
        args.output.json,
    )?;
    if failed.is_empty() {
        Ok(())
    } else {
        Err(CliError::failed(format!(
            "{}: task failed in {} runs: {}",
            sc.name,
            failed.len(),
            failed.join("; ")
        )))
    }
}
