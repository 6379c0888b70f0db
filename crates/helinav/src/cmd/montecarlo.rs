//! `helinav montecarlo SCENARIO.toml --runs N [--json]` (docs/design.md §5): the same scenario with
//! seeds 1..N, in parallel (rayon), with a progress bar on stderr (indicatif).
//!
//! Each run is an independent `helinav simulate` without the per-frame log; the summary is
//! `{ "scenario", "runs", "reached", "collision_runs", "failures": [ { "seed", "reason" } ],
//! "mean_error_um": { "mean", "p50", "p95", "max" }, "emergencies", "replans",
//! "frame_compute_p99_ms" }` with counts summed over runs. `frame_compute_p99_ms` is the largest
//! per-run p99 (the worst run's tail). Exit 1 when any run failed (collision, path end not
//! reached), 2 on bad input (checked once, before any run starts).

use crate::cmd::common::{load, run_err};
use crate::cmd::flags::{ControllerFlag, RunFlags};
use crate::error::CliError;
use helinav_supervisor::metrics::Metrics;
use helinav_supervisor::run::apply_options;
use helinav_supervisor::{RunOptions, run_scenario};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `helinav montecarlo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scenario file (TOML, docs/design.md §4).
    pub scenario: PathBuf,
    /// Number of runs: seeds 1..=N.
    #[arg(long)]
    pub runs: u64,
    /// `--controller`.
    #[command(flatten)]
    pub controller: ControllerFlag,
    /// Sensor and disturbance overrides.
    #[command(flatten)]
    pub flags: RunFlags,
    /// Print the summary as one JSON document on stdout (nothing else there).
    #[arg(long)]
    pub json: bool,
}

/// One failed run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Failure {
    /// The run's seed.
    pub seed: u64,
    /// Why it failed.
    pub reason: String,
}

/// Distribution of one metric over the runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spread {
    /// Mean over runs.
    pub mean: f64,
    /// Median (nearest rank).
    pub p50: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
    /// Largest.
    pub max: f64,
}

/// The summary of docs/design.md §5.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Number of runs.
    pub runs: u64,
    /// Runs that reached the end of the path (or the goal).
    pub reached: u64,
    /// Runs with at least one collision frame.
    pub collision_runs: u64,
    /// Failed runs, by seed.
    pub failures: Vec<Failure>,
    /// mean_error_um over the runs.
    pub mean_error_um: Spread,
    /// Emergencies, summed over runs.
    pub emergencies: u64,
    /// Replans, summed over runs.
    pub replans: u64,
    /// The largest per-run frame_compute_p99_ms.
    pub frame_compute_p99_ms: f64,
    /// Faults injected, reactions, safety invariants, how the failures ended.
    pub faults_and_safety: helinav_supervisor::fault_summary::FaultBatchSummary,
}

/// Nearest-rank percentile of an ascending slice (`q` ∈ [0, 1]); 0 when empty.
fn nearest_rank(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let k = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[k - 1]
}

/// Summarises per-seed metrics (in seed order).
pub fn summarise(scenario: &str, runs: &[(u64, Metrics)]) -> Summary {
    let mut errs: Vec<f64> = runs.iter().map(|(_, m)| m.mean_error_um).collect();
    errs.sort_by(f64::total_cmp);
    let mean = if errs.is_empty() {
        0.0
    } else {
        errs.iter().sum::<f64>() / errs.len() as f64
    };
    Summary {
        scenario: scenario.to_string(),
        runs: runs.len() as u64,
        reached: runs.iter().filter(|(_, m)| m.reached_goal).count() as u64,
        collision_runs: runs.iter().filter(|(_, m)| m.collisions > 0).count() as u64,
        failures: runs
            .iter()
            .filter_map(|(seed, m)| {
                m.failure.as_ref().map(|r| Failure {
                    seed: *seed,
                    reason: r.clone(),
                })
            })
            .collect(),
        mean_error_um: Spread {
            mean,
            p50: nearest_rank(&errs, 0.5),
            p95: nearest_rank(&errs, 0.95),
            max: errs.last().copied().unwrap_or(0.0),
        },
        emergencies: runs.iter().map(|(_, m)| m.emergencies).sum(),
        replans: runs.iter().map(|(_, m)| m.replans).sum(),
        frame_compute_p99_ms: runs
            .iter()
            .map(|(_, m)| m.frame_compute_p99_ms)
            .fold(0.0, f64::max),
        faults_and_safety: helinav_supervisor::fault_summary::summarise_faults(runs),
    }
}

/// Runs `helinav montecarlo`.
pub fn run(args: Args) -> Result<(), CliError> {
    if args.runs == 0 {
        return Err(CliError::bad("--runs: must be at least 1"));
    }
    let sc = load(&args.scenario)?;
    let controller = args.controller.kind()?;
    let base = args.flags.options(controller, None, false)?;
    // Bad input is found once, before any run starts.
    apply_options(&sc, &base).map_err(run_err)?;

    let bar = ProgressBar::new(args.runs);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} runs, {elapsed} (eta {eta})")
            .map_err(CliError::failed)?
            .progress_chars("=> "),
    );
    bar.set_prefix(format!("helinav montecarlo: {}", sc.name));
    let results: Vec<Result<(u64, Metrics), CliError>> = (1..=args.runs)
        .into_par_iter()
        .map(|seed| {
            let opts = RunOptions {
                seed: Some(seed),
                randomize: true,
                ..base.clone()
            };
            let r = run_scenario(&sc, &opts).map_err(run_err);
            bar.inc(1);
            r.map(|r| (seed, r.outcome.metrics))
        })
        .collect();
    bar.finish_and_clear();
    let runs: Vec<(u64, Metrics)> = results.into_iter().collect::<Result<_, _>>()?;
    let summary = summarise(&sc.name, &runs);
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&summary).map_err(CliError::failed)?
        );
    } else {
        let s = &summary;
        println!("scenario        {}", s.scenario);
        println!("runs            {}", s.runs);
        println!("reached         {} / {}", s.reached, s.runs);
        println!("collision runs  {}", s.collision_runs);
        println!(
            "mean_error_um   mean {:.3}  p50 {:.3}  p95 {:.3}  max {:.3}",
            s.mean_error_um.mean, s.mean_error_um.p50, s.mean_error_um.p95, s.mean_error_um.max
        );
        println!("emergencies     {}   replans {}", s.emergencies, s.replans);
        println!("frame p99 (max) {:.3} ms", s.frame_compute_p99_ms);
        let f = &s.faults_and_safety;
        println!(
            "faults          {} runs with faults; {} coil faults detected, {} safe stops",
            f.runs_with_faults, f.coil_faults_detected, f.safe_stops
        );
        println!(
            "safety          {} limit, {} NaN, {} watchdog, {} workspace violations; \
             {} collisions in successful runs",
            f.limit_violations,
            f.nan_commands,
            f.watchdog_violations,
            f.workspace_violations,
            f.collisions_in_successful_runs
        );
        println!(
            "failures        {} safe stops with a reason, {} other",
            f.failures_safe_stop, f.failures_other
        );
        for f in &s.failures {
            println!("failed: seed {}: {}", f.seed, f.reason);
        }
    }
    if summary.failures.is_empty() {
        Ok(())
    } else {
        Err(CliError::failed(format!(
            "{} of {} runs failed",
            summary.failures.len(),
            summary.runs
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0];
        assert_eq!(nearest_rank(&v, 0.5), 5.0);
        assert_eq!(nearest_rank(&v, 0.95), 10.0);
        assert_eq!(nearest_rank(&v, 0.0), 1.0);
        assert_eq!(nearest_rank(&[], 0.5), 0.0);
    }
}
